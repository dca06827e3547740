#include "core/sim/simulation_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mavrisk::sim {

using nlohmann::json;

std::string simulationCsv(const SimulationResult& r) {
    std::ostringstream out;
    out.precision(10);
    const int m = r.samples.empty() ? 0 : static_cast<int>(r.samples.front().speed_radps.size());
    out << "t [s]";
    for (const char* a : {"x", "y", "z"}) out << "," << a << "_ref [m]";
    for (const char* a : {"x", "y", "z"}) out << "," << a << " [m]";
    for (const char* a : {"x", "y", "z"}) out << ",e_" << a << " [m]";
    out << ",e_norm [m]";
    for (const char* a : {"phi", "theta", "psi"}) out << "," << a << "_ref [rad]";
    for (const char* a : {"phi", "theta", "psi"}) out << "," << a << " [rad]";
    for (const char* a : {"vx", "vy", "vz", "u", "v", "w"}) out << "," << a << " [m/s]";  // {g}, then body
    for (const char* a : {"P", "Q", "R"}) out << "," << a << " [rad/s]";
    auto perRotor = [&](const char* name, const char* unit) {
        for (int i = 1; i <= m; ++i) out << "," << name << "_" << i << " [" << unit << "]";
    };
    perRotor("omega_cmd", "rad/s");
    perRotor("omega", "rad/s");
    perRotor("saturated", "0/1");
    perRotor("theta_true", "-");
    perRotor("theta_hat", "-");
    perRotor("detected", "0/1");
    for (const char* w : {"demanded", "achieved"})
        out << ",T_" << w << " [N],tau_x_" << w << " [N m],tau_y_" << w << " [N m],tau_z_" << w << " [N m]";
    const bool air = r.settings.air.enabled;  // the columns of the air only when it acts
    if (air) {
        out << ",airspeed [m/s],u_air [m/s],v_air [m/s],w_air [m/s],wind_x [m/s],wind_y [m/s],wind_z [m/s]";
        out << ",F_aero_x [N],F_aero_y [N],F_aero_z [N],M_aero_x [N m],M_aero_y [N m],M_aero_z [N m]";
    }
    out << "\n";
    for (const SimulationSample& s : r.samples) {
        out << s.t_s;
        auto vec = [&](const auto& v) {
            for (Eigen::Index i = 0; i < v.size(); ++i) out << "," << v[i];
        };
        vec(s.refPosition_m);
        vec(s.position_m);
        vec(s.positionError_m);
        out << "," << s.positionError_m.norm();
        vec(s.refEuler_rad);
        vec(s.euler_rad);
        vec(s.worldVelocity_mps);
        vec(s.bodyVelocity_mps);
        vec(s.rates_radps);
        vec(s.speedCommand_radps);
        vec(s.speed_radps);
        for (bool b : s.saturated) out << "," << (b ? 1 : 0);
        vec(s.thetaTrue);
        vec(s.thetaHat);
        for (bool b : s.detected) out << "," << (b ? 1 : 0);
        vec(s.demanded);
        vec(s.achieved);
        if (air) {
            out << "," << s.airVelocity_mps.norm();
            vec(s.airVelocity_mps);
            vec(s.wind_mps);
            vec(s.aeroForce_N);
            vec(s.aeroMoment_Nm);
        }
        out << "\n";
    }
    return out.str();
}

