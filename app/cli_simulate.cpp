// mavrisk simulate: closed-loop flight of a project's airframe with mid-flight rotor faults
// (Sec. 2.4 and 4: PD tracking, allocation, RLS capacity estimation).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>

#include "app/cli.h"
#include "app/cli_air.h"
#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/planning/mission.h"
#include "core/project/contingency_flight.h"
#include "core/project/design_requests.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"
#include "core/sim/simulation_report.h"

namespace mavrisk::cli {

namespace {

const char* kSimulateHelp =
    "Usage: mavrisk simulate PROJECT [--plan NAME [--worst-fault]] [--fault FAULT@TIME]...\n"
    "                        [--no-estimation] [--allocation prioritised|pinv|bvls]\n"
    "                        [--detection estimate|rls|ideal|delay:D] [--detection-threshold X]\n"
    "                        [--detection-hold S] [--attitude-reference small-angle|exact]\n"
    "                        [--attitude-error tilt-prioritised|geometric] [--max-tilt DEG]\n"
    "                        [--aerodynamics on|off] [--wind VX,VY,VZ]\n"
    "                        [--turbulence light|moderate|severe --turbulence-seed N]\n"
    "                        [--contingency off|tree|online [--contingency-latency S]\n"
    "                        [--contingency-join next|earlier] [--continue-pace minimum|schedule]\n"
    "                        [--stop-stretch F] [--keep-ready-plan]]\n"
    "                        [--duration S] [--csv FILE|-] [--json FILE|-]\n"
    "\n"
    "Flies the project's reference (the `simulation` block, default: the Viviani curve) or one\n"
    "planner's plan with the nonlinear 6-DOF model, the PD tracking controller and control\n"
    "allocation, and reports the tracking errors, the rotor-capacity estimate and whether the\n"
    "vehicle crashed.\n"
    "  --plan NAME       fly the plan of planner NAME (RIP, \"RCP M1\", RSP, RSP*, ...) at the\n"
    "                    comparison time: from the project's stored design (`results.design`), or\n"
    "                    when it has none, from the design procedure run now with the project's\n"
    "                    planner block (as `mavrisk plan`). The flight starts in the plan's own\n"
    "                    state (position, velocity, attitude); e_R is taken at its waypoint times.\n"
    "                    Unless the simulation block or an option sets them, a plan flies with the\n"
    "                    exact attitude reference and a tilt limit of 89 deg (the calibrated paper\n"
    "                    plans need up to 87 deg), as in the studio and `mavrisk report`.\n"
    "  --contingency C   with --plan: at each fault detection switch to a recovery branch of the\n"
    "                    detected mode (docs/contingency.md): tree (the branch planned before\n"
    "                    take-off for the next time of a 0.25 s grid at or after the detection,\n"
    "                    the plan flown until it starts; --contingency-join earlier: the grid time\n"
    "                    at or before it, joined over 0.5 s) or online (planned from the flown state at\n"
    "                    the detection, in effect --contingency-latency later, default 0.05 s);\n"
    "                    off (default) keeps the plan. The flight runs to the branch's end + 2 s\n"
    "  --continue-pace P  with --contingency: a continue branch's time, minimum (default) or\n"
    "                    schedule (the plan's own; see `mavrisk contingency --help`);\n"
    "                    --stop-stretch F  a stop branch F times its minimum time (default 1)\n"
    "  --keep-ready-plan with --contingency: at a detection keep flying the plan when what is left\n"
    "                    of it stays in the detected mode's set (exact wrench); branch elsewhere\n"
    "  --worst-fault     with --plan: the worst single fault at the worst moment of that plan (the\n"
    "                    mode and sample with the most negative readiness margin) is injected;\n"
    "                    added to any --fault events\n"
    "  --fault F@T       fault F from time T [s]: 3@5 (rotor 3 fails at 5 s), 1,6@4 (rotors 1 and\n"
    "                    6), 3:0.4@5 or 3:40%@5 (rotor 3 keeps 40 % of its capacity); the grammar of\n"
    "                    every fault option; repeatable; replaces the project's fault events.\n"
    "                    F:stopped@T (3:stopped@5, 1,6:stopped@4): the motors of F die at T (their\n"
    "                    speed decays to 0 through the motor lag) instead of losing capacity\n"
    "  --no-estimation   fault-ignorant controller (no RLS; the allocation assumes healthy rotors)\n"
    "  --allocation M    pinv: pseudo-inverse, clipped (eq. 42; near the limits like PX4's allocator);\n"
    "                    bvls: bounded least squares (eq. 31); prioritised: every wrench inside the\n"
    "                    believed admissible set exactly, outside it thrust and tilt before yaw.\n"
    "                    Default: the simulation block's (pinv); with --plan prioritised unless the\n"
    "                    block names one\n"
    "  --detection D     which capacities the allocation is given: estimate (the RLS estimate as it\n"
    "                    is, the paper's scheme), rls (a rotor whose estimate stays below the\n"
    "                    threshold for the hold time is declared failed and allocated nothing),\n"
    "                    ideal (the true capacities from each fault event on, no RLS) or delay:D\n"
    "                    (the true capacities D seconds after each fault event). Default: the\n"
    "                    block's (estimate); with --plan rls unless the block names one\n"
    "  --detection-threshold X  rls: estimated capacity below X (0 < X < 1; default 0.25)\n"
    "  --detection-hold S  rls: for S seconds (default 0.1)\n"
    "  --attitude-reference R  small-angle: the paper's eq. (26); exact: thrust-vector inversion for\n"
    "                    steep manoeuvres (needed by the calibrated paper plans, which ask for ~2 g\n"
    "                    horizontally). Default: the simulation block's; with --plan exact unless\n"
    "                    the block names one\n"
    "  --attitude-error E  the exact reference's attitude error: tilt-prioritised (default; the\n"
    "                    thrust axis's error exactly, yaw separately) or geometric (vee(Rd^T R))\n"
    "  --max-tilt DEG    crash when |roll| or |pitch| exceeds DEG (below 90; default 80)\n"
    "  --duration S      simulated time [s] (default: the reference's or the plan's duration)\n"
    "%s"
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

void printSummary(const Project& project, const sim::SimulationSetup& setup, const sim::SimulationResult& r,
                  const std::string& planDescription, std::ostream& out) {
    const sim::SimulationSettings& s = r.settings;
    out << "Airframe:    " << project.airframe.name << " (" << project.airframe.rotorCount() << " rotors)\n";
    if (!planDescription.empty())
        out << "Reference:   " << planDescription << "\n";
    else if (setup.reference.kind == sim::ReferenceSpec::Kind::Viviani)
        out << "Reference:   Viviani curve, a = " << setup.reference.viviani.radius_m
            << " m, z0 = " << setup.reference.viviani.baseHeight_m << " m, " << setup.reference.viviani.duration_s
            << " s\n";
    else
        out << "Reference:   hold at [" << setup.reference.hold[0] << ", " << setup.reference.hold[1] << ", "
            << setup.reference.hold[2] << "] m\n";
    out << "Controller:  PD tracking, allocation " << r.allocation << ", estimation "
        << (s.estimation.enabled ? "RLS (memory " + printfNumber("%.2f", s.estimation.memory_s) + " s)"
                                 : std::string("off (fault-ignorant)"))
        << ", detection " << sim::detectionSpec(s.detection) << ", attitude reference "
        << sim::attitudeReferenceName(s.attitudeReference)
        << (s.attitudeReference == sim::AttitudeReference::Exact
                ? std::string(" (") + sim::attitudeErrorLawName(s.attitudeError) + " error)"
                : std::string())
        << ", step " << s.step_s << " s, tilt limit "
        << printfNumber("%.1f", s.limits.maxTilt_rad * 180 / std::numbers::pi) << " deg\n";
    out << "Faults:      ";
    if (s.faults.empty()) out << "none";
    for (std::size_t i = 0; i < s.faults.size(); ++i) {
        out << (i ? ", " : "") << "rotor " << s.faults[i].rotor + 1;
        if (s.faults[i].kind == sim::FaultKind::Stopped)
            out << " stopped";
        else
            out << " -> " << s.faults[i].capacity;
        out << " at t = " << s.faults[i].time_s << " s";
    }
    out << "\n";
    if (s.air.enabled) {
        const sim::AerodynamicsSettings& air = s.air;
        out << "Air:         aerodynamics on, wind [" << air.wind_mps.x() << ", " << air.wind_mps.y() << ", "
            << air.wind_mps.z() << "] m/s, turbulence "
            << (air.turbulence.enabled ? std::string(sim::turbulenceIntensityName(air.turbulence.intensity)) +
                                             " (seed " + std::to_string(air.turbulence.seed.value_or(0)) + ")"
                                       : std::string("none"))
            << ", " << air.gusts.size() << " gusts"
            << (project.airframe.aerodynamics == AerodynamicCoefficients{}
                    ? std::string(" (the airframe has no aerodynamic coefficients: the air exerts no force)")
                    : std::string())
            << "\n";
    }
    out << "\n";
    const sim::SimulationMetrics& m = r.metrics;
    out << "Simulated:   " << printfNumber("%.3f", m.simulatedTime_s) << " s (" << m.steps << " steps)\n";
    out << "Position error: RMS " << printfNumber("%.4f", m.rmsPositionError_m) << " m, max "
        << printfNumber("%.4f", m.maxPositionError_m) << " m\n";
    out << "e_R (eq. 49): " << printfNumber("%.4f", m.eR_m) << " m over " << m.errorSamples
        << " waypoints; e_psi (eq. 50): " << printfNumber("%.2e", m.ePsi_rad) << " rad\n";
    out << "Max tilt:    " << printfNumber("%.1f", m.maxTilt_rad * 180 / 3.14159265358979)
        << " deg; steps with a rotor at a limit: " << printfNumber("%.1f", 100 * m.saturatedFraction) << " %\n";
    for (const sim::FaultSettling& f : m.settling) {
        out << "theta_hat after t = " << f.eventTime_s << " s: changed rotors within 5 % "
            << (f.faultedSettled ? "after " + printfNumber("%.3f", f.faultedSettlingTime_s) + " s"
                                 : std::string("never"))
            << ", all rotors "
            << (f.settled ? "after " + printfNumber("%.3f", f.settlingTime_s) + " s" : std::string("never")) << "\n";
    }
    for (const sim::Detection& d : r.detections)
        out << "Detected:    rotor " << d.rotor + 1 << " failed at t = " << printfNumber("%.3f", d.time_s) << " s"
            << (std::isnan(d.faultTime_s) ? std::string(" (no fault event on it: false alarm)")
                                          : " (" + printfNumber("%.3f", d.time_s - d.faultTime_s) +
                                                " s after its fault" + (d.falseAlarm ? "; false alarm)" : ")"))
            << (std::isnan(d.withdrawnTime_s) ? std::string()
                                              : ", withdrawn at t = " + printfNumber("%.3f", d.withdrawnTime_s) + " s")
            << "\n";
    for (const sim::ReferenceSwitchRecord& w : r.switches)
        if (w.kept)
            out << "Kept:        at t = " << printfNumber("%.3f", w.effectiveTime_s) << " s, " << w.label
                << " (checked in " << printfNumber("%.1f", 1e3 * w.solveTime_s) << " ms wall)\n";
        else
            out << "Switched:    at t = " << printfNumber("%.3f", w.effectiveTime_s) << " s to the " << w.label
                << " (planned in " << printfNumber("%.1f", 1e3 * w.solveTime_s) << " ms wall)\n";
    if (!r.samples.empty() && s.estimation.enabled) {
        out << "Final theta_hat:";
        for (Eigen::Index i = 0; i < r.samples.back().thetaHat.size(); ++i)
            out << " " << printfNumber("%.3f", r.samples.back().thetaHat[i]);
        out << "\n";
    }
    if (s.air.enabled && !r.samples.empty()) {
        double airspeed = 0, force = 0;
        for (const sim::SimulationSample& sample : r.samples) {
            airspeed = std::max(airspeed, sample.airVelocity_mps.norm());
            force = std::max(force, sample.aeroForce_N.norm());
        }
        out << "Air:         max airspeed " << printfNumber("%.2f", airspeed) << " m/s, max aerodynamic force "
            << printfNumber("%.2f", force) << " N\n";
    }
    out << (r.crashed ? "CRASHED: " + r.crashMessage : std::string("Completed without a crash")) << "\n";
}

}  // namespace

int runSimulate(const Args& args, std::ostream& out, std::ostream&) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << withAirOptionsHelp(kSimulateHelp);
        return kExitOk;
    }
    std::string projectPath, jsonTarget, csvTarget, allocation, attitude, attitudeError, detection, planName, value;
    ContingencyFlightSettings contingency;
    bool haveContingency = false;
    double detectionThreshold = NAN, detectionHold = NAN;
    std::vector<std::string> faultSpecs;
    bool noEstimation = false, injectWorst = false, havePlan = false;
    double duration = -1, maxTiltDeg = -1;
    AirOptions air;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeAirOption(args, i, air)) {
        } else if (takeValue(args, i, "--contingency", value)) {
            contingency.mode = parseContingencyMode(value, "--contingency");
            haveContingency = true;
        } else if (takeValue(args, i, "--contingency-join", value)) {
            contingency.treeJoin = parseTreeJoin(value, "--contingency-join");
        } else if (args[i] == "--keep-ready-plan") {
            contingency.keepReadyPlan = true;
        } else if (takeValue(args, i, "--stop-stretch", value)) {
            contingency.branch.stopStretch = parseStopStretch(value);
        } else if (takeValue(args, i, "--continue-pace", value)) {
            contingency.branch.continuePace = planning::continuePaceFromName(value, "--continue-pace");
        } else if (takeValue(args, i, "--contingency-latency", value)) {
            char* end = nullptr;
            contingency.latency_s = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0')
                throw UsageError{"--contingency-latency needs a number of seconds, got '" + value + "'"};
            validateContingencyFlightSettings(contingency, "--contingency-latency");
        } else if (takeValue(args, i, "--plan", value)) {
            planName = value;
            havePlan = true;
        } else if (args[i] == "--worst-fault") {
            injectWorst = true;
        } else if (takeValue(args, i, "--attitude-reference", value)) {
            if (value != "small-angle" && value != "exact")
                throw UsageError{"--attitude-reference must be small-angle or exact, got '" + value + "'"};
            attitude = value;
        } else if (takeValue(args, i, "--max-tilt", value)) {
            maxTiltDeg = parseNumber(value, "--max-tilt");
            if (maxTiltDeg <= 0 || maxTiltDeg >= 90)
                throw UsageError{"--max-tilt needs degrees in (0, 90), got '" + value + "'"};
        } else if (takeValue(args, i, "--fault", value)) {
            faultSpecs.push_back(value);
        } else if (takeValue(args, i, "--allocation", value)) {
            if (value != "pinv" && value != "bvls" && value != "prioritised")
                throw UsageError{"--allocation must be prioritised, pinv or bvls, got '" + value + "'"};
            allocation = value;
        } else if (takeValue(args, i, "--detection", value)) {
            detection = value;
        } else if (takeValue(args, i, "--detection-threshold", value)) {
            detectionThreshold = parseNumber(value, "--detection-threshold");
            sim::validateDetectionThreshold(detectionThreshold, "--detection-threshold");
        } else if (takeValue(args, i, "--detection-hold", value)) {
            detectionHold = parseNumber(value, "--detection-hold");
            sim::validateDetectionHold(detectionHold, "--detection-hold");
        } else if (takeValue(args, i, "--attitude-error", value)) {
            if (value != "tilt-prioritised" && value != "geometric")
                throw UsageError{"--attitude-error must be tilt-prioritised or geometric, got '" + value + "'"};
            attitudeError = value;
        } else if (takeValue(args, i, "--duration", value)) {
            duration = parseNumber(value, "--duration");
            if (duration <= 0) throw UsageError{"--duration needs a positive number of seconds, got '" + value + "'"};
            if (duration > sim::kMaxDuration_s)
                throw ValidationError("--duration", "must be at most 3600 s of simulated time, got " + value);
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
    if (injectWorst && !havePlan) throw UsageError{"--worst-fault needs --plan NAME"};
    if (haveContingency && !havePlan) throw UsageError{"--contingency needs --plan NAME (a plan to branch from)"};
    if (contingency.keepReadyPlan && contingency.mode == ContingencyMode::Off)
        throw UsageError{"--keep-ready-plan needs --contingency tree or online"};
    if (havePlan && planName.empty()) throw UsageError{"--plan needs a planner name (RIP, \"RCP M1\", RSP, RSP*)"};
    checkOutputTargets({projectPath}, {{"--csv", csvTarget}, {"--json", jsonTarget}});

    const Project project = loadProject(projectPath);
    const sim::SimulationSetup setup = project.simulation.value_or(sim::SimulationSetup{});
    // A plan flies with the plan defaults (core/project/flight.h), the block's reference with the block.
    sim::SimulationSettings settings = havePlan ? planFlightSettings(project) : setup.settings;
    std::vector<sim::FaultEvent> faults = setup.settings.faults;
    if (!faultSpecs.empty()) {
        faults.clear();
        for (const std::string& f : faultSpecs)
            for (const sim::FaultEvent& ev : sim::parseFaultEvents(f, project.airframe.rotorCount(), "--fault"))
                faults.push_back(ev);
    }
    if (noEstimation) {
        settings.estimation.enabled = false;
        // The plan default rls detects from the estimate: without one, the belief stays as it is.
        if (detection.empty() && settings.detection.mode == sim::DetectionMode::Rls)
            settings.detection.mode = sim::DetectionMode::Estimate;
    }
    if (!std::isnan(detectionThreshold)) settings.detection.threshold = detectionThreshold;
    if (!std::isnan(detectionHold)) settings.detection.hold_s = detectionHold;
    if (!detection.empty()) settings.detection = sim::parseDetection(detection, "--detection", settings.detection);
    if (!attitudeError.empty()) settings.attitudeError = sim::parseAttitudeErrorLaw(attitudeError, "--attitude-error");
    if (!allocation.empty()) settings.allocation = sim::parseAllocationMethod(allocation, "--allocation");
    if (!attitude.empty()) settings.attitudeReference = sim::parseAttitudeReference(attitude, "--attitude-reference");
    if (duration > 0) settings.duration_s = duration;
    if (maxTiltDeg > 0) settings.limits.maxTilt_rad = maxTiltDeg * std::numbers::pi / 180;
    settings.air = applyAirOptions(air, settings.air);

    std::optional<ProjectDesign> design;
    const planning::PlannerRun* run = nullptr;
    std::optional<WorstFault> worst;
    std::string planDescription;
    std::optional<PlanFlight> flight;
    std::unique_ptr<Trajectory> ownReference;
    sim::SimulationOptions options;
    if (havePlan) {
        // Before the design procedure runs (minutes): the name must be one it makes for these modes.
        if (!project.design) requirePlannerRunName(project, planName, "--plan");
        design = namingProject(projectPath, [&] { return ensureDesign(project); });
        run = &findPlan(*design, planName, "--plan");
        if (injectWorst) {
            worst = worstFault(*design->design, *run);
            if (!worst) throw ValidationError("--worst-fault", "the plan of " + planName + " has no readiness margins");
            for (const sim::FaultEvent& ev : worst->events()) faults.push_back(ev);
        }
        flight = planFlight(project, *run, faults, settings);
        if (contingency.mode != ContingencyMode::Off) {
            std::shared_ptr<const planning::ContingencyTree> tree;
            if (contingency.mode == ContingencyMode::Tree) {
                // The cells of the modes this flight's detector can declare: every non-empty set
                // of its faulted rotors (a double fault may be declared one rotor at a time).
                std::vector<int> rotors;
                for (const sim::FaultEvent& ev : faults)
                    if (std::find(rotors.begin(), rotors.end(), ev.rotor) == rotors.end()) rotors.push_back(ev.rotor);
                if (rotors.empty()) throw ValidationError("--contingency", "tree needs a --fault to branch for");
                if (rotors.size() > 4) throw ValidationError("--contingency", "tree takes at most 4 faulted rotors");
                ContingencyRequest request;
                request.planners = {run->name};
                request.modes.emplace();
                for (unsigned mask = 1; mask < (1u << rotors.size()); ++mask) {
                    FaultCase f;
                    for (std::size_t k = 0; k < rotors.size(); ++k)
                        if (mask & (1u << k)) f.faults.push_back({rotors[k], 0.0});
                    request.modes->push_back(f);
                }
                request.detection = settings.detection;
                request.tree.step_s = contingency.treeStep_s;
                request.tree.branch = contingency.branch;
                tree = storedTreeFor(project, run->name, *request.modes, contingency.treeStep_s, contingency.branch,
                                     settings.detection);
                if (!tree)
                    tree = std::make_shared<const planning::ContingencyTree>(namingProject(projectPath, [&] {
                                                                                 return planContingency(
                                                                                     project, *design->design, request);
                                                                             }).trees.front());
            }
            flight->options.supervisor =
                makeContingencySupervisor(project, *design->design, *run, contingency, std::move(tree));
        }
        planDescription = "plan " + run->name + " (T = " + printfNumber("%.2f", run->plan.duration_s) + " s) from " +
                          design->source();
        if (worst)
            planDescription += "\nWorst fault: " + worst->fault.fault.name() +
                               " at t = " + printfNumber("%.2f", worst->fault.time_s) + " s (readiness margin " +
                               printfNumber("%.4g", worst->margin) + ")";
    } else {
        settings.faults = faults;
        ownReference = sim::makeReference(setup.reference);
        options.errorSampleTimes_s = sim::referenceErrorSampleTimes(setup.reference);
    }

    CancelFlag never;
    const sim::SimulationResult result =
        flight ? flyPlan(project.airframe, *flight, &never)
               : sim::runSimulation(project.airframe, *ownReference, settings, options, &never);

    Outputs outputs(out);
    if (!csvTarget.empty()) outputs.add(csvTarget, sim::simulationCsv(result));
    if (!jsonTarget.empty()) {
        nlohmann::json j = sim::simulationSummaryJson(result, setup.reference);
        if (run) {
            j["settings"].erase("reference");
            j["plan"] = {{"planner", run->name}, {"duration", run->plan.duration_s}, {"source", design->source()}};
            if (worst)
                j["plan"]["worst_fault"] = {
                    {"mode", worst->fault.fault.name()}, {"time", worst->fault.time_s}, {"margin", worst->margin}};
            if (contingency.mode != ContingencyMode::Off) {
                j["plan"]["contingency"] = contingencyModeName(contingency.mode);
                j["plan"]["keep_ready_plan"] = contingency.keepReadyPlan;
            }
        }
        outputs.add(jsonTarget, j.dump(2) + "\n");
    }
    outputs.commit();
    if (csvTarget != "-" && jsonTarget != "-") printSummary(project, setup, result, planDescription, out);
    return kExitOk;
}

}  // namespace mavrisk::cli
