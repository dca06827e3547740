// mavrisk simulate: closed-loop flight of a project's airframe with mid-flight rotor faults
// (Sec. 2.4 and 4: PD tracking, allocation, RLS capacity estimation).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/cli.h"
#include "core/errors.h"
#include "core/project.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"
#include "core/sim/simulation_report.h"

namespace mavrisk::cli {

namespace {

const char* kHelp =
    "Usage: mavrisk simulate PROJECT [--fault ROTOR@TIME[:CAPACITY]]... [--no-estimation]\n"
    "                        [--allocation pinv|bvls] [--duration S] [--csv FILE|-] [--json FILE|-]\n"
    "\n"
    "Flies the project's reference (the `simulation` block, default: the Viviani curve) with the\n"
    "nonlinear 6-DOF model, the PD tracking controller and control allocation, and reports the\n"
    "tracking errors, the rotor-capacity estimate and whether the vehicle crashed.\n"
    "  --fault R@T[:C]   rotor R (from 1) keeps capacity C (default 0: failed) from time T [s];\n"
    "                    repeatable; replaces the fault events of the project's simulation block\n"
    "  --no-estimation   fault-ignorant controller (no RLS; the allocation assumes healthy rotors)\n"
    "  --allocation M    pinv: pseudo-inverse, clipped (eq. 42, default); bvls: exact bounded\n"
    "                    least squares (eq. 31)\n"
    "  --duration S      simulated time [s] (default: the reference's duration)\n"
    "  --csv FILE        time series with a header row and units; - for standard output\n"
    "  --json FILE       settings used and metrics; - for standard output\n"
    "Without --csv/--json - a summary is printed. A crash is a result, not an error (exit 0).\n";

double parseNumber(const std::string& text, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError{what + " needs a number, got '" + text + "'"};
    return v;
}

sim::FaultEvent parseFault(const std::string& spec, int rotorCount) {
    const auto at = spec.find('@');
    if (at == std::string::npos || at == 0)
        throw UsageError{"--fault needs ROTOR@TIME[:CAPACITY] (e.g. 3@5 or 3@5:0.4), got '" + spec + "'"};
    const std::string rotorText = spec.substr(0, at);
    std::string timeText = spec.substr(at + 1), capacityText;
    if (const auto colon = timeText.find(':'); colon != std::string::npos) {
        capacityText = timeText.substr(colon + 1);
        timeText = timeText.substr(0, colon);
    }
    char* end = nullptr;
    const long rotor = std::strtol(rotorText.c_str(), &end, 10);
    if (*end != '\0')
        throw UsageError{"--fault " + spec + ": the rotor must be a whole number, got '" + rotorText + "'"};
    sim::FaultEvent ev;
    ev.rotor = static_cast<int>(rotor) - 1;
    ev.time_s = parseNumber(timeText, "--fault " + spec + ": the time");
    ev.capacity = capacityText.empty() ? 0.0 : parseNumber(capacityText, "--fault " + spec + ": the capacity");
    if (rotor < 1 || rotor > rotorCount)
        throw ValidationError("--fault " + spec, "rotor " + rotorText + " does not exist (the airframe has " +
                                                     std::to_string(rotorCount) + " rotors, numbered from 1)");
    if (ev.time_s < 0) throw ValidationError("--fault " + spec, "the time must not be negative");
    if (ev.capacity < 0 || ev.capacity > 1) throw ValidationError("--fault " + spec, "the capacity must be in [0, 1]");
    return ev;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

void printSummary(const Project& project, const sim::SimulationSetup& setup, const sim::SimulationResult& r,
                  std::ostream& out) {
    const sim::SimulationSettings& s = r.settings;
    out << "Airframe:    " << project.airframe.name << " (" << project.airframe.rotorCount() << " rotors)\n";
    if (setup.reference.kind == sim::ReferenceSpec::Kind::Viviani)
        out << "Reference:   Viviani curve, a = " << setup.reference.viviani.radius_m
            << " m, z0 = " << setup.reference.viviani.baseHeight_m << " m, " << setup.reference.viviani.duration_s
            << " s\n";
    else
        out << "Reference:   hold at [" << setup.reference.hold[0] << ", " << setup.reference.hold[1] << ", "
            << setup.reference.hold[2] << "] m\n";
    out << "Controller:  PD tracking, allocation " << r.allocation << ", estimation "
        << (s.estimation.enabled ? "RLS (memory " + fmt("%.2f", s.estimation.memory_s) + " s)"
                                 : std::string("off (fault-ignorant)"))
        << ", step " << s.step_s << " s\n";
    out << "Faults:      ";
    if (s.faults.empty()) out << "none";
    for (std::size_t i = 0; i < s.faults.size(); ++i)
        out << (i ? ", " : "") << "rotor " << s.faults[i].rotor + 1 << " -> " << s.faults[i].capacity
            << " at t = " << s.faults[i].time_s << " s";
    out << "\n\n";
    const sim::SimulationMetrics& m = r.metrics;
    out << "Simulated:   " << fmt("%.3f", m.simulatedTime_s) << " s (" << m.steps << " steps)\n";
    out << "Position error: RMS " << fmt("%.4f", m.rmsPositionError_m) << " m, max "
        << fmt("%.4f", m.maxPositionError_m) << " m\n";
    out << "e_R (eq. 49): " << fmt("%.4f", m.eR_m) << " m over " << m.errorSamples
        << " waypoints; e_psi (eq. 50): " << fmt("%.2e", m.ePsi_rad) << " rad\n";
    out << "Max tilt:    " << fmt("%.1f", m.maxTilt_rad * 180 / 3.14159265358979)
        << " deg; steps with a rotor at a limit: " << fmt("%.1f", 100 * m.saturatedFraction) << " %\n";
    for (const sim::FaultSettling& f : m.settling) {
        out << "theta_hat after t = " << f.eventTime_s << " s: changed rotors within 5 % "
            << (f.faultedSettled ? "after " + fmt("%.3f", f.faultedSettlingTime_s) + " s" : std::string("never"))
            << ", all rotors " << (f.settled ? "after " + fmt("%.3f", f.settlingTime_s) + " s" : std::string("never"))
            << "\n";
    }
    if (!r.samples.empty() && s.estimation.enabled) {
        out << "Final theta_hat:";
        for (Eigen::Index i = 0; i < r.samples.back().thetaHat.size(); ++i)
            out << " " << fmt("%.3f", r.samples.back().thetaHat[i]);
        out << "\n";
    }
    out << (r.crashed ? "CRASHED: " + r.crashMessage : std::string("Completed without a crash")) << "\n";
}

}  // namespace

int runSimulate(const Args& args, std::ostream& out, std::ostream&) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kHelp;
        return kExitOk;
    }
    std::string projectPath, jsonTarget, csvTarget, allocation, value;
    std::vector<std::string> faultSpecs;
    bool noEstimation = false;
    double duration = -1;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "--fault", value)) {
            faultSpecs.push_back(value);
        } else if (takeValue(args, i, "--allocation", value)) {
            if (value != "pinv" && value != "bvls")
                throw UsageError{"--allocation must be pinv or bvls, got '" + value + "'"};
            allocation = value;
        } else if (takeValue(args, i, "--duration", value)) {
            duration = parseNumber(value, "--duration");
            if (duration <= 0) throw UsageError{"--duration needs a positive number of seconds, got '" + value + "'"};
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (args[i] == "--no-estimation") {
            noEstimation = true;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    if (jsonTarget == "-" && csvTarget == "-")
        throw UsageError{"only one of --csv and --json can go to standard output"};

    const Project project = loadProject(projectPath);
    sim::SimulationSetup setup = project.simulation.value_or(sim::SimulationSetup{});
    if (!faultSpecs.empty()) {
        setup.settings.faults.clear();
        for (const std::string& f : faultSpecs)
            setup.settings.faults.push_back(parseFault(f, project.airframe.rotorCount()));
    }
    if (noEstimation) setup.settings.estimation.enabled = false;
    if (!allocation.empty()) setup.settings.allocation = sim::parseAllocationMethod(allocation, "--allocation");
    if (duration > 0) setup.settings.duration_s = duration;

    const auto reference = sim::makeReference(setup.reference);
    sim::SimulationOptions options;
    options.errorSampleTimes_s = sim::referenceErrorSampleTimes(setup.reference);
    CancelFlag never;
    const sim::SimulationResult result =
        sim::runSimulation(project.airframe, *reference, setup.settings, options, &never);

    if (!csvTarget.empty()) writeOutput(csvTarget, sim::simulationCsv(result), out);
    if (!jsonTarget.empty())
        writeOutput(jsonTarget, sim::simulationSummaryJson(result, setup.reference).dump(2) + "\n", out);
    if (csvTarget != "-" && jsonTarget != "-") printSummary(project, setup, result, out);
    return kExitOk;
}

}  // namespace mavrisk::cli