json simulationSummaryJson(const SimulationResult& r, const ReferenceSpec& reference) {
    const SimulationMetrics& m = r.metrics;
    json settling = json::array();
    for (const FaultSettling& f : m.settling) {
        json rotors = json::array();
        for (int i : f.rotors) rotors.push_back(i + 1);
        settling.push_back(
            {{"event_time", f.eventTime_s},
             {"rotors", rotors},
             {"settled", f.settled},
             {"settling_time", f.settled ? json(f.settlingTime_s) : json(nullptr)},
             {"faulted_rotors_settled", f.faultedSettled},
             {"faulted_rotors_settling_time", f.faultedSettled ? json(f.faultedSettlingTime_s) : json(nullptr)}});
    }
    SimulationSetup setup;
    setup.settings = r.settings;
    setup.reference = reference;
    setup.attitudeReferenceGiven = setup.maxTiltGiven = setup.allocationGiven = setup.detectionGiven =
        true;  // as used: every key written
    json detections = json::array();
    for (const Detection& d : r.detections)
        detections.push_back(
            {{"rotor", d.rotor + 1},
             {"time", d.time_s},
             {"fault_time", std::isnan(d.faultTime_s) ? json(nullptr) : json(d.faultTime_s)},
             {"false_alarm", d.falseAlarm},
             {"withdrawn_time", std::isnan(d.withdrawnTime_s) ? json(nullptr) : json(d.withdrawnTime_s)}});
    json switches = json::array();
    for (const ReferenceSwitchRecord& w : r.switches)
        switches.push_back(
            {{"detection_time", w.detectionTime_s},
             {"effective_time", w.effectiveTime_s},
             {"end_time", w.endTime_s},
             {"solve_time", w.solveTime_s},
             {"branch", w.label},
             {"kept", w.kept},
             {"hold_point", w.holdPoint_m ? json::array({w.holdPoint_m->x(), w.holdPoint_m->y(), w.holdPoint_m->z()})
                                          : json(nullptr)}});
    json out = {{"format", "mavrisk-simulation"},
                {"detections", detections},
                {"settings", simulationSetupToJson(setup)},
                {"metrics",
                 {{"steps", m.steps},
                  {"simulated_time", m.simulatedTime_s},
                  {"rms_position_error", m.rmsPositionError_m},
                  {"max_position_error", m.maxPositionError_m},
                  {"e_R", m.eR_m},
                  {"e_psi", m.ePsi_rad},
                  {"error_samples", m.errorSamples},
                  {"max_tilt", m.maxTilt_rad},
                  {"max_body_rate", m.maxBodyRate_radps},
                  {"max_yaw_rate", m.maxYawRate_radps},
                  {"saturated_fraction", m.saturatedFraction},
                  {"qp_allocation_fraction", m.qpAllocationFraction},
                  {"false_alarms", m.falseAlarms},
                  {"settling_tolerance", m.settlingTolerance},
                  {"theta_settling", settling}}},
                {"units",
                 {{"simulated_time", "s"},
                  {"rms_position_error", "m"},
                  {"max_position_error", "m"},
                  {"e_R", "m"},
                  {"e_psi", "rad"},
                  {"max_tilt", "rad"},
                  {"max_body_rate", "rad/s"},
                  {"max_yaw_rate", "rad/s"},
                  {"settling_time", "s after the event"}}},
                {"crash",
                 {{"crashed", r.crashed},
                  {"reason", crashReasonName(r.crashReason)},
                  {"time", r.crashed ? json(r.crashTime_s) : json(nullptr)},
                  {"message", r.crashMessage}}}};
    if (r.settings.air.enabled) {
        double airspeed = 0, wind = 0, force = 0, moment = 0;
        for (const SimulationSample& s : r.samples) {
            airspeed = std::max(airspeed, s.airVelocity_mps.norm());
            wind = std::max(wind, s.wind_mps.norm());
            force = std::max(force, s.aeroForce_N.norm());
            moment = std::max(moment, s.aeroMoment_Nm.norm());
        }
        out["metrics"]["max_airspeed"] = airspeed;
        out["metrics"]["max_wind"] = wind;
        out["metrics"]["max_aero_force"] = force;
        out["metrics"]["max_aero_moment"] = moment;
        out["units"]["max_airspeed"] = out["units"]["max_wind"] = "m/s";
        out["units"]["max_aero_force"] = "N";
        out["units"]["max_aero_moment"] = "N m";
    }
    if (!switches.empty()) out["switches"] = switches;  // contingency flights only
    return out;
}

}  // namespace mavrisk::sim
