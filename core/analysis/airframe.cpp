#include "core/analysis/airframe.h"

#include <cmath>
#include <numbers>

#include "core/base/errors.h"

namespace mavrisk {

const char* spinName(Spin s) { return s == Spin::CW ? "CW" : "CCW"; }

Eigen::VectorXd Airframe::capacities() const {
    Eigen::VectorXd c(rotorCount());
    for (int i = 0; i < rotorCount(); ++i) c[i] = rotors[i].capacity;
    return c;
}

Eigen::VectorXd Airframe::omegaMaxSquared() const {
    Eigen::VectorXd w(rotorCount());
    for (int i = 0; i < rotorCount(); ++i) w[i] = rotors[i].omegaMax_radps * rotors[i].omegaMax_radps;
    return w;
}

namespace {

std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

void requirePositive(double v, const std::string& field) {
    if (!std::isfinite(v)) throw ValidationError(field, "must be a finite number, got " + num(v));
    if (v <= 0) throw ValidationError(field, "must be positive, got " + num(v));
}

void requireWithin(double v, const std::string& field, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi))
        throw ValidationError(field, "must be between " + num(lo) + " and " + num(hi) + unit +
                                         " (a physically plausible value), got " + num(v));
}

void requireFinite(const Eigen::Vector3d& v, const std::string& field) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(v[k]))
            throw ValidationError(field + "[" + std::to_string(k) + "]", "must be a finite number, got " + num(v[k]));
}

}  // namespace

void validateAirframe(const Airframe& a) {
    using namespace plausible;
    requirePositive(a.mass_kg, "airframe.mass");
    requireWithin(a.mass_kg, "airframe.mass", kMassMin_kg, kMassMax_kg, " kg");
    requirePositive(a.gravity_mps2, "airframe.gravity");
    requireWithin(a.gravity_mps2, "airframe.gravity", kGravityMin, kGravityMax, " m/s^2");
    for (int k = 0; k < 3; ++k) {
        const std::string f = "airframe.inertia[" + std::to_string(k) + "]";
        requirePositive(a.inertia_kgm2[k], f);
        requireWithin(a.inertia_kgm2[k], f, kInertiaMin, kInertiaMax, " kg m^2");
    }
    if (!std::isfinite(a.rotorInertia_kgm2) || a.rotorInertia_kgm2 < 0)
        throw ValidationError("airframe.rotor_inertia",
                              "must be a finite number >= 0, got " + num(a.rotorInertia_kgm2));
    requireWithin(a.rotorInertia_kgm2, "airframe.rotor_inertia", 0, kRotorInertiaMax, " kg m^2");
    {
        const AerodynamicCoefficients& c = a.aerodynamics;
        const std::string f = "airframe.aerodynamics";
        for (int k = 0; k < 3; ++k) {
            const std::string axis = "[" + std::to_string(k) + "]";
            requireWithin(c.bodyDragCoefficient[k], f + ".body_drag_coefficient" + axis, 0, kBodyDragCoefficientMax,
                          "");
            requireWithin(c.referenceArea_m2[k], f + ".reference_area" + axis, 0, kReferenceAreaMax_m2, " m^2");
        }
        requireWithin(c.rotorDragCoefficient, f + ".rotor_drag_coefficient", 0, kRotorDragCoefficientMax,
                      " N s^2/(rad m)");
        requireWithin(c.rollingMomentCoefficient, f + ".rolling_moment_coefficient", 0, kRollingMomentCoefficientMax,
                      " N s^2/rad");
        requireWithin(c.rotorRadius_m, f + ".rotor_radius", 0, kRotorRadiusMax_m, " m");
    }
    if (a.rotors.empty()) throw ValidationError("airframe.rotors", "the airframe has no rotors");
    if (a.rotorCount() > kMaxRotors)
        throw ValidationError("airframe.rotors", "has " + std::to_string(a.rotorCount()) + " rotors, at most " +
                                                     std::to_string(kMaxRotors) + " are supported");
    for (int i = 0; i < a.rotorCount(); ++i) {
        const Rotor& r = a.rotors[i];
        const std::string f = "airframe.rotors[" + std::to_string(i) + "]";
        requireFinite(r.position_m, f + ".position");
        requireFinite(r.axis, f + ".axis");
        for (int k = 0; k < 3; ++k) {
            requireWithin(r.position_m[k], f + ".position[" + std::to_string(k) + "]", -kPositionMax_m, kPositionMax_m,
                          " m");
            requireWithin(r.axis[k], f + ".axis[" + std::to_string(k) + "]", -kAxisMax, kAxisMax, "");
        }
        if (r.axis.norm() < 1e-9) throw ValidationError(f + ".axis", "has zero length");
        requirePositive(r.thrustCoefficient, f + ".thrust_coefficient");
        requireWithin(r.thrustCoefficient, f + ".thrust_coefficient", kThrustCoefficientMin, kThrustCoefficientMax,
                      " N s^2/rad^2");
        // d = 0 is a rotor without propeller torque: PX4's model of a VTOL's pusher.
        if (!std::isfinite(r.dragCoefficient) || r.dragCoefficient < 0)
            throw ValidationError(f + ".drag_coefficient",
                                  "must be a finite number >= 0, got " + num(r.dragCoefficient));
        if (r.dragCoefficient != 0)
            requireWithin(r.dragCoefficient, f + ".drag_coefficient", kDragCoefficientMin, kDragCoefficientMax,
                          " N m s^2/rad^2 (or 0: no propeller torque)");
        requirePositive(r.omegaMax_radps, f + ".omega_max");
        requireWithin(r.omegaMax_radps, f + ".omega_max", kOmegaMaxMin, kOmegaMaxMax, " rad/s");
        if (!std::isfinite(r.capacity) || r.capacity < 0 || r.capacity > 1)
            throw ValidationError(f + ".capacity", "must be in [0, 1], got " + num(r.capacity));
        if (!std::isfinite(r.coaxialEfficiency) || r.coaxialEfficiency <= 0 || r.coaxialEfficiency > 1)
            throw ValidationError(f + ".coaxial_efficiency",
                                  "must be in (0, 1] (the share of its thrust a rotor keeps in another's downwash), "
                                  "got " +
                                      num(r.coaxialEfficiency));
        for (int j = 0; j < i; ++j)
            if ((a.rotors[j].position_m - r.position_m).norm() < 1e-6)
                throw ValidationError(f + ".position", "coincides with rotor " + std::to_string(j + 1) + " (M" +
                                                           std::to_string(j + 1) +
                                                           "); coaxial rotors share x and y and differ in z");
    }
}

