#pragma once
// Recursive least-squares estimation of the rotor capacities theta from angular-rate data
// (Sec. 4.1, eqs. 34-40) with exponential forgetting.
#include <Eigen/Core>

#include "core/sim/plant.h"

namespace mavrisk::sim {

// Rotor speeds the regressor Psi^r (36) is built from.
enum class RegressorSpeeds {
    // The rotor-speed sensors: theta is then the propeller's effectiveness at the speed it actually
    // turns, and a dead motor (turning at 0) leaves theta unobservable instead of showing a fault.
    Measured,
    // The speeds healthy motors reach from the commands through the known motor lag (default):
    // theta is then the effectiveness of motor and propeller relative to the command, as in eq. (41)
    // where Omega_s is the allocation's output, and a stopped motor reads as theta = 0. Without
    // sensor noise it equals Measured for every fault that leaves the motors running.
    Expected,
};
const char* regressorSpeedsName(RegressorSpeeds s);  // "measured" | "expected"

struct EstimationSettings {
    bool enabled = true;    // false: fault-ignorant controller (theta_hat stays nominal)
    double memory_s = 0.8;  // forgetting factor lambda = exp(-dt / memory) (paper: 0.8 s)
    // Prior variance p0 of each capacity around its nominal value: the information matrix forgets
    // towards I / p0 instead of towards zero, so directions the flight does not excite stay at the
    // nominal capacities instead of winding the covariance up (normalised regression units).
    double priorVariance = 10.0;
    double filterTimeConstant_s = 0.01;  // same low-pass on both sides of the regression; 0: none
    // Also use the thrust equation (first row of eq. 33) with the accelerometer's specific force.
    // The paper uses the three torque rows (34) only; near hover they cannot tell a common scaling
    // of all capacities, and a fault gets spread over several rotors (false: the paper's scheme).
    bool useThrust = true;
    // Persistent excitation: a sinusoidal dither of the squared rotor speeds, projected onto the
    // null space of B = A diag(theta_hat) so the demanded wrench is unchanged; amplitude as a
    // fraction of the hover squared speed (0: off, the paper's scheme). Without it a rotor the
    // estimate calls dead is never spun again, so its capacity can no longer be observed.
    // Rotor i dithers at excitationFrequency_Hz * (1 + 0.37 i).
    double excitation = 0.05;
    double excitationFrequency_Hz = 2.0;
    RegressorSpeeds regressorSpeeds = RegressorSpeeds::Expected;
    bool operator==(const EstimationSettings&) const = default;
};

// What the estimator knows of the plant besides the airframe (the simulation passes the plant's).
struct EstimatorPlantModel {
    double motorTimeConstant_s = 0.02;    // first-order motor lag, for RegressorSpeeds::Expected
    bool rotorAccelerationTorque = true;  // the known reaction torque dh/dt of measured speed changes
};

// Exponentially forgetting least squares in information form: after each sample
//   R = lambda R + (1 - lambda) I / p0 + Phi^T Phi,  r = lambda r + (1 - lambda) theta0 / p0 + Phi^T y,
//   theta_hat = R^{-1} r,
// i.e. eq. (40) over the data weighted by lambda^age plus a ridge towards the nominal theta0.
// Per sample: tau(i) of eq. (37) from the measured rates (difference quotient over the step, plus
// the known rotor terms from the measured rotor speeds: gyroscopic P x h and, when the plant has it,
// the reaction dh/dt of their acceleration) against the regressor Psi^r(i) = A_{1..3} diag(Omega_s(i))
// of eq. (36), both averaged over the step (trapezoid) and low-passed alike, rows normalised by
// the hover torque scale of each axis. With useThrust, m * a_z against A_T diag(Omega_s) as a 4th row.
class RotorCapacityEstimator {
public:
    RotorCapacityEstimator(const Airframe& airframe, const EstimationSettings& settings, double step_s,
                           const RotorVector& thetaInitial, const EstimatorPlantModel& model = {});

    // Feeds one sample measured at the current time: body rates, rotor speeds and the specific force
    // along body z (accelerometer; used only with useThrust).
    void update(const Eigen::Vector3d& rates_radps, const RotorVector& rotorSpeed_radps,
                double specificForceZ_mps2 = 0);
    // The speed references sent to the motors for the coming step (advances the expected speeds
    // of RegressorSpeeds::Expected; no effect with Measured).
    void commanded(const RotorVector& speedRef_radps);
    // The estimate clipped to the physical range [0, 1] (what the allocation uses).
    const RotorVector& estimate() const { return estimate_; }
    const RotorVector& rawEstimate() const { return theta_; }
    using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;
    // Information matrix R = P^{-1} of the normalised regression (full symmetric copy).
    Matrix information() const { return R_.selfadjointView<Eigen::Lower>(); }

private:
    bool solveCholesky();
    using Regressor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, kMaxRotors>;
    using Output = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

    int m_, rows_;
    EstimationSettings settings_;
    double h_, lambda_, alpha_, mass_kg_;
    Regressor A_;  // rows of A used: torques (eq. 34), and thrust first when useThrust
    Eigen::Vector3d inertia_kgm2_;
    Output rowScale_;
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors> rotorMomentumAxes_;  // -s_i I_r a_i
    bool accelerationTorque_;
    double lagFactor_;  // expected-speed update per step: 1 - exp(-h / tau) (1: ideal motors)
    RotorVector theta_, estimate_, prior_, omegaMax_, expected_, prevSpeed_;
    bool expectedPrimed_ = false;
    Matrix R_;  // information matrix (lower triangle kept)
    Matrix L_;  // its Cholesky factor
    RotorVector invDiag_;
    RotorVector r_;  // information vector: R theta = r

    bool havePrevious_ = false, filterPrimed_ = false;
    Eigen::Vector3d prevRates_ = Eigen::Vector3d::Zero();
    Output prevTerm_;
    Regressor prevPhi_, phiFiltered_;
    Output yFiltered_;
};

}  // namespace mavrisk::sim
