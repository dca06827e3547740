#include "core/sim/simulation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "core/base/errors.h"
#include "core/base/table.h"
#include "core/sim/message_number.h"

namespace mavrisk::sim {

namespace {

void requireFinite(double v, const std::string& field) {
    if (!std::isfinite(v)) throw ValidationError(field, "must be finite, got " + messageNumber(v));
}
void requirePositive(double v, const std::string& field) {
    requireFinite(v, field);
    if (v <= 0) throw ValidationError(field, "must be positive, got " + messageNumber(v));
}
void requireNonNegative(double v, const std::string& field) {
    requireFinite(v, field);
    if (v < 0) throw ValidationError(field, "must not be negative, got " + messageNumber(v));
}

// PD gains in a plausible range: a proportional gain of at most kMaxProportionalGain (a natural
// frequency of 1000 rad/s) and a derivative gain of at most kMaxDerivativeGain.
void requireProportionalGain(double v, const std::string& field) {
    if (!std::isfinite(v) || v <= 0 || v > kMaxProportionalGain)
        throw ValidationError(field, "must be positive and at most " + messageNumber(kMaxProportionalGain) +
                                         " 1/s^2 (a plausible PD gain), got " + messageNumber(v));
}
void requireDerivativeGain(double v, const std::string& field) {
    if (!std::isfinite(v) || v < 0 || v > kMaxDerivativeGain)
        throw ValidationError(field, "must be between 0 and " + messageNumber(kMaxDerivativeGain) +
                                         " 1/s (a plausible PD gain), got " + messageNumber(v));
}

// Bounded runs: a flight of at most kMaxDuration_s and kMaxSteps RK4 steps.
void requireDuration(double duration_s, double step_s, const std::string& field) {
    if (duration_s > kMaxDuration_s)
        throw ValidationError(field, "must be at most " + messageNumber(kMaxDuration_s) + " s of simulated time, got " +
                                         messageNumber(duration_s));
    if (step_s > 0 && duration_s / step_s > static_cast<double>(kMaxSteps))
        throw ValidationError(field, "needs " + messageNumber(duration_s / step_s) + " steps of " +
                                         messageNumber(step_s) + " s; at most " +
                                         messageNumber(static_cast<double>(kMaxSteps)) +
                                         " are run (take a larger step or a shorter flight)");
}

}  // namespace

const char* crashReasonName(CrashReason r) {
    switch (r) {
        case CrashReason::None:
            return "none";
        case CrashReason::GroundContact:
            return "ground-contact";
        case CrashReason::AttitudeLimit:
            return "attitude-limit";
        case CrashReason::TrackingLost:
            return "tracking-lost";
        case CrashReason::Diverged:
            return "diverged";
    }
    return "unknown";
}

const char* faultKindName(FaultKind k) { return k == FaultKind::Stopped ? "stopped" : "capacity"; }

std::vector<FaultEvent> faultEvents(const TimedFault& fault) {
    std::vector<FaultEvent> out;
    for (const RotorFault& f : fault.fault.faults) out.push_back({fault.time_s, f.rotor, f.capacity});
    return out;
}

std::vector<FaultEvent> parseFaultEvents(const std::string& rawSpec, int rotorCount, const std::string& what) {
    static const std::string kStopped = ":stopped";
    std::string spec;
    for (char ch : rawSpec)
        if (!std::isspace(static_cast<unsigned char>(ch))) spec += ch;
    const auto at = spec.rfind('@');
    const std::string caseText = at == std::string::npos ? spec : spec.substr(0, at);
    if (at == std::string::npos || caseText.size() <= kStopped.size() || !caseText.ends_with(kStopped))
        return faultEvents(parseTimedFault(rawSpec, rotorCount, what));
    const std::string rotors = caseText.substr(0, caseText.size() - kStopped.size());
    if (rotors.find(':') != std::string::npos)
        throw ValidationError(what + " '" + rawSpec + "'",
                              "a stopped motor has no capacity: write the rotors, then :stopped (e.g. 3:stopped@5)");
    std::vector<FaultEvent> events = faultEvents(parseTimedFault(rotors + spec.substr(at), rotorCount, what));
    for (FaultEvent& ev : events) ev = {ev.time_s, ev.rotor, 0.0, FaultKind::Stopped};
    return events;
}

void validateSimulationSettings(const SimulationSettings& s, int rotorCount, const std::string& path) {
    const auto f = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
    requirePositive(s.step_s, f("step"));
    if (s.step_s > 0.05)
        throw ValidationError(f("step"),
                              "must be at most 0.05 s for a stable RK4 loop, got " + messageNumber(s.step_s));
    if (s.step_s < kMinStep_s)
        throw ValidationError(f("step"),
                              "must be at least " + messageNumber(kMinStep_s) + " s, got " + messageNumber(s.step_s));
    requireNonNegative(s.duration_s, f("duration"));
    requireDuration(s.duration_s, s.step_s, f("duration"));
    requireNonNegative(s.motorTimeConstant_s, f("motor_time_constant"));
    if (s.motorTimeConstant_s > 0 && s.motorTimeConstant_s < s.step_s)
        throw ValidationError(f("motor_time_constant"), "must be 0 (ideal motors) or at least the step (" +
                                                            messageNumber(s.step_s) + " s), got " +
                                                            messageNumber(s.motorTimeConstant_s));
    // Ideal motors jump to their command: with the reaction torque that is an impulse per step, fed
    // back through the body rates as an acceleration feedback of gain I_r kd_psi / (2 d Omega), about
    // 1.5 for the paper's octocopter, which no sampled loop survives (the yaw oscillates and diverges).
    if (s.motorTimeConstant_s == 0 && s.plant.rotorAccelerationTorque)
        throw ValidationError(f("motor_time_constant"),
                              "0 (ideal motors) needs " + f("plant.rotor_acceleration_torque") +
                                  " false (the paper's model): the reaction torque of an instant speed jump is an "
                                  "impulse the sampled control loop cannot follow; give a motor lag (default 0.02 s)");
    requireNonNegative(s.outputInterval_s, f("output_interval"));

    const std::string g = f("gains");
    requireProportionalGain(s.gains.kpZ, g + ".kp_z");
    requireDerivativeGain(s.gains.kdZ, g + ".kd_z");
    requireProportionalGain(s.gains.kpXY, g + ".kp_xy");
    requireDerivativeGain(s.gains.kdXY, g + ".kd_xy");
    for (int k = 0; k < 3; ++k) {
        requireProportionalGain(s.gains.kpAttitude[k], g + ".kp_attitude[" + std::to_string(k) + "]");
        requireDerivativeGain(s.gains.kdAttitude[k], g + ".kd_attitude[" + std::to_string(k) + "]");
    }

    const std::string e = f("estimation");
    requirePositive(s.estimation.memory_s, e + ".memory");
    requirePositive(s.estimation.priorVariance, e + ".prior_variance");
    requireNonNegative(s.estimation.filterTimeConstant_s, e + ".filter_time_constant");
    requireNonNegative(s.estimation.excitation, e + ".excitation");
    if (s.estimation.excitation > 0.5)
        throw ValidationError(e + ".excitation", "must be at most 0.5 (a fraction of the hover squared speed), got " +
                                                     messageNumber(s.estimation.excitation));
    requirePositive(s.estimation.excitationFrequency_Hz, e + ".excitation_frequency");

    validateDetectionSettings(s.detection, f("detection"));
    if (s.detection.mode == DetectionMode::Rls && !s.estimation.enabled)
        throw ValidationError(f("detection"), "rls detects failed rotors from the RLS estimate: it needs " +
                                                  f("estimation.enabled") + " true (or use ideal or delay:D)");

    const std::string n = f("noise");
    requireNonNegative(s.noise.position_m, n + ".position");
    requireNonNegative(s.noise.velocity_mps, n + ".velocity");
    requireNonNegative(s.noise.attitude_rad, n + ".attitude");
    requireNonNegative(s.noise.gyro_radps, n + ".gyro");
    requireNonNegative(s.noise.rotorSpeed_radps, n + ".rotor_speed");
    requireNonNegative(s.noise.accelerometer_mps2, n + ".accelerometer");

    const std::string l = f("limits");
    requireFinite(s.limits.groundHeight_m, l + ".ground_height");
    requirePositive(s.limits.maxTilt_rad, l + ".max_tilt");
    if (s.limits.maxTilt_rad >= 0.5 * std::numbers::pi)
        throw ValidationError(l + ".max_tilt", "must be below pi/2 (Euler angles are singular there), got " +
                                                   messageNumber(s.limits.maxTilt_rad));
    requirePositive(s.limits.maxPositionError_m, l + ".max_position_error");

    validateAerodynamicsSettings(s.air, path);

    for (std::size_t i = 0; i < s.faults.size(); ++i) {
        const FaultEvent& ev = s.faults[i];
        const std::string p = f("faults[" + std::to_string(i) + "]");
        if (ev.rotor < 0 || ev.rotor >= rotorCount)
            throw ValidationError(p + ".rotor", "rotor " + std::to_string(ev.rotor + 1) +
                                                    " does not exist (the airframe has " + std::to_string(rotorCount) +
                                                    " rotors, numbered from 1)");
        requireNonNegative(ev.time_s, p + ".time");
        if (ev.kind == FaultKind::Stopped) continue;  // no capacity
        requireFinite(ev.capacity, p + ".capacity");
        if (ev.capacity < 0 || ev.capacity > 1)
            throw ValidationError(p + ".capacity", "must be in [0, 1], got " + messageNumber(ev.capacity));
    }
}

namespace {

class Noise {
public:
    explicit Noise(const SensorNoise& n) : n_(n), rng_(n.seed) {}
    bool on() const { return n_.any(); }
    Eigen::Vector3d vec(double sigma) {
        if (sigma <= 0) return Eigen::Vector3d::Zero();
        return sigma * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    void addRotors(RotorVector& v) {
        if (n_.rotorSpeed_radps <= 0) return;
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = std::max(0.0, v[i] + n_.rotorSpeed_radps * normal_(rng_));
    }
    const SensorNoise& settings() const { return n_; }

private:
    SensorNoise n_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
};

// Settling bookkeeping for the fault events at one time.
struct SettlingTracker {
    FaultSettling out;
    double windowEnd_s = 0;
    double lastViolationAll_s = -1, lastViolationFaulted_s = -1;
    bool anySample = false;
};

}  // namespace

SimulationResult runSimulation(const Airframe& airframe, const Trajectory& reference,
                               const SimulationSettings& settingsIn, const SimulationOptions& options,
                               ProgressSink* sink) {
    validateAirframe(airframe);
    const int m = airframe.rotorCount();
    validateSimulationSettings(settingsIn, m);

    SimulationResult result;
    result.settings = settingsIn;
    SimulationSettings& settings = result.settings;
    if (settings.duration_s <= 0) settings.duration_s = reference.duration();
    if (!(settings.duration_s > 0))
        throw ValidationError("simulation.duration", "the reference has no duration; give one");
    requireDuration(settings.duration_s, settings.step_s, "simulation.duration");
    {
        const double interval = std::max(settings.outputInterval_s, settings.step_s);
        if (settings.duration_s / interval > static_cast<double>(kMaxOutputRows))
            throw ValidationError(
                "simulation.output_interval",
                "gives " + messageNumber(settings.duration_s / interval) + " time-series rows, at most " +
                    messageNumber(static_cast<double>(kMaxOutputRows)) + " are kept (take a longer interval)");
    }
    result.allocation = allocationMethodName(settings.allocation);
    std::stable_sort(settings.faults.begin(), settings.faults.end(),
                     [](const FaultEvent& a, const FaultEvent& b) { return a.time_s < b.time_s; });

    const double h = settings.step_s;
    long long steps = std::llround(std::ceil(settings.duration_s / h - 1e-9));  // a switch may extend it
    const long long outputEvery =
        settings.outputInterval_s > 0 ? std::max(1LL, std::llround(settings.outputInterval_s / h)) : 1;
    // The samples' room at once: growing it by doubling touched twice the memory, and a short CLI run
    // spends a quarter of its time in the kernel's first-touch page faults.
    result.samples.reserve(static_cast<std::size_t>(std::min(steps / outputEvery + 2, 200'000LL)));

    Plant plant(airframe, settings.motorTimeConstant_s, settings.plant.rotorAccelerationTorque);
    const bool aerodynamics = settings.air.enabled;
    if (aerodynamics) plant.setAerodynamics(settings.air.airDensity_kgpm3, settings.limits.groundHeight_m);
    WindField wind(settings.air);
    const RotorVector nominalTheta = plant.trueCapacity();
    RotorVector truth = plant.actuatorCapacity();  // per rotor, changed by the fault events
    result.omegaMax_radps = plant.omegaMax();
    PdTrackingController controller(airframe, settings.gains, settings.attitudeReference, settings.attitudeError);
    Allocator allocator(plant.actuation(), plant.omegaMax(), settings.allocation);
    allocator.setYawLowPriority(settings.attitudeReference == AttitudeReference::Exact);
    RotorCapacityEstimator estimator(airframe, settings.estimation, h, nominalTheta,
                                     {settings.motorTimeConstant_s, settings.plant.rotorAccelerationTorque});
    FaultDetector detector(settings.detection, nominalTheta);
    RotorVector thetaHat = nominalTheta;  // fault-ignorant belief unless the estimator runs
    Noise noise(settings.noise);

    // Initial state: at rest at the reference start, rotors at the hover allocation.
    PlantState state;
    {
        const FlatOutputSample r0 = reference.evaluate(0.0);
        state.position_m = r0.q.head<3>();
        state.euler_rad = {0, 0, r0.q[3]};
        const auto& hover = allocator.allocate(hoverWrench(airframe), thetaHat);
        state.rotorSpeed_radps = hover.speedSquared.cwiseSqrt();
    }
    if (options.startOnReference && !options.initialState) {
        const double g = airframe.gravity_mps2, eps = 1e-4;
        const FlatOutputSample r0 = reference.evaluate(0.0),
                               r1 = reference.evaluate(std::min(eps, reference.duration()));
        const TiltReference t0 = tiltForAcceleration(r0.d2q.head<3>(), r0.q[3], g);
        const TiltReference t1 = tiltForAcceleration(r1.d2q.head<3>(), r1.q[3], g);
        const Eigen::Vector3d euler(t0.phi, t0.theta, r0.q[3]);
        const Eigen::Vector3d eulerDot = Eigen::Vector3d(t1.phi - t0.phi, t1.theta - t0.theta, r1.q[3] - r0.q[3]) / eps;
        const EulerTrig c(euler);
        Eigen::Matrix3d W;  // body rates from Euler rates, the inverse of eqs. (5)-(6)
        W << 1, 0, -c.sth, 0, c.cphi, c.sphi * c.cth, 0, -c.sphi, c.cphi * c.cth;
        state.position_m = r0.q.head<3>();
        state.euler_rad = euler;
        state.velocity_mps = plant.rotation(euler).transpose() * r0.dq.head<3>();
        state.rates_radps = W * eulerDot;
        Wrench thrust = Wrench::Zero();
        thrust[0] = airframe.mass_kg * t0.specificForce;
        state.rotorSpeed_radps = allocator.allocate(thrust, thetaHat).speedSquared.cwiseSqrt();
    }
    if (options.initialState) {
        state = *options.initialState;
        if (state.rotorSpeed_radps.size() != m)
            throw ValidationError("initial_state.rotor_speed",
                                  "must have one entry per rotor (" + std::to_string(m) + ")");
    }

    std::vector<double> errorTimes = options.errorSampleTimes_s;
    if (errorTimes.empty())
        for (int i = 0; i < 21; ++i) errorTimes.push_back(settings.duration_s * i / 20.0);
    std::sort(errorTimes.begin(), errorTimes.end());
    std::size_t nextErrorTime = 0;

    // Settling trackers, one per distinct event time.
    std::vector<SettlingTracker> trackers;
    const bool estimate = settings.estimation.enabled && !detector.bypassesEstimation();
    if (estimate) {
        for (const FaultEvent& ev : settings.faults) {
            if (trackers.empty() || ev.time_s > trackers.back().out.eventTime_s) {
                trackers.push_back({});
                trackers.back().out.eventTime_s = ev.time_s;
            }
            trackers.back().out.rotors.push_back(ev.rotor);
        }
        for (std::size_t k = 0; k < trackers.size(); ++k)
            trackers[k].windowEnd_s =
                k + 1 < trackers.size() ? trackers[k + 1].out.eventTime_s : settings.duration_s + h;
    }
    std::size_t nextFault = 0;

    SimulationMetrics& metrics = result.metrics;
    double sumSquaredError = 0;
    long long saturatedSteps = 0, qpSteps = 0;
    RotorVector measuredSpeed(m);
    RotorVector speedRef(m);
    RotorVector dither = RotorVector::Zero(m);
    const double ditherAmplitude =
        settings.estimation.excitation * airframe.hoverThrust_N() / plant.actuation().row(0).sum();
    const int progressEvery = static_cast<int>(std::max(1LL, steps / 100));
    // Dither phasors advanced by an exact rotation each step (no sin() per rotor and step).
    const bool excite = estimate && settings.estimation.excitation > 0;
    RotorVector phasorCos = RotorVector::Ones(m), phasorSin = RotorVector::Zero(m), stepCos(m), stepSin(m);
    for (int i = 0; i < m; ++i) {
        const double w = 2 * std::numbers::pi * settings.estimation.excitationFrequency_Hz * (1 + 0.37 * i);
        stepCos[i] = std::cos(w * h);
        stepSin[i] = std::sin(w * h);
    }
    FlatOutputSample ref = reference.evaluate(0.0);  // the reference at the current step
    // The reference followed: the flight's own until a supervisor's switch takes effect.
    const Trajectory* active = &reference;
    std::shared_ptr<const Trajectory> switched;
    std::optional<ReferenceSwitch> pendingSwitch;
    int activeIndex = 0;
    std::size_t detectionsSeen = 0;

    long long k = 0;
    for (; k <= steps; ++k) {
        const double t = k * h;
        if ((k & 255) == 0) throwIfCancelled(sink);
        if (k % progressEvery == 0) reportProgress(sink, double(k) / double(steps), "simulating");
        if (pendingSwitch && t >= pendingSwitch->effectiveTime_s - 1e-12) {
            switched = std::move(pendingSwitch->reference);
            active = switched.get();
            activeIndex = static_cast<int>(result.switches.size()) - 1;
            if (pendingSwitch->endTime_s > settings.duration_s) {
                requireDuration(pendingSwitch->endTime_s, h, "contingency.end_time");
                settings.duration_s = pendingSwitch->endTime_s;
                steps = std::llround(std::ceil(settings.duration_s / h - 1e-9));
            }
            pendingSwitch.reset();
            ref = active->evaluate(std::min(t, active->duration()));
        }

        while (nextFault < settings.faults.size() && settings.faults[nextFault].time_s <= t + 1e-12) {
            const FaultEvent& ev = settings.faults[nextFault];
            if (ev.kind == FaultKind::Stopped) {
                plant.setStopped(ev.rotor, true);
            } else {
                plant.setStopped(ev.rotor, false);
                plant.setTrueCapacity(ev.rotor, ev.capacity);
            }
            truth = plant.actuatorCapacity();
            detector.faultEvent(ev.time_s, ev.rotor, truth[ev.rotor]);
            ++nextFault;
        }

        // Sensors.
        Measurement meas;
        const Eigen::Matrix3d R = plant.rotation(state.euler_rad);
        AerodynamicWrench aero;
        if (aerodynamics) {
            plant.setWind(
                wind.step(t, h, state.position_m.z() - settings.limits.groundHeight_m, R * state.velocity_mps));
            aero = plant.aerodynamicWrench(state, R);
        }
        meas.position_m = state.position_m;
        meas.velocity_mps = R * state.velocity_mps;  // eq. (3)
        meas.euler_rad = state.euler_rad;
        meas.rates_radps = state.rates_radps;
        measuredSpeed = state.rotorSpeed_radps;
        if (noise.on()) {
            meas.position_m += noise.vec(settings.noise.position_m);
            meas.velocity_mps += noise.vec(settings.noise.velocity_mps);
            meas.euler_rad += noise.vec(settings.noise.attitude_rad);
            meas.rates_radps += noise.vec(settings.noise.gyro_radps);
            noise.addRotors(measuredSpeed);
        }

        // Fault estimation and detection feed the allocation.
        if (estimate) {
            double specificForceZ = plant.wrench(state.rotorSpeed_radps)[0] / airframe.mass_kg;  // accelerometer
            if (aerodynamics) specificForceZ += aero.force_N.z() / airframe.mass_kg;
            if (settings.noise.accelerometer_mps2 > 0)
                specificForceZ += noise.vec(settings.noise.accelerometer_mps2)[0];
            estimator.update(meas.rates_radps, measuredSpeed, specificForceZ);
        }
        thetaHat = detector.update(t, estimate ? &estimator.estimate() : nullptr, truth, h);
        if (options.supervisor && detector.detections().size() > detectionsSeen) {
            detectionsSeen = detector.detections().size();
            FlatOutputSample flown = ref;  // acceleration and yaw derivatives: the reference's
            flown.t = t;
            flown.q.head<3>() = meas.position_m;
            flown.q[3] = meas.euler_rad[2];
            flown.dq.head<3>() = meas.velocity_mps;
            std::optional<ReferenceSwitch> sw = options.supervisor->onDetection(t, detector.declared(), flown, *active);
            if (sw && (sw->reference || sw->keepsReference)) {
                sw->effectiveTime_s = std::max(sw->effectiveTime_s, t);
                result.switches.push_back({t, sw->effectiveTime_s, sw->endTime_s, sw->solveTime_s, sw->label,
                                           sw->holdPoint_m, sw->keepsReference});
                if (sw->keepsReference)
                    pendingSwitch.reset();
                else
                    pendingSwitch = std::move(sw);
            }
        }

        const ControlOutput control = controller.update(ref, meas);
        if (excite) {
            dither = ditherAmplitude * phasorSin;  // amplitude * sin(w_i t)
            const RotorVector c = phasorCos;
            phasorCos = c.cwiseProduct(stepCos) - phasorSin.cwiseProduct(stepSin);
            phasorSin = phasorSin.cwiseProduct(stepCos) + c.cwiseProduct(stepSin);
        }
        const Allocator::Result& alloc = allocator.allocate(control.demanded, thetaHat, excite ? &dither : nullptr);
        speedRef = alloc.speedSquared.cwiseSqrt();
        if (settings.estimation.enabled) estimator.commanded(speedRef);
        const bool anySaturated = alloc.saturated.any();
        saturatedSteps += anySaturated ? 1 : 0;
        qpSteps += alloc.solvedByQp ? 1 : 0;

        // Metrics on the true state at time t.
        const Eigen::Vector3d posError = ref.q.head<3>() - state.position_m;
        const double errNorm = posError.norm();
        sumSquaredError += errNorm * errNorm;
        metrics.maxPositionError_m = std::max(metrics.maxPositionError_m, errNorm);
        metrics.maxTilt_rad =
            std::max({metrics.maxTilt_rad, std::abs(state.euler_rad[0]), std::abs(state.euler_rad[1])});
        metrics.maxBodyRate_radps = std::max(metrics.maxBodyRate_radps, state.rates_radps.norm());
        metrics.maxYawRate_radps = std::max(metrics.maxYawRate_radps, std::abs(state.rates_radps[2]));
        while (nextErrorTime < errorTimes.size() && errorTimes[nextErrorTime] <= t + 0.5 * h) {
            const FlatOutputSample r = reference.evaluate(std::min(errorTimes[nextErrorTime], reference.duration()));
            metrics.eR_m += (r.q.head<3>() - state.position_m).norm();  // eq. (49)
            metrics.ePsi_rad +=
                std::abs(std::remainder(r.q[3] - state.euler_rad[2], 2 * std::numbers::pi));  // eq. (50)
            ++metrics.errorSamples;
            ++nextErrorTime;
        }
        for (SettlingTracker& tr : trackers) {
            if (t + 1e-12 < tr.out.eventTime_s || t >= tr.windowEnd_s - 1e-12) continue;
            tr.anySample = true;
            if ((thetaHat - truth).cwiseAbs().maxCoeff() > metrics.settlingTolerance) tr.lastViolationAll_s = t;
            for (int r : tr.out.rotors)
                if (std::abs(thetaHat[r] - truth[r]) > metrics.settlingTolerance) tr.lastViolationFaulted_s = t;
        }

        if (k % outputEvery == 0 || k == steps) {
            SimulationSample s;
            s.t_s = t;
            s.refPosition_m = ref.q.head<3>();
            s.position_m = state.position_m;
            s.positionError_m = posError;
            s.refEuler_rad = control.eulerRef_rad;
            s.euler_rad = state.euler_rad;
            s.worldVelocity_mps = R * state.velocity_mps;  // eq. (3)
            s.bodyVelocity_mps = state.velocity_mps;
            s.rates_radps = state.rates_radps;
            s.speedCommand_radps = speedRef;
            s.speed_radps = state.rotorSpeed_radps;
            s.thetaTrue = truth;
            s.thetaHat = thetaHat;
            s.saturated.assign(alloc.saturated.data(), alloc.saturated.data() + m);
            s.detected = detector.declared();
            s.reference = active == &reference ? 0 : activeIndex + 1;
            s.demanded = control.demanded;
            s.achieved = plant.wrench(state.rotorSpeed_radps);
            if (aerodynamics) {
                s.wind_mps = plant.wind();
                s.airVelocity_mps = aero.airVelocity_mps;
                s.aeroForce_N = aero.force_N;
                s.aeroMoment_Nm = aero.moment_Nm;
            }
            result.samples.push_back(std::move(s));
        }
        if (k == steps) break;

        plant.step(state, speedRef, h);

        // Crash detection on the new state.
        const double tNext = (k + 1) * h;
        auto crash = [&](CrashReason reason, const std::string& message) {
            result.crashed = true;
            result.crashReason = reason;
            result.crashTime_s = tNext;
            result.crashMessage = message;
        };
        const bool finite = state.position_m.allFinite() && state.euler_rad.allFinite() &&
                            state.velocity_mps.allFinite() && state.rates_radps.allFinite();
        if (!finite) {
            crash(CrashReason::Diverged, "the state became non-finite at t = " + messageNumber(tNext) + " s");
        } else if (state.position_m.z() < settings.limits.groundHeight_m) {
            crash(CrashReason::GroundContact,
                  "hit the ground at t = " + messageNumber(tNext) + " s (vertical speed " +
                      fixedText((rotationZYX(state.euler_rad) * state.velocity_mps).z(), 2) + " m/s)");
        } else if (std::max(std::abs(state.euler_rad[0]), std::abs(state.euler_rad[1])) > settings.limits.maxTilt_rad) {
            crash(CrashReason::AttitudeLimit, "tilt beyond " +
                                                  messageNumber(settings.limits.maxTilt_rad * 180 / std::numbers::pi) +
                                                  " deg at t = " + messageNumber(tNext) + " s");
        } else {
            ref = active->evaluate(std::min(tNext, active->duration()));  // also the next step's
            const double err = (ref.q.head<3>() - state.position_m).norm();
            if (err > settings.limits.maxPositionError_m)
                crash(CrashReason::TrackingLost, "position error " + messageNumber(err) + " m beyond the limit of " +
                                                     messageNumber(settings.limits.maxPositionError_m) +
                                                     " m at t = " + messageNumber(tNext) + " s");
        }
        if (result.crashed) {
            ++k;
            break;
        }
    }

    const long long evaluated = std::min(k, steps) + 1;
    metrics.steps = static_cast<int>(std::min(k, steps));
    metrics.simulatedTime_s = result.crashed ? result.crashTime_s : steps * h;
    metrics.rmsPositionError_m = std::sqrt(sumSquaredError / double(evaluated));
    metrics.saturatedFraction = double(saturatedSteps) / double(evaluated);
    metrics.qpAllocationFraction = double(qpSteps) / double(evaluated);
    result.detections = detector.detections();
    for (const Detection& d : result.detections) metrics.falseAlarms += d.falseAlarm ? 1 : 0;
    // Last evaluated sample time (a crash ends the run one step after it).
    const double lastSample = result.crashed ? result.crashTime_s - h : steps * h;
    for (SettlingTracker& tr : trackers) {
        FaultSettling fs = tr.out;
        const double lastInWindow = std::min(tr.windowEnd_s - h, lastSample);
        // Settled when the estimate was inside the band at every sample after the last violation
        // and at least one such sample exists.
        auto settle = [&](double lastViolation, bool& settled, double& time) {
            if (!tr.anySample) return;
            if (lastViolation < fs.eventTime_s) {
                settled = true;
                time = 0;
            } else if (lastViolation < lastInWindow - 0.5 * h) {
                settled = true;
                time = lastViolation + h - fs.eventTime_s;
            }
        };
        settle(tr.lastViolationAll_s, fs.settled, fs.settlingTime_s);
        settle(tr.lastViolationFaulted_s, fs.faultedSettled, fs.faultedSettlingTime_s);
        metrics.settling.push_back(fs);
    }
    reportProgress(sink, 1.0, "done");
    return result;
}

}  // namespace mavrisk::sim
