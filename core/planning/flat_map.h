#pragma once
// The flat maps: the wrench [T, tau_x, tau_y, tau_z] a planned flat-output sample needs, on the
// paper's linearised model (Sec. 2.4) or exactly for the rigid body (beyond the paper). The one
// place for these equations.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/analysis/trajectory.h"

namespace mavrisk::planning {

// Linearised flat mapping (Sec. 2.4): wrench = [m g, 0, 0, 0] + M(psi) [z'', x'''', y'''', psi''].
Eigen::Matrix4d flatWrenchMatrix(const Airframe& airframe, double psiRef_rad);
Eigen::Vector4d flatWrench(const Airframe& airframe, const FlatOutputSample& s, double psiRef_rad);

// Exact flat mapping of the rigid body of eqs. (3)-(9) (beyond the paper). From the flat outputs'
// acceleration a, jerk j, snap s and yaw psi, psi', psi'':
//   f = m (a + g e_z), T = |f|, body z = f / T;
//   attitude R = Rz(psi) Ry(theta) Rx(phi) (ZYX, eq. 4) with its z axis along f at the yaw psi,
//     theta = atan2(f'_x, f_z), phi = atan2(-f'_y, |(f'_x, f_z)|), f' = Rz(-psi) f: the convention of
//     the simulation's exact attitude reference (core/sim/controller.h, tiltForAcceleration), without
//     its 0.1 g floor on f_z (the planner must see the true need);
//   Euler rates from the jerk and Euler accelerations from the snap (chain rule through the map
//     above), body rates omega = W(phi, theta) [phi', theta', psi'] (the inverse of eqs. 5-6),
//     omega' its time derivative;
//   tau = J omega' + omega x J omega (eq. 9 solved for the torque).
// The rotors' gyroscopic term of eq. (9), omega x h_rotors, is NOT included: h_rotors depends on
// the individual rotor speeds (the allocation), not on the wrench; docs/findings.md ("Every plan of both models") gives
// its size on the default plan.
// The derivatives (the Jacobian below, and the time derivatives) are exact: computed by forward
// propagation of second-order Taylor jets in time whose coefficients are dual numbers (analytic
// derivatives by the chain rule, no finite differences).
// With the air (PlannerAerodynamics enabled) the map also needs the velocity, see below.
constexpr int kExactFeatureCount = 12;
// Features: [a_x, a_y, a_z, j_x, j_y, j_z, s_x, s_y, s_z, psi, psi', psi''] of one sample.
using ExactFeatures = Eigen::Matrix<double, kExactFeatureCount, 1>;
ExactFeatures exactFeatures(const FlatOutputSample& s);

// The air of the exact flat wrench (beyond the paper). Off: the vacuum, the map above bit for bit.
// On: body drag and rotor drag at the planned velocity through a steady design wind, with the
// airframe's aerodynamic coefficients and the plant's drag model (core/sim/aerodynamics.h,
// sim::Plant::aerodynamicWrench), after Faessler, Franchi and Scaramuzza (RA-L 2018): the vehicle
// stays differentially flat, and the wrench follows from the flat outputs and the velocity v.
//   In the body frame, v_b = R' (v - wind):
//     body drag D_b = -0.5 rho Cd_i A_i |v_b,i| v_b,i per body axis (exact: the plant's law);
//     rotor drag D_r = -k_drag Omega_bar sum_i theta_i (I - a_i a_i') v_b and, per rotor, the
//       rolling moment -theta_i Omega_bar k_roll v_perp,i and the drag's moment r_i x F_i at the
//       hub velocity v_b + omega x r_i (the plant's law).
//   The force balance m (a + g e_z) = R (T e_z + D_b + D_r) fixes the tilt (phi, theta) and T at the
//   yaw psi: three equations, solved by Newton's method (no closed form with quadratic drag);
//   their time derivatives and gradients by the implicit function theorem, carried exactly by
//   chord iterations on the Taylor jets (so the Jacobian below includes d wrench / d v);
//   tau = J omega' + omega x J omega - M_aero.
// Approximated: rotor drag scales with each rotor's speed, which depends on the allocation the
// plan does not fix. The map closes it with every rotor at the equal speed that gives the thrust,
// Omega_bar = sqrt(T / sum_i theta_i b_i a_i,z): at a fixed thrust sum_i Omega_i differs from
// n Omega_bar only at second order in the spread of the speeds (and never exceeds it, by
// Cauchy-Schwarz), but the yaw moment of the rotors' drag, -k_drag (sum_i Omega_i r_i) x v_perp,
// is first order in it and is left out. The hub velocity term omega x r_i enters the moment only
// (in the force it sums to zero when sum_i theta_i r_i = 0, as on every symmetric frame). Ground
// effect is not modelled in the planner (it plans away from the ground).
struct PlannerAerodynamics {
    bool enabled = false;
    double airDensity_kgpm3 = 1.225;  // ISA sea level
    // Steady design winds in {g} (ENU, the air's velocity); empty: calm air. The plan's inequalities
    // hold at every sample for each of them (one exact wrench per wind).
    std::vector<Eigen::Vector3d> designWinds_mps;
    bool operator==(const PlannerAerodynamics&) const = default;
    int windCount() const { return enabled && !designWinds_mps.empty() ? static_cast<int>(designWinds_mps.size()) : 1; }
    Eigen::Vector3d wind(int i) const {
        return enabled && !designWinds_mps.empty() ? designWinds_mps[static_cast<std::size_t>(i)]
                                                   : Eigen::Vector3d::Zero();
    }
};
constexpr double kMaxDesignWind_mps = 50;  // plausibility bound (as the simulation's wind)
constexpr int kMaxDesignWinds = 64;
// Throws ValidationError naming `path`.air_density / .design_winds[i] / .aerodynamics.
void validatePlannerAerodynamics(const PlannerAerodynamics& air, const std::string& path);

struct ExactFlatState {
    Eigen::Vector4d wrench = Eigen::Vector4d::Zero();     // [T, tau_x, tau_y, tau_z] [N, N m]
    Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();  // [phi, theta, psi] (ZYX)
    Eigen::Vector3d eulerRate_radps = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega_radps = Eigen::Vector3d::Zero();      // body rates
    Eigen::Vector3d omegaDot_radps2 = Eigen::Vector3d::Zero();  // their time derivative
    Eigen::Matrix<double, 4, kExactFeatureCount> jacobian;      // d wrench / d features (if asked)
    // With the air: d wrench / d velocity (if asked; zero without), the aerodynamic force and moment
    // in the body frame and the equal rotor speed of the closure.
    Eigen::Matrix<double, 4, 3> velocityJacobian = Eigen::Matrix<double, 4, 3>::Zero();
    Eigen::Vector3d aeroForce_N = Eigen::Vector3d::Zero();
    Eigen::Vector3d aeroMoment_Nm = Eigen::Vector3d::Zero();
    double rotorSpeed_radps = 0;
};
ExactFlatState exactFlatState(const Airframe& airframe, const FlatOutputSample& s, bool withJacobian = false);
Eigen::Vector4d exactFlatWrench(const Airframe& airframe, const FlatOutputSample& s);
// In the air (the velocity is the sample's dq[0..2]) at its design wind `wind` (an index of
// air.designWinds_mps; calm air when the list is empty); air.enabled false: the overloads above.
// Throws SolverError when the force balance has no solution (the drag exceeds what a tilt can hold).
ExactFlatState exactFlatState(const Airframe& airframe, const PlannerAerodynamics& air, const FlatOutputSample& s,
                              bool withJacobian = false, int wind = 0);
Eigen::Vector4d exactFlatWrench(const Airframe& airframe, const PlannerAerodynamics& air, const FlatOutputSample& s,
                                int wind = 0);
// The flat sample whose features (exactFeatures) are f (other fields zero).
FlatOutputSample flatSampleOfFeatures(const ExactFeatures& f);

enum class WrenchModel { Linearised, Exact };
const char* wrenchModelName(WrenchModel m);  // "linearised" / "exact"
// Throws ValidationError(field, ...) for anything but "linearised" / "exact".
WrenchModel parseWrenchModel(const std::string& text, const std::string& field);

}  // namespace mavrisk::planning
