#include "core/optimise/geometry_optimiser.h"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>

#include "core/analysis/actuation.h"
#include "core/analysis/faults.h"
#include "core/analysis/wrench6d.h"
#include "core/base/errors.h"
#include "core/base/parallel.h"

namespace mavrisk::optimise {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMinArmLength_m = 1e-3;
constexpr int kMaxStarts = 1024, kMaxEvaluationsLimit = 100000;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// How one rotor's value of one kind follows the variables: value = base + scale * x[variable], or the
// start value when variable < 0.
struct RotorLink {
    int variable = -1;
    double scale = 1, base = 0;
};

struct Parametrisation {
    std::vector<DesignVariable> variables;
    std::vector<VariableKind> kinds;            // settings.vary
    std::vector<std::vector<RotorLink>> links;  // per kind, per rotor
};

// SplitMix64: a portable, fully specified stream (std distributions differ between libraries).
std::uint64_t splitMix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
double unitUniform(std::uint64_t& state) { return double(splitMix(state) >> 11) * 0x1.0p-53; }

std::vector<int> mirrorPartners(const Airframe& a) {
    const int n = a.rotorCount();
    std::vector<int> partner(static_cast<std::size_t>(n), -2);
    for (int k = 0; k < n; ++k) {
        const Rotor& r = a.rotors[std::size_t(k)];
        const Eigen::Vector3d p(r.position_m.x(), -r.position_m.y(), r.position_m.z());
        const Eigen::Vector3d axis = r.axis.normalized();
        const Eigen::Vector3d ax(axis.x(), -axis.y(), axis.z());
        const double tol = 1e-6 * std::max(1.0, r.position_m.norm());
        for (int m = 0; m < n; ++m) {
            const Rotor& q = a.rotors[std::size_t(m)];
            if ((q.position_m - p).norm() <= tol && (q.axis.normalized() - ax).norm() <= 1e-6) {
                partner[std::size_t(k)] = m;
                break;
            }
        }
        if (partner[std::size_t(k)] == -2)
            throw ValidationError("symmetry", "mirror: rotor " + std::to_string(k + 1) +
                                                  " has no mirror image about the x-z plane in the start layout");
    }
    return partner;
}

void checkBounds(const VariableBounds& b, int rotorCount, Symmetry symmetry) {
    const std::string field = std::string("bounds.") + variableKindName(b.kind);
    if (!std::isfinite(b.lower) || !std::isfinite(b.upper))
        throw ValidationError(field, "must be finite numbers, got " + num(b.lower) + ":" + num(b.upper));
    if (!(b.lower < b.upper))
        throw ValidationError(field, "lower " + num(b.lower) + " is not below upper " + num(b.upper));
    auto within = [&](double lo, double hi, const std::string& what) {
        if (b.lower < lo || b.upper > hi)
            throw ValidationError(field, num(b.lower) + ":" + num(b.upper) + " leaves " + what);
    };
    switch (b.kind) {
        case VariableKind::Azimuth:
            if (symmetry == Symmetry::Alternating) {
                const double limit = 360.0 / rotorCount;
                if (!(std::abs(b.lower) < limit && std::abs(b.upper) < limit))
                    throw ValidationError(field, num(b.lower) + ":" + num(b.upper) +
                                                     " deg: a pair offset must stay strictly within +/-" + num(limit) +
                                                     " deg for " + std::to_string(rotorCount) + " rotors");
            }
            within(-180, 180, "-180..180 deg (offsets from the start azimuth)");
            break;
        case VariableKind::Cant:
        case VariableKind::Dihedral:
            if (!(b.lower > -90 && b.upper < 90))
                throw ValidationError(field,
                                      num(b.lower) + ":" + num(b.upper) + " must lie strictly within -90..90 deg");
            break;
        case VariableKind::ArmLength:
            within(kMinArmLength_m, plausible::kPositionMax_m, "0.001..100 m");
            break;
        case VariableKind::Height:
            within(-plausible::kPositionMax_m, plausible::kPositionMax_m, "-100..100 m");
            break;
        case VariableKind::OmegaMax:
            within(plausible::kOmegaMaxMin, plausible::kOmegaMaxMax, "1..100000 rad/s");
            break;
    }
}

Parametrisation parametrise(const Airframe& start, const OptimiseSettings& s) {
    const int n = start.rotorCount();
    const std::vector<RotorGeometry> g0 = rotorGeometries(start);
    if (s.vary.empty()) throw ValidationError("vary", "needs at least one variable kind");
    for (std::size_t i = 0; i < s.vary.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (s.vary[i] == s.vary[j])
                throw ValidationError("vary", std::string(variableKindName(s.vary[i])) + " is listed twice");
    if (s.symmetry == Symmetry::Alternating && n % 2 != 0)
        throw ValidationError("symmetry", "alternating needs an even rotor count, the frame has " + std::to_string(n));
    for (std::size_t i = 0; i < s.bounds.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (s.bounds[i].kind == s.bounds[j].kind)
                throw ValidationError(std::string("bounds.") + variableKindName(s.bounds[i].kind), "is given twice");
    std::vector<int> partner;
    if (s.symmetry == Symmetry::Mirror) partner = mirrorPartners(start);

    Parametrisation p;
    p.kinds = s.vary;
    for (VariableKind kind : s.vary) {
        if (kind == VariableKind::Azimuth && s.symmetry == Symmetry::Alike)
            throw ValidationError("symmetry",
                                  "alike would turn every arm by the same angle (the whole frame); "
                                  "vary azimuth with none, alternating or mirror");
        VariableBounds bounds = defaultBounds(kind, start);
        for (const VariableBounds& b : s.bounds)
            if (b.kind == kind) bounds = b;
        checkBounds(bounds, n, s.symmetry);
        const bool azimuth = kind == VariableKind::Azimuth;
        std::vector<RotorLink> links(static_cast<std::size_t>(n));
        auto addVariable = [&](const std::vector<std::pair<int, double>>& rotorsAndScales, const std::string& label) {
            DesignVariable v;
            v.kind = kind;
            v.name = std::string(variableKindName(kind)) + (azimuth ? " offset" : "") + " (" + label + ")";
            v.lower = bounds.lower;
            v.upper = bounds.upper;
            const int index = static_cast<int>(p.variables.size());
            double sum = 0;
            for (const auto& [rotor, scale] : rotorsAndScales) {
                RotorLink& l = links[std::size_t(rotor)];
                l.variable = index;
                l.scale = scale;
                l.base = azimuth ? g0[std::size_t(rotor)].azimuth_deg : 0.0;
                v.rotors.push_back(rotor);
                sum += (g0[std::size_t(rotor)].value(kind) - l.base) / scale;
            }
            v.start = sum / double(rotorsAndScales.size());
            p.variables.push_back(std::move(v));
        };
        switch (s.symmetry) {
            case Symmetry::None:
                for (int k = 0; k < n; ++k) addVariable({{k, 1.0}}, "rotor " + std::to_string(k + 1));
                break;
            case Symmetry::Alike: {
                std::vector<std::pair<int, double>> all;
                for (int k = 0; k < n; ++k) all.push_back({k, 1.0});
                addVariable(all, "every rotor");
                break;
            }
            case Symmetry::Alternating: {
                std::vector<std::pair<int, double>> odd, even;  // rotors 1, 3, ... and 2, 4, ...
                const bool signedPair = azimuth || kind == VariableKind::Cant || kind == VariableKind::Dihedral;
                for (int k = 0; k < n; ++k) {
                    const double sign = k % 2 == 0 ? 1.0 : -1.0;
                    if (signedPair)
                        odd.push_back({k, azimuth ? 0.5 * sign : sign});
                    else
                        (k % 2 == 0 ? odd : even).push_back({k, 1.0});
                }
                if (signedPair) {
                    addVariable(
                        odd, azimuth ? "rotors 1, 3, ... +x/2, 2, 4, ... -x/2" : "rotors 1, 3, ... +x, 2, 4, ... -x");
                } else {
                    addVariable(odd, "rotors 1, 3, ...");
                    addVariable(even, "rotors 2, 4, ...");
                }
                break;
            }
            case Symmetry::Mirror:
                for (int k = 0; k < n; ++k) {
                    const int m = partner[std::size_t(k)];
                    if (m < k) continue;  // the pair was made with its first rotor
                    const bool flips = azimuth || kind == VariableKind::Cant;
                    if (m == k) {
                        if (!flips) addVariable({{k, 1.0}}, "rotor " + std::to_string(k + 1));
                        continue;  // on the mirror plane: azimuth and cant stay
                    }
                    addVariable({{k, 1.0}, {m, flips ? -1.0 : 1.0}},
                                "rotors " + std::to_string(k + 1) + ", " + std::to_string(m + 1));
                }
                break;
        }
        p.links.push_back(std::move(links));
    }
    if (p.variables.empty())
        throw ValidationError("vary", "the symmetry leaves no variable (every rotor lies on the mirror plane)");
    return p;
}

std::vector<RotorGeometry> geometryFromLinks(const Parametrisation& p, const std::vector<RotorGeometry>& g0,
                                             const std::vector<double>& x) {
    std::vector<RotorGeometry> g = g0;
    for (std::size_t k = 0; k < p.kinds.size(); ++k)
        for (std::size_t r = 0; r < g.size(); ++r) {
            const RotorLink& l = p.links[k][r];
            if (l.variable >= 0) g[r].set(p.kinds[k], l.base + l.scale * x[std::size_t(l.variable)]);
        }
    return g;
}

// The minimum-norm hover solution of the analysed model (speed limits ignored): the power proxy.
void hoverSolution(const Airframe& a, WrenchModel model, LayoutEvaluation& e) {
    Eigen::VectorXd omega;
    if (model == WrenchModel::Full6D) {
        const ActuationMatrix6 A = actuationMatrix6(a);
        const Eigen::MatrixXd Ad = A;
        omega = Ad.completeOrthogonalDecomposition().solve(Eigen::VectorXd(hoverWrench6(a)));
    } else {
        const Eigen::MatrixXd Ad = actuationMatrix(a);
        omega = Ad.completeOrthogonalDecomposition().solve(Eigen::VectorXd(hoverWrench(a)));
    }
    double thrust = 0;
    for (int i = 0; i < a.rotorCount(); ++i) thrust += a.rotors[std::size_t(i)].thrustCoefficient * omega[i];
    e.hoverSpeedSquaredSum = omega.sum();
    e.hoverThrustRatio = thrust > 0 ? a.hoverThrust_N() / thrust : 0.0;
}

bool fullyActuated(const HoverAnalysis& h, const OptimiseSettings& s) {
    return !s.fullActuation || s.controllability.wrench != WrenchModel::Full6D || h.wrenchDimension == 6;
}

double caseMargin(const HoverAnalysis& h, const OptimiseSettings& s) {
    return fullyActuated(h, s) ? h.margin : std::min(h.margin, 0.0);
}

double faultWeight(const FaultCase& f, const std::vector<double>& p) {
    if (p.empty()) return 1.0;
    double w = 1;
    for (std::size_t i = 0; i < p.size(); ++i) {
        bool failed = false;
        for (const RotorFault& r : f.faults) failed = failed || r.rotor == int(i);
        w *= failed ? p[i] : 1.0 - p[i];
    }
    return w;
}

// Objective, constraints and their violation from the margins of the objective's faults.
LayoutEvaluation scoreMargins(const Airframe& a, const std::vector<FaultCase>& faults, std::vector<double> margins,
                              const OptimiseSettings& s) {
    LayoutEvaluation e;
    e.margins = std::move(margins);
    e.worstMargin = std::numeric_limits<double>::infinity();
    double weighted = 0, weights = 0;
    for (std::size_t i = 0; i < faults.size(); ++i) {
        if (e.margins[i] < e.worstMargin) {
            e.worstMargin = e.margins[i];
            e.worstFault = faults[i].name();
        }
        const double w = faultWeight(faults[i], s.rotorFailureProbability);
        weighted += w * e.margins[i];
        weights += w;
    }
    e.expectedMargin = weights > 0 ? weighted / weights : 0.0;
    hoverSolution(a, s.controllability.wrench, e);
    e.minRotorDistance_m = std::numeric_limits<double>::infinity();
    for (int i = 0; i < a.rotorCount(); ++i)
        for (int j = i + 1; j < a.rotorCount(); ++j) {
            const double d = (a.rotors[std::size_t(i)].position_m - a.rotors[std::size_t(j)].position_m).norm();
            if (d < e.minRotorDistance_m) {
                e.minRotorDistance_m = d;
                e.closestPair[0] = i;
                e.closestPair[1] = j;
            }
        }
    const double penalty = s.powerWeight * (1.0 - e.hoverThrustRatio);
    switch (s.objective) {
        case ObjectiveKind::WorstSingle:
        case ObjectiveKind::WorstOrder:
            e.objective = e.worstMargin - penalty;
            break;
        case ObjectiveKind::Fmea:
            e.objective = e.expectedMargin - penalty;
            break;
        case ObjectiveKind::MinPower:
            e.objective = e.hoverThrustRatio;
            break;
    }
    auto violate = [&](double amount, const std::string& why) {
        if (amount <= 0) return;
        if (amount > e.violation) e.violation = amount;
        e.infeasibility += (e.infeasibility.empty() ? "" : "; ") + why;
    };
    if (s.propDiameter_m > 0)
        violate(s.propDiameter_m - e.minRotorDistance_m,
                "rotors " + std::to_string(e.closestPair[0] + 1) + " and " + std::to_string(e.closestPair[1] + 1) +
                    " are " + num(e.minRotorDistance_m) + " m apart, less than the prop diameter " +
                    num(s.propDiameter_m) + " m");
    violate(s.minHoverThrustRatio - e.hoverThrustRatio,
            "hover thrust ratio " + num(e.hoverThrustRatio) + " is below the minimum " + num(s.minHoverThrustRatio));
    if (s.objective == ObjectiveKind::MinPower)
        violate(s.minMargin - e.worstMargin, "the margin of " + e.worstFault + " is " + num(e.worstMargin) +
                                                 ", below the minimum " + num(s.minMargin));
    return e;
}

}  // namespace

const char* variableKindName(VariableKind kind) {
    switch (kind) {
        case VariableKind::Azimuth:
            return "azimuth";
        case VariableKind::ArmLength:
            return "arm_length";
        case VariableKind::Cant:
            return "cant";
        case VariableKind::Dihedral:
            return "dihedral";
        case VariableKind::Height:
            return "height";
        case VariableKind::OmegaMax:
            return "omega_max";
    }
    return "cant";
}

const char* variableKindUnit(VariableKind kind) {
    switch (kind) {
        case VariableKind::ArmLength:
        case VariableKind::Height:
            return "m";
        case VariableKind::OmegaMax:
            return "rad/s";
        default:
            return "deg";
    }
}

VariableKind parseVariableKind(const std::string& value, const std::string& field) {
    for (VariableKind k : {VariableKind::Azimuth, VariableKind::ArmLength, VariableKind::Cant, VariableKind::Dihedral,
                           VariableKind::Height, VariableKind::OmegaMax}) {
        std::string name = variableKindName(k), dashed = name;
        std::replace(dashed.begin(), dashed.end(), '_', '-');
        if (value == name || value == dashed) return k;
    }
    throw ValidationError(
        field, "unknown variable '" + value + "' (azimuth, arm-length, cant, dihedral, height or omega-max)");
}

const char* symmetryName(Symmetry s) {
    switch (s) {
        case Symmetry::None:
            return "none";
        case Symmetry::Alike:
            return "alike";
        case Symmetry::Alternating:
            return "alternating";
        case Symmetry::Mirror:
            return "mirror";
    }
    return "none";
}

Symmetry parseSymmetry(const std::string& value, const std::string& field) {
    for (Symmetry s : {Symmetry::None, Symmetry::Alike, Symmetry::Alternating, Symmetry::Mirror})
        if (value == symmetryName(s)) return s;
    throw ValidationError(field, "unknown symmetry '" + value + "' (none, alike, alternating or mirror)");
}

const char* objectiveKindName(ObjectiveKind o) {
    switch (o) {
        case ObjectiveKind::WorstSingle:
            return "worst-single";
        case ObjectiveKind::WorstOrder:
            return "worst-order";
        case ObjectiveKind::Fmea:
            return "fmea";
        case ObjectiveKind::MinPower:
            return "min-power";
    }
    return "worst-single";
}

double RotorGeometry::value(VariableKind kind) const {
    switch (kind) {
        case VariableKind::Azimuth:
            return azimuth_deg;
        case VariableKind::ArmLength:
            return armLength_m;
        case VariableKind::Cant:
            return cant_deg;
        case VariableKind::Dihedral:
            return dihedral_deg;
        case VariableKind::Height:
            return height_m;
        case VariableKind::OmegaMax:
            return omegaMax_radps;
    }
    return 0;
}

void RotorGeometry::set(VariableKind kind, double v) {
    switch (kind) {
        case VariableKind::Azimuth:
            azimuth_deg = v;
            break;
        case VariableKind::ArmLength:
            armLength_m = v;
            break;
        case VariableKind::Cant:
            cant_deg = v;
            break;
        case VariableKind::Dihedral:
            dihedral_deg = v;
            break;
        case VariableKind::Height:
            height_m = v;
            break;
        case VariableKind::OmegaMax:
            omegaMax_radps = v;
            break;
    }
}

std::vector<RotorGeometry> rotorGeometries(const Airframe& a) {
    std::vector<RotorGeometry> out;
    for (std::size_t k = 0; k < a.rotors.size(); ++k) {
        const Rotor& r = a.rotors[k];
        const std::string field = "airframe.rotors[" + std::to_string(k) + "]";
        RotorGeometry g;
        g.armLength_m = std::hypot(r.position_m.x(), r.position_m.y());
        if (g.armLength_m < 1e-9)
            throw ValidationError(field + ".position", "the rotor sits on the z axis: it has no arm to optimise");
        const double az = std::atan2(r.position_m.x(), r.position_m.y());
        g.azimuth_deg = az / kDeg;
        g.height_m = r.position_m.z();
        const Eigen::Vector3d u = r.axis.normalized();
        const Eigen::Vector3d er(std::sin(az), std::cos(az), 0), et(std::cos(az), -std::sin(az), 0);
        const double ut = std::clamp(u.dot(et), -1.0, 1.0);
        if (!(u.z() > 0) || std::abs(ut) >= 1.0)
            throw ValidationError(field + ".axis", "the thrust axis does not lean upwards");
        g.cant_deg = std::asin(ut) / kDeg;
        g.dihedral_deg = std::atan2(-u.dot(er), u.z()) / kDeg;
        g.omegaMax_radps = r.omegaMax_radps;
        out.push_back(g);
    }
    return out;
}

Airframe withRotorGeometries(const Airframe& base, const std::vector<RotorGeometry>& geometry) {
    Airframe a = base;
    for (std::size_t k = 0; k < a.rotors.size(); ++k) {
        const RotorGeometry& g = geometry[k];
        const double az = g.azimuth_deg * kDeg, dh = g.dihedral_deg * kDeg, c = g.cant_deg * kDeg;
        const Eigen::Vector3d er(std::sin(az), std::cos(az), 0), et(std::cos(az), -std::sin(az), 0);
        const Eigen::Vector3d n0 = std::cos(dh) * Eigen::Vector3d::UnitZ() - std::sin(dh) * er;
        Rotor& r = a.rotors[k];
        r.position_m = g.armLength_m * er + g.height_m * Eigen::Vector3d::UnitZ();
        r.axis = std::cos(c) * n0 + std::sin(c) * et;
        for (int i = 0; i < 3; ++i)
            if (std::abs(r.axis[i]) < 1e-15) r.axis[i] = 0;
        for (int i = 0; i < 3; ++i)
            if (std::abs(r.position_m[i]) < 1e-15) r.position_m[i] = 0;
        r.omegaMax_radps = g.omegaMax_radps;
    }
    validateAirframe(a);
    return a;
}

VariableBounds defaultBounds(VariableKind kind, const Airframe& start) {
    const int n = std::max(1, start.rotorCount());
    double arm = 0, omega = 0;
    for (const Rotor& r : start.rotors) {
        arm += std::hypot(r.position_m.x(), r.position_m.y());
        omega += r.omegaMax_radps;
    }
    arm /= n;
    omega /= n;
    switch (kind) {
        case VariableKind::Azimuth:
            return {kind, -180.0 / n, 180.0 / n};
        case VariableKind::Cant:
            return {kind, -45, 45};
        case VariableKind::Dihedral:
            return {kind, -30, 30};
        case VariableKind::ArmLength:
            return {kind, 0.5 * arm, 1.5 * arm};
        case VariableKind::Height:
            return {kind, -0.5 * arm, 0.5 * arm};
        case VariableKind::OmegaMax:
            return {kind, 0.5 * omega, 1.5 * omega};
    }
    return {kind, 0, 1};
}

std::vector<FaultCase> objectiveFaults(int rotorCount, const OptimiseSettings& s) {
    const int order = s.objective == ObjectiveKind::WorstSingle ? 1 : s.faultOrder;
    std::vector<FaultCase> faults = enumerateFaultCases(rotorCount, order);
    faults.erase(faults.begin());  // the healthy case
    return faults;
}

namespace {

void validateSettings(const Airframe& start, const OptimiseSettings& s) {
    const int n = start.rotorCount();
    if (s.objective != ObjectiveKind::WorstSingle && (s.faultOrder < 1 || s.faultOrder > n))
        throw ValidationError("fault_order", "must be 1.." + std::to_string(n) + " (the rotor count), got " +
                                                 std::to_string(s.faultOrder));
    if (s.objective != ObjectiveKind::WorstSingle && faultCaseCount(n, s.faultOrder) > 5000)
        throw ValidationError("fault_order", std::to_string(s.faultOrder) + " gives " +
                                                 std::to_string(faultCaseCount(n, s.faultOrder)) +
                                                 " fault cases per evaluation; at most 5000");
    if (!s.rotorFailureProbability.empty()) {
        if (static_cast<int>(s.rotorFailureProbability.size()) != n)
            throw ValidationError("rotor_failure_probability", std::to_string(s.rotorFailureProbability.size()) +
                                                                   " values for " + std::to_string(n) + " rotors");
        for (std::size_t i = 0; i < s.rotorFailureProbability.size(); ++i) {
            const double p = s.rotorFailureProbability[i];
            if (!(p > 0 && p < 1))
                throw ValidationError("rotor_failure_probability[" + std::to_string(i) + "]",
                                      "must lie strictly between 0 and 1, got " + num(p));
        }
    }
    if (s.objective == ObjectiveKind::MinPower && !std::isfinite(s.minMargin))
        throw ValidationError("min_margin", "must be a finite number, got " + num(s.minMargin));
    if (!std::isfinite(s.powerWeight) || s.powerWeight < 0)
        throw ValidationError("power_weight", "must be a finite number >= 0, got " + num(s.powerWeight));
    if (!(s.minHoverThrustRatio >= 0 && s.minHoverThrustRatio <= 1))
        throw ValidationError("min_hover_thrust_ratio", "must lie in 0..1, got " + num(s.minHoverThrustRatio));
    if (!(s.propDiameter_m >= 0 && s.propDiameter_m <= plausible::kPositionMax_m))
        throw ValidationError("prop_diameter", "must be 0..100 m, got " + num(s.propDiameter_m));
    if (s.starts < 1 || s.starts > kMaxStarts)
        throw ValidationError("starts",
                              "must be 1.." + std::to_string(kMaxStarts) + ", got " + std::to_string(s.starts));
    if (s.maxEvaluations < 10 || s.maxEvaluations > kMaxEvaluationsLimit)
        throw ValidationError("max_evaluations", "must be 10.." + std::to_string(kMaxEvaluationsLimit) + ", got " +
                                                     std::to_string(s.maxEvaluations));
    if (s.threads < 0) throw ValidationError("threads", "must not be negative, got " + std::to_string(s.threads));
    if (s.fullActuation && s.controllability.wrench != WrenchModel::Full6D)
        throw ValidationError("full_actuation", "needs the 6d wrench model, the analysis uses 4d");
}

}  // namespace

std::vector<DesignVariable> designVariables(const Airframe& start, const OptimiseSettings& settings) {
    validateAirframe(start);
    validateSettings(start, settings);
    Parametrisation p = parametrise(start, settings);
    // The project's layout must meet the geometric constraints: they are the designer's statements
    // about the frame, and a start that breaks them means one of them is mistyped.
    LayoutEvaluation e;
    hoverSolution(start, settings.controllability.wrench, e);
    for (int i = 0; i < start.rotorCount(); ++i)
        for (int j = i + 1; j < start.rotorCount(); ++j) {
            const double d = (start.rotors[std::size_t(i)].position_m - start.rotors[std::size_t(j)].position_m).norm();
            if (settings.propDiameter_m > d)
                throw ValidationError("prop_diameter", num(settings.propDiameter_m) + " m, but rotors " +
                                                           std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                                                           " of the start layout are " + num(d) +
                                                           " m apart: the start is infeasible");
        }
    if (settings.minHoverThrustRatio > e.hoverThrustRatio)
        throw ValidationError("min_hover_thrust_ratio", num(settings.minHoverThrustRatio) +
                                                            ", but the start layout's is " + num(e.hoverThrustRatio) +
                                                            ": the start is infeasible");
    return p.variables;
}

std::vector<RotorGeometry> geometryOf(const Airframe& start, const OptimiseSettings& settings,
                                      const std::vector<double>& x) {
    const Parametrisation p = parametrise(start, settings);
    if (x.size() != p.variables.size())
        throw ValidationError(
            "values", std::to_string(x.size()) + " values for " + std::to_string(p.variables.size()) + " variables");
    return geometryFromLinks(p, rotorGeometries(start), x);
}

LayoutEvaluation evaluateLayout(const Airframe& airframe, const OptimiseSettings& settings) {
    const std::vector<FaultCase> faults = objectiveFaults(airframe.rotorCount(), settings);
    std::vector<double> margins;
    margins.reserve(faults.size());
    for (const FaultCase& f : faults)
        margins.push_back(caseMargin(analyzeHover(airframe, f, settings.controllability), settings));
    return scoreMargins(airframe, faults, std::move(margins), settings);
}

ExactAnalysis analyseLayout(const Airframe& airframe, const OptimiseSettings& settings) {
    ExactAnalysis x;
    x.airframe = airframe;
    x.geometry = rotorGeometries(airframe);
    const std::vector<FaultCase> faults = objectiveFaults(airframe.rotorCount(), settings);
    const int order = faults.empty() ? 1 : faults.back().order();
    x.table = analyzeFaultTable(airframe, enumerateFaultCases(airframe.rotorCount(), order), settings.controllability);
    std::vector<double> margins;
    x.faultTolerant = true;
    for (const HoverAnalysis& h : x.table.cases) {
        if (h.fault.order() == 0) {
            x.healthyClass = h.hoverClass;
            x.healthyMargin = h.margin;
            continue;
        }
        margins.push_back(caseMargin(h, settings));
        x.faultTolerant = x.faultTolerant && h.hoverClass == HoverClass::Controllable && fullyActuated(h, settings);
    }
    x.evaluation = scoreMargins(airframe, faults, std::move(margins), settings);
    return x;
}

namespace {

// Progress of the whole multi-start: the pool's stage with the best objective so far, the fraction
// from the evaluations spent.
class MultiStartProgress : public ProgressSink {
public:
    MultiStartProgress(ProgressSink* whole, long budget) : whole_(whole), budget_(budget) {}
    void report(double fraction, std::string_view stage) override {
        if (!whole_) return;
        const double spent = double(evaluations.load()) / double(budget_);
        std::string text(stage);
        {
            std::lock_guard lock(mutex_);
            if (haveBest_) text += ", best objective " + num(best_);
        }
        whole_->report(0.95 * std::clamp(std::max(fraction, spent), 0.0, 1.0), text);
    }
    bool isCancelled() const override { return whole_ && whole_->isCancelled(); }
    void offer(double objective) {
        std::lock_guard lock(mutex_);
        if (!haveBest_ || objective > best_) best_ = objective;
        haveBest_ = true;
    }
    std::atomic<long> evaluations{0};

private:
    ProgressSink* whole_;
    long budget_;
    std::mutex mutex_;
    bool haveBest_ = false;
    double best_ = 0;
};

const char* stopReason(nlopt_result r) {
    switch (r) {
        case NLOPT_SUCCESS:
            return "success";
        case NLOPT_STOPVAL_REACHED:
            return "stopval reached";
        case NLOPT_FTOL_REACHED:
            return "ftol reached";
        case NLOPT_XTOL_REACHED:
            return "xtol reached";
        case NLOPT_MAXEVAL_REACHED:
            return "max evaluations";
        case NLOPT_MAXTIME_REACHED:
            return "max time";
        case NLOPT_ROUNDOFF_LIMITED:
            return "roundoff limited";
        case NLOPT_FORCED_STOP:
            return "forced stop";
        default:
            return "failure";
    }
}

// One start: COBYLA on the variables normalised to [0, 1] (and, for the worst-case objectives, the
// epigraph variable t: maximise t subject to t <= margin_f for every fault f).
struct StartProblem {
    const Airframe* start = nullptr;
    const OptimiseSettings* settings = nullptr;
    const Parametrisation* parametrisation = nullptr;
    const std::vector<RotorGeometry>* g0 = nullptr;
    std::vector<FaultCase> faults;
    bool epigraph = false;
    ProgressSink* cancel = nullptr;
    MultiStartProgress* progress = nullptr;
    nlopt_opt opt = nullptr;
    std::exception_ptr error;

    // The last evaluated point (COBYLA asks for the objective and the constraints at the same x).
    std::vector<double> lastZ;
    LayoutEvaluation last;
    StartRun* run = nullptr;
    bool haveFeasible = false, haveAny = false;
    double bestObjective = 0, bestViolation = 0;

    std::vector<double> values(const double* z) const {
        std::vector<double> x;
        for (std::size_t i = 0; i < parametrisation->variables.size(); ++i) {
            const DesignVariable& v = parametrisation->variables[i];
            x.push_back(v.lower + std::clamp(z[i], 0.0, 1.0) * (v.upper - v.lower));
        }
        return x;
    }

    const LayoutEvaluation& at(const double* z) {
        const std::size_t n = parametrisation->variables.size();
        if (lastZ.size() == n && std::equal(lastZ.begin(), lastZ.end(), z)) return last;
        throwIfCancelled(cancel);
        lastZ.assign(z, z + n);
        const std::vector<double> x = values(z);
        try {
            const Airframe a = withRotorGeometries(*start, geometryFromLinks(*parametrisation, *g0, x));
            std::vector<double> margins;
            margins.reserve(faults.size());
            for (const FaultCase& f : faults)
                margins.push_back(caseMargin(analyzeHover(a, f, settings->controllability), *settings));
            last = scoreMargins(a, faults, std::move(margins), *settings);
        } catch (const ValidationError& e) {
            // Rotors moved onto each other: no airframe, the worst possible point.
            last = LayoutEvaluation{};
            last.margins.assign(faults.size(), -start->hoverThrust_N());
            last.worstMargin = -start->hoverThrust_N();
            last.objective = -start->hoverThrust_N();
            last.violation = std::numeric_limits<double>::max();
            last.infeasibility = e.what();
        }
        ++run->evaluations;
        ++progress->evaluations;
        run->history.push_back(last.objective);
        const bool better = last.feasible() ? (!haveFeasible || last.objective > bestObjective)
                                            : (!haveFeasible && (!haveAny || last.violation < bestViolation));
        if (better) {
            run->values = x;
            run->objective = last.objective;
            run->feasible = last.feasible();
            run->violation = last.violation;
            if (last.feasible()) {
                haveFeasible = true;
                bestObjective = last.objective;
                progress->offer(last.objective);
            } else {
                bestViolation = last.violation;
            }
        }
        haveAny = true;
        run->bestHistory.push_back(haveFeasible ? bestObjective : std::numeric_limits<double>::quiet_NaN());
        if (run->evaluations == 1) run->startObjective = last.objective;
        return last;
    }

    template <class Body>
    void guarded(Body body) {
        if (error) return;
        try {
            body();
        } catch (...) {
            error = std::current_exception();
            nlopt_force_stop(opt);
        }
    }
};

double objectiveCallback(unsigned n, const double* y, double* grad, void* data) {
    (void)grad;  // derivative-free
    auto* p = static_cast<StartProblem*>(data);
    double value = 0;
    p->guarded([&] {
        const LayoutEvaluation& e = p->at(y);
        value = p->epigraph ? y[n - 1] - p->settings->powerWeight * (1.0 - e.hoverThrustRatio) : e.objective;
    });
    return value;
}

void constraintCallback(unsigned m, double* result, unsigned n, const double* y, double* grad, void* data) {
    (void)grad;
    (void)n;
    auto* p = static_cast<StartProblem*>(data);
    std::fill(result, result + m, 0.0);
    p->guarded([&] {
        const LayoutEvaluation& e = p->at(y);
        const OptimiseSettings& s = *p->settings;
        unsigned i = 0;
        if (p->epigraph)
            for (double margin : e.margins) result[i++] = y[n - 1] - margin;
        if (s.objective == ObjectiveKind::MinPower)
            for (double margin : e.margins) result[i++] = s.minMargin - margin;
        if (s.propDiameter_m > 0) result[i++] = (s.propDiameter_m - e.minRotorDistance_m) / s.propDiameter_m;
        result[i++] = s.minHoverThrustRatio - e.hoverThrustRatio;
    });
}

void runStart(StartProblem& problem, const std::vector<double>& z0) {
    const std::size_t nx = problem.parametrisation->variables.size();
    const std::size_t dim = nx + (problem.epigraph ? 1 : 0);
    const OptimiseSettings& s = *problem.settings;
    nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, unsigned(dim));
    if (!opt) throw SolverError("NLopt could not create a COBYLA problem");
    struct Destroy {
        nlopt_opt o;
        ~Destroy() { nlopt_destroy(o); }
    } destroy{opt};
    problem.opt = opt;
    std::vector<double> lower(dim, 0.0), upper(dim, 1.0), step(dim, 0.1), y(z0);
    const double scale = std::max(1.0, problem.start->hoverThrust_N());
    if (problem.epigraph) {
        lower[nx] = -2 * scale;
        upper[nx] = 2 * scale;
        step[nx] = 0.02;
        y.push_back(problem.at(z0.data()).worstMargin);
        y[nx] = std::clamp(y[nx], lower[nx], upper[nx]);
    }
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_xtol_abs1(opt, 1e-6);
    nlopt_set_maxeval(opt, s.maxEvaluations);
    nlopt_set_max_objective(opt, objectiveCallback, &problem);
    unsigned constraints = 1 + (s.propDiameter_m > 0 ? 1u : 0u);
    if (problem.epigraph || s.objective == ObjectiveKind::MinPower) constraints += unsigned(problem.faults.size());
    const std::vector<double> tolerance(constraints, 0.0);
    nlopt_add_inequality_mconstraint(opt, constraints, constraintCallback, &problem, tolerance.data());
    double value = 0;
    const nlopt_result r = nlopt_optimize(opt, y.data(), &value);
    if (problem.error) std::rethrow_exception(problem.error);
    problem.run->stop = stopReason(r);
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && problem.run->evaluations == 0)
        throw SolverError(std::string("COBYLA failed: ") + stopReason(r));
}

}  // namespace

