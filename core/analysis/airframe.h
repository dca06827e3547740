#pragma once
// Airframe model: rotors (position, axis, spin, coefficients, limits, capacity) and rigid body.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace mavrisk {

// Spin seen from above. The paper's P rotors are CCW, its N rotors CW (docs/paper-errata.md).
enum class Spin { CW, CCW };

const char* spinName(Spin s);  // "CW" / "CCW"
// Yaw-torque sign s of eq. (13): +1 for CW (N), -1 for CCW (P).
inline double yawSign(Spin s) { return s == Spin::CW ? 1.0 : -1.0; }

struct Rotor {
    Eigen::Vector3d position_m{0, 0, 0};  // body frame: x forward, y left, z up
    Eigen::Vector3d axis{0, 0, 1};        // thrust direction (normalised by the model)
    Spin spin = Spin::CCW;
    double thrustCoefficient = 0;  // b [N s^2/rad^2]
    double dragCoefficient = 0;    // d [N m s^2/rad^2]
    double omegaMax_radps = 0;     // speed limit [rad/s]
    double capacity = 1;           // theta in [0, 1]; 1 healthy, 0 failed
    // The share of its thrust a rotor keeps in another's downwash (the lower rotor of a coaxial
    // pair), in (0, 1]: thrust = coaxialEfficiency b omega^2; the drag torque d omega^2 is kept.
    double coaxialEfficiency = 1;
    // b as the airframe sees it: thrust per squared speed, the coaxial efficiency included.
    double effectiveThrustCoefficient() const { return coaxialEfficiency * thrustCoefficient; }
    bool operator==(const Rotor&) const = default;
};

constexpr int kMaxRotors = 24;

// Physical plausibility ranges, documented in resources/project.schema.json and
// docs/project-format.md: beyond them a value is a typo or a unit mistake, and the analysis would leave the range of
// double arithmetic (squared speeds times coefficients) or give meaningless classes.
namespace plausible {
constexpr double kMassMin_kg = 1e-5, kMassMax_kg = 1e4;
constexpr double kGravityMin = 0.01, kGravityMax = 100;                     // m/s^2
constexpr double kInertiaMin = 1e-9, kInertiaMax = 1e5;                     // kg m^2
constexpr double kRotorInertiaMax = 100;                                    // kg m^2
constexpr double kPositionMax_m = 100;                                      // |x|, |y|, |z|
constexpr double kAxisMax = 1e6;                                            // |component| before normalising
constexpr double kThrustCoefficientMin = 1e-12, kThrustCoefficientMax = 1;  // N s^2/rad^2
constexpr double kDragCoefficientMin = 1e-14, kDragCoefficientMax = 1;      // N m s^2/rad^2
constexpr double kOmegaMaxMin = 1, kOmegaMaxMax = 1e5;                      // rad/s
constexpr double kBodyDragCoefficientMax = 10;                              // Cd per body axis
constexpr double kReferenceAreaMax_m2 = 100;                                // m^2
constexpr double kRotorDragCoefficientMax = 1;                              // N s^2/(rad m)
constexpr double kRollingMomentCoefficientMax = 1;                          // N s^2/rad
constexpr double kRotorRadiusMax_m = 10;                                    // m
}  // namespace plausible

// Aerodynamic properties of the airframe, used by the simulation when its aerodynamics is on (all
// 0: none). Every rotor has the same propeller.
struct AerodynamicCoefficients {
    Eigen::Vector3d bodyDragCoefficient{0, 0, 0};  // Cd per body axis [-]
    Eigen::Vector3d referenceArea_m2{0, 0, 0};     // A per body axis [m^2]: F_i = -0.5 rho Cd_i A_i |v_i| v_i
    // RotorS / PX4 Gazebo motor model: F = -Omega k_drag v_perp, M = -Omega k_roll v_perp per rotor.
    double rotorDragCoefficient = 0;      // k_drag [N s^2/(rad m)]
    double rollingMomentCoefficient = 0;  // k_roll [N s^2/rad]
    double rotorRadius_m = 0;             // R of the ground effect (0: none)
    bool operator==(const AerodynamicCoefficients&) const = default;
};

struct Airframe {
    std::string name;
    double mass_kg = 0;
    double gravity_mps2 = 9.81;
    Eigen::Vector3d inertia_kgm2{0, 0, 0};  // diag(Ixx, Iyy, Izz)
    double rotorInertia_kgm2 = 0;           // I_zzm of one rotor (0: gyroscopic term off)
    std::vector<Rotor> rotors;
    AerodynamicCoefficients aerodynamics;

    int rotorCount() const { return static_cast<int>(rotors.size()); }
    double hoverThrust_N() const { return mass_kg * gravity_mps2; }
    Eigen::VectorXd capacities() const;
    Eigen::VectorXd omegaMaxSquared() const;  // upper bounds of Omega_s [rad^2/s^2]
    bool operator==(const Airframe&) const = default;
};

// Throws ValidationError naming the field ("rotors[3].omega_max") when the airframe is unusable:
// NaN/inf, non-positive mass, gravity, inertia or coefficients, capacity outside [0,1],
// zero-length axis, coincident rotors (coaxial ones differ in z), a coaxial efficiency outside
// (0, 1], no rotors or more than kMaxRotors.
void validateAirframe(const Airframe& airframe);

// The paper's symmetric planar frames (Sec. 2.3): 2n rotors on arms of length l, rotor k at
// angle 360k/(2n) from +y towards +x, spins from a string of P (CCW) and N (CW).
struct SymmetricFrameSpec {
    std::string name;
    int rotorCount = 8;
    double armLength_m = 0.211;
    std::string spins = "PPNNPPNN";
    double thrustCoefficient = 8.5485e-6;
    double dragCoefficient = 1.3678e-7;
    double omegaMax_radps = 874;
    double mass_kg = 1.8;
    double gravity_mps2 = 9.81;
    Eigen::Vector3d inertia_kgm2{0.0429, 0.0429, 0.0748};
    double rotorInertia_kgm2 = 2e-5;
};

Airframe makeSymmetricAirframe(const SymmetricFrameSpec& spec);

// The paper's five airframes with its parameters (Sec. 3.3).
struct Preset {
    std::string id;           // "octo-ppnnppnn"
    std::string description;  // "Octocopter PPNNPPNN (paper Sec. 3.3.3)"
    SymmetricFrameSpec spec;
};
const std::vector<Preset>& paperPresets();
const Preset* findPreset(const std::string& id);

}  // namespace mavrisk