Airframe makeSymmetricAirframe(const SymmetricFrameSpec& s) {
    if (s.rotorCount < 1 || s.rotorCount > kMaxRotors)
        throw ValidationError("rotor_count",
                              "must be 1.." + std::to_string(kMaxRotors) + ", got " + std::to_string(s.rotorCount));
    if (static_cast<int>(s.spins.size()) != s.rotorCount)
        throw ValidationError("spins", "has " + std::to_string(s.spins.size()) + " letters for " +
                                           std::to_string(s.rotorCount) + " rotors");
    if (!std::isfinite(s.armLength_m) || s.armLength_m <= 0)
        throw ValidationError("arm_length", "must be positive, got " + num(s.armLength_m));
    Airframe a;
    a.name = s.name;
    a.mass_kg = s.mass_kg;
    a.gravity_mps2 = s.gravity_mps2;
    a.inertia_kgm2 = s.inertia_kgm2;
    a.rotorInertia_kgm2 = s.rotorInertia_kgm2;
    for (int k = 0; k < s.rotorCount; ++k) {
        const char c = s.spins[k];
        if (c != 'P' && c != 'N')
            throw ValidationError("spins", std::string("letter ") + std::to_string(k + 1) + " is '" + c +
                                               "'; use P (counter-clockwise) or N (clockwise)");
        // Rotor k at angle 360k/(2n) measured from +y towards +x (eq. 13).
        const double angle = 2.0 * std::numbers::pi * k / s.rotorCount;
        Rotor r;
        r.position_m = {s.armLength_m * std::sin(angle), s.armLength_m * std::cos(angle), 0.0};
        r.spin = c == 'P' ? Spin::CCW : Spin::CW;
        r.thrustCoefficient = s.thrustCoefficient;
        r.dragCoefficient = s.dragCoefficient;
        r.omegaMax_radps = s.omegaMax_radps;
        a.rotors.push_back(r);
    }
    validateAirframe(a);
    return a;
}

const std::vector<Preset>& paperPresets() {
    static const std::vector<Preset> presets = [] {
        std::vector<Preset> p;
        SymmetricFrameSpec quad;  // Sec. 3.3.1
        quad.name = "Quadcopter PNPN";
        quad.rotorCount = 4;
        quad.spins = "PNPN";
        quad.thrustCoefficient = 9.9865e-6;
        quad.dragCoefficient = 1.5978e-7;
        quad.omegaMax_radps = 840;
        quad.mass_kg = 1.32;
        quad.inertia_kgm2 = {0.0128, 0.0128, 0.0239};
        quad.rotorInertia_kgm2 = 4.3e-5;
        p.push_back({"quad-pnpn", "Quadcopter PNPN (paper Sec. 3.3.1, Table 1)", quad});

        SymmetricFrameSpec hexa;  // Sec. 3.3.2
        hexa.rotorCount = 6;
        hexa.mass_kg = 1.54;
        hexa.inertia_kgm2 = {0.0168, 0.0168, 0.0308};
        hexa.rotorInertia_kgm2 = 2e-5;
        hexa.name = "Hexacopter PNPNPN";
        hexa.spins = "PNPNPN";
        p.push_back({"hexa-pnpnpn", "Hexacopter PNPNPN (paper Sec. 3.3.2, Tables 2, 3)", hexa});
        hexa.name = "Hexacopter PPNNPN";
        hexa.spins = "PPNNPN";
        p.push_back({"hexa-ppnnpn", "Hexacopter PPNNPN (paper Sec. 3.3.2, Tables 2, 4)", hexa});

        SymmetricFrameSpec octo;  // Sec. 3.3.3 (the struct's defaults)
        octo.name = "Octocopter PNPNPNPN";
        octo.spins = "PNPNPNPN";
        p.push_back({"octo-pnpnpnpn", "Octocopter PNPNPNPN (paper Sec. 3.3.3, Tables 5, 6)", octo});
        octo.name = "Octocopter PPNNPPNN";
        octo.spins = "PPNNPPNN";
        p.push_back({"octo-ppnnppnn", "Octocopter PPNNPPNN (paper Sec. 3.3.3, Tables 5, 7; default project)", octo});
        return p;
    }();
    return presets;
}

const Preset* findPreset(const std::string& id) {
    for (const Preset& p : paperPresets())
        if (p.id == id) return &p;
    return nullptr;
}

}  // namespace mavrisk