OptimiseResult runGeometryOptimisation(const Airframe& start, const OptimiseSettings& settings,
                                       ProgressSink* progress) {
    OptimiseResult result;
    result.settings = settings;
    result.variables = designVariables(start, settings);
    const Parametrisation parametrisation = parametrise(start, settings);
    const std::vector<RotorGeometry> g0 = rotorGeometries(start);
    const std::vector<FaultCase> faults = objectiveFaults(start.rotorCount(), settings);
    const std::size_t nx = result.variables.size();

    // Start points in [0, 1]^nx: the project's layout (clamped into the bounds), then draws from the seed.
    std::vector<std::vector<double>> z0(static_cast<std::size_t>(settings.starts));
    for (int k = 0; k < settings.starts; ++k) {
        std::uint64_t state = settings.seed * 0x100000001B3ull + std::uint64_t(k);
        for (std::size_t i = 0; i < nx; ++i) {
            const DesignVariable& v = result.variables[i];
            z0[std::size_t(k)].push_back(k == 0 ? std::clamp((v.start - v.lower) / (v.upper - v.lower), 0.0, 1.0)
                                                : unitUniform(state));
        }
    }
    result.runs.resize(z0.size());
    MultiStartProgress multi(progress, long(settings.starts) * settings.maxEvaluations);
    ParallelSettings pool;
    pool.threads = settings.threads;
    pool.itemName = "starts done:";
    parallelFor(z0.size(), pool, &multi, [&](std::size_t k, ProgressSink* sink) {
        StartRun& run = result.runs[k];
        run.index = int(k);
        StartProblem problem;
        problem.start = &start;
        problem.settings = &settings;
        problem.parametrisation = &parametrisation;
        problem.g0 = &g0;
        problem.faults = faults;
        problem.epigraph =
            settings.objective == ObjectiveKind::WorstSingle || settings.objective == ObjectiveKind::WorstOrder;
        problem.cancel = sink;
        problem.progress = &multi;
        problem.run = &run;
        for (std::size_t i = 0; i < nx; ++i) {
            const DesignVariable& v = result.variables[i];
            run.startValues.push_back(v.lower + z0[k][i] * (v.upper - v.lower));
        }
        runStart(problem, z0[k]);
    });

    // The best start: the feasible one with the largest objective (the first among equals), else the
    // one closest to feasible.
    int best = 0;
    for (std::size_t k = 1; k < result.runs.size(); ++k) {
        const StartRun& r = result.runs[k];
        const StartRun& b = result.runs[std::size_t(best)];
        if (r.feasible != b.feasible ? r.feasible
                                     : (r.feasible ? r.objective > b.objective : r.violation < b.violation))
            best = int(k);
    }
    result.bestRun = best;
    result.feasible = result.runs[std::size_t(best)].feasible;
    result.values = result.runs[std::size_t(best)].values;
    for (const StartRun& r : result.runs) result.evaluations += r.evaluations;
    reportProgress(progress, 0.96, "exact analysis of the start and the optimum");
    throwIfCancelled(progress);
    result.start = analyseLayout(start, settings);
    result.optimum =
        analyseLayout(withRotorGeometries(start, geometryFromLinks(parametrisation, g0, result.values)), settings);
    reportProgress(progress, 1.0, "done");
    return result;
}

}  // namespace mavrisk::optimise
