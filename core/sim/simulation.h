#pragma once
// Closed-loop flight simulation (Sec. 2.4 and 4): nonlinear plant, PD tracking, allocation, RLS
// capacity estimation and mid-flight rotor faults, as a cancellable job.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/analysis/faults.h"
#include "core/analysis/trajectory.h"
#include "core/base/progress.h"
#include "core/sim/aerodynamics.h"
#include "core/sim/controller.h"
#include "core/sim/fault_detection.h"
#include "core/sim/plant.h"
#include "core/sim/rls.h"

namespace mavrisk::sim {

// Bounds of one run: simulated time, RK4 steps and kept time-series rows.
constexpr double kMaxDuration_s = 3600;
constexpr double kMinStep_s = 1e-5;
constexpr long long kMaxSteps = 20000000;
constexpr long long kMaxOutputRows = 2000000;

// Plausible PD gains (SimulationSettings::gains): proportional gains in (0, kMaxProportionalGain]
// [1/s^2], a natural frequency of at most 1000 rad/s; derivative gains in [0, kMaxDerivativeGain]
// [1/s]. The defaults are 4 to 144 and 4 to 24.
constexpr double kMaxProportionalGain = 1e6;
constexpr double kMaxDerivativeGain = 1e4;

// What a fault event does to its rotor.
enum class FaultKind {
    // The propeller is damaged (the paper's theta): from the event the rotor's thrust and drag are
    // scaled by `capacity` while it keeps following its command (0 failed, in between partial).
    Capacity,
    // The motor is dead: its speed decays to 0 through the motor lag, with thrust, drag and both
    // rotor-inertia terms following the speed; `capacity` is not used. A later capacity event on
    // the same rotor restarts the motor.
    Stopped,
};
const char* faultKindName(FaultKind k);  // "capacity" | "stopped"

// At time_s the rotor (0-based) gets the fault.
struct FaultEvent {
    double time_s = 0;
    int rotor = 0;
    double capacity = 0;  // Capacity: the rotor's capacity from time_s on
    FaultKind kind = FaultKind::Capacity;
    bool operator==(const FaultEvent&) const = default;
};

// Physics of the plant beyond the paper's model.
struct PlantModel {
    // The reaction torque of rotor acceleration, -I_r sigma_i dOmega_i/dt about each rotor axis
    // (false: the paper's model, which leaves it out).
    bool rotorAccelerationTorque = true;
    bool operator==(const PlantModel&) const = default;
};

// The events of a timed fault case: one per rotor, all at its time ("1,6@4" -> rotors 1 and 6 at 4 s).
std::vector<FaultEvent> faultEvents(const TimedFault& fault);
// A timed fault of the one grammar (core/analysis/faults.h), or "F:stopped@T": the motors of every rotor of F
// stop at T (kind Stopped) — "3:stopped@5", "1,6:stopped@4". ValidationError naming `what` and the spec.
std::vector<FaultEvent> parseFaultEvents(const std::string& spec, int rotorCount, const std::string& what);

// Standard deviations of zero-mean Gaussian sensor noise (all 0: no noise).
struct SensorNoise {
    double position_m = 0;
    double velocity_mps = 0;
    double attitude_rad = 0;
    double gyro_radps = 0;          // body rates, used by the controller and the estimator
    double rotorSpeed_radps = 0;    // rotor speeds seen by the estimator
    double accelerometer_mps2 = 0;  // specific force along body z (estimator with use_thrust)
    std::uint64_t seed = 1;
    bool any() const {
        return position_m > 0 || velocity_mps > 0 || attitude_rad > 0 || gyro_radps > 0 || rotorSpeed_radps > 0 ||
               accelerometer_mps2 > 0;
    }
    bool operator==(const SensorNoise&) const = default;
};

// Conditions that end a run as a crash.
struct CrashLimits {
    double groundHeight_m = 0;       // altitude below this: ground contact
    double maxTilt_rad = 1.3962634;  // |roll| or |pitch| beyond this (80 deg): attitude lost
    double maxPositionError_m = 10;  // distance to the reference beyond this: tracking lost
    bool operator==(const CrashLimits&) const = default;
};

struct SimulationSettings {
    double step_s = 1e-3;               // fixed RK4 step (and control period)
    double duration_s = 0;              // 0: the reference's duration
    double motorTimeConstant_s = 0.02;  // first-order rotor-speed lag; 0: ideal motors
    PlantModel plant;
    // Drag, ground effect, wind, turbulence and gusts (aerodynamics.h); off: the paper's vacuum.
    AerodynamicsSettings air;
    double outputInterval_s = 0.01;  // time-series spacing; 0: every step
    PdGains gains;
    AllocationMethod allocation = AllocationMethod::PseudoInverse;
    // small-angle: the paper's eq. (26); exact: thrust-vector inversion for steep manoeuvres
    // (see controller.h).
    AttitudeReference attitudeReference = AttitudeReference::SmallAngle;
    // The exact reference's attitude error (controller.h): tilt-prioritised or geometric.
    AttitudeErrorLaw attitudeError = AttitudeErrorLaw::TiltPrioritised;
    EstimationSettings estimation;
    // Which capacities the allocation is given (fault_detection.h). ideal and delay bypass the
    // estimator and its excitation, to separate the cost of estimation from the limits of the plan.
    DetectionSettings detection;
    SensorNoise noise;
    CrashLimits limits;
    std::vector<FaultEvent> faults;
    bool operator==(const SimulationSettings&) const = default;
};

// Throws ValidationError naming the field as in the project file ("simulation.faults[1].rotor").
void validateSimulationSettings(const SimulationSettings& settings, int rotorCount,
                                const std::string& path = "simulation");

// One row of the time series.
struct SimulationSample {
    double t_s = 0;
    Eigen::Vector3d refPosition_m, position_m, positionError_m;  // error = reference - actual
    Eigen::Vector3d refEuler_rad, euler_rad;                     // roll/pitch references from eq. (26)
    Eigen::Vector3d worldVelocity_mps, bodyVelocity_mps;         // in {g} (eq. 3) and [u, v, w] in the body
    Eigen::Vector3d rates_radps;                                 // body rates [P, Q, R]
    // thetaTrue: what each rotor can deliver as an actuator (its capacity; 0 while its motor is stopped)
    Eigen::VectorXd speedCommand_radps, speed_radps, thetaTrue, thetaHat;
    std::vector<bool> saturated;       // allocation hit a speed limit
    std::vector<bool> detected;        // the detector has declared the rotor failed (or been told)
    int reference = 0;                 // the reference followed: 0 the flight's own, k the k-th switch's
    Wrench demanded = Wrench::Zero();  // controller output [T, tau]
    Wrench achieved = Wrench::Zero();  // A diag(theta) Omega_s of the actual rotor speeds
    // With aerodynamics on (else 0): the wind in {g}, the body's velocity through the air and the
    // aerodynamic force and moment, both in the body frame.
    Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero(), airVelocity_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d aeroForce_N = Eigen::Vector3d::Zero(), aeroMoment_Nm = Eigen::Vector3d::Zero();
};

enum class CrashReason { None, GroundContact, AttitudeLimit, TrackingLost, Diverged };
const char* crashReasonName(CrashReason r);  // "none", "ground-contact", ...

// theta_hat settling after the fault events at one time: the first time from which every rotor's
// estimate stays within `tolerance` (absolute, i.e. 5 % of full capacity) of its true capacity until
// the next event or the end of the run.
struct FaultSettling {
    double eventTime_s = 0;
    std::vector<int> rotors;  // 0-based rotors changed at that time
    bool settled = false;
    double settlingTime_s = 0;  // after eventTime_s, all rotors (valid when settled)
    bool faultedSettled = false;
    double faultedSettlingTime_s = 0;  // the changed rotors only
};

struct SimulationMetrics {
    int steps = 0;
    double simulatedTime_s = 0;
    double rmsPositionError_m = 0;  // over every step
    double maxPositionError_m = 0;
    double eR_m = 0;       // eq. (49) at the error sample times
    double ePsi_rad = 0;   // eq. (50) at the same times
    int errorSamples = 0;  // how many sample times were reached
    double maxTilt_rad = 0;
    double maxBodyRate_radps = 0;     // largest |[P, Q, R]| over every step
    double maxYawRate_radps = 0;      // largest |R|
    double saturatedFraction = 0;     // fraction of steps with at least one rotor at a limit
    double qpAllocationFraction = 0;  // prioritised allocation: fraction of steps the QP ran
    int falseAlarms = 0;              // rls detections of a rotor at or above the threshold
    double settlingTolerance = 0.05;
    std::vector<FaultSettling> settling;  // empty when estimation is off
};

// A change of reference after a detected fault (contingency): from `effectiveTime_s` on the flight
// follows `reference` (on the flight's clock) and runs at least until `endTime_s`. With
// `keepsReference` the decision is to go on with the reference followed now (recorded as a switch
// that changes nothing; a switch still pending is dropped).
struct ReferenceSwitch {
    std::shared_ptr<const Trajectory> reference;
    bool keepsReference = false;
    double effectiveTime_s = 0;
    double endTime_s = 0;
    std::string label;       // what it is ("stop branch of M3 from 8.25 s"), informative
    double solveTime_s = 0;  // wall time spent making it (the simulated flight does not wait for it)
    std::optional<Eigen::Vector3d> holdPoint_m;  // a branch that stops: where it holds
};

// Chooses the reference after each declaration of the fault detector. Called on the simulation's
// thread; const, so one supervisor serves many flights at once.
class ReferenceSupervisor {
public:
    virtual ~ReferenceSupervisor() = default;
    // `declared`: per rotor, declared failed after this declaration; `flown`: the estimated flown
    // state at t_s (measured position, velocity and yaw; the current reference's acceleration and
    // yaw rate); `current`: the reference followed now. None: keep it.
    virtual std::optional<ReferenceSwitch> onDetection(double t_s, const std::vector<bool>& declared,
                                                       const FlatOutputSample& flown,
                                                       const Trajectory& current) const = 0;
};

// A switch the flight made.
struct ReferenceSwitchRecord {
    double detectionTime_s = 0, effectiveTime_s = 0, endTime_s = 0, solveTime_s = 0;
    std::string label;
    std::optional<Eigen::Vector3d> holdPoint_m;
    bool kept = false;  // the reference followed was kept (ReferenceSwitch::keepsReference)
};

struct SimulationResult {
    SimulationSettings settings;     // as used (duration resolved)
    std::string allocation;          // "pinv" / "bvls" / "prioritised"
    Eigen::VectorXd omegaMax_radps;  // the rotors' speed limits (for plots of the speeds)
    std::vector<SimulationSample> samples;
    std::vector<Detection> detections;            // in time order
    std::vector<ReferenceSwitchRecord> switches;  // in time order (with a supervisor)
    SimulationMetrics metrics;
    bool crashed = false;
    CrashReason crashReason = CrashReason::None;
    double crashTime_s = 0;
    std::string crashMessage;  // one line, empty when not crashed
};

struct SimulationOptions {
    // Times for e_R (49) and e_psi (50); empty: 21 times uniform over the run.
    std::vector<double> errorSampleTimes_s;
    // Start state; default: at rest at the reference's start, rotors at the hover allocation.
    std::optional<PlantState> initialState;
    // Start in the reference's own state instead (planned missions may begin in motion): its
    // position, velocity, the attitude whose thrust axis gives its acceleration (exact inversion)
    // with the matching body rates, rotors at the allocation of that thrust. Ignored with initialState.
    bool startOnReference = false;
    // Contingency: switches the reference after a detection (none: the reference is kept).
    std::shared_ptr<const ReferenceSupervisor> supervisor;
};

// Runs the closed loop. Throws ValidationError for bad settings, CancelledError when `sink` asks.
SimulationResult runSimulation(const Airframe& airframe, const Trajectory& reference,
                               const SimulationSettings& settings, const SimulationOptions& options = {},
                               ProgressSink* sink = nullptr);

}  // namespace mavrisk::sim
