// mavrisk plan: the planners of Sec. 5 (RIP, RCP, RSP, RSP*) and the design procedure (a)-(f).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/cli.h"
#include "app/cli_air.h"
#include "app/cli_progress.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_tables.h"
#include "core/planning/plan_report.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"
#include "core/sim/fault_detection.h"

namespace mavrisk::cli {

namespace {

const char* kPlanHelp =
    "Usage: mavrisk plan PROJECT [--modes M1,M16,...|--all-single|--all-double]\n"
    "                    [--planner rip|rcp|rsp|rsp-star|all] [--time T|--min-time]\n"
    "                    [--wrench-model linearised|exact] [--both-models]\n"
    "                    [--aerodynamics on|off] [--design-wind VX,VY,VZ]\n"
    "                    [--require-contingency [--contingency-step S] [--detection rls|ideal|delay:D]\n"
    "                     [--detection-delay S] [--branches K] [--stop-max S] [--continue-pace P]\n"
    "                     [--stop-stretch F]\n"
    "                     [--contingency-tolerance S]]\n"
    "                    [--json FILE|-] [--csv FILE|-] [--tables DIR] [--save-results FILE|-]\n"
    "\n"
    "Plans the project's mission (its `mission` block, else the paper's 21-waypoint Viviani curve)\n"
    "with the risk-insensitive (RIP), risk-conservative (RCP, one per mode and all modes at once),\n"
    "risk-sensitive (RSP) and iterated risk-sensitive (RSP*) planners, following the design steps\n"
    "(a)-(f) of Sec. 5.3, and compares them at one mission time.\n"
    "  --modes LIST     fault modes of interest, comma-separated names (M1,M16,2+5; partial: M3:40%)\n"
    "  --all-single     every single rotor fault (default when the project names no modes)\n"
    "  --all-double     every double rotor fault\n"
    "  --planner P      report RIP plus only this planner family (default all)\n"
    "  --time T         plan every planner at T seconds (no minimum-time searches)\n"
    "  --min-time       search minimum times (steps (b), (c), (f); default)\n"
    "  --wrench-model M the wrench the admissible-set inequalities, violations and readiness use:\n"
    "                   linearised (the paper's flat map, Cases 1-3) or exact (the rigid body's\n"
    "                   flat wrench, planned by sequential convex programming: flight-ready);\n"
    "                   default: the planner block's wrench_model, else linearised\n"
    "  --both-models    also run the design on the other wrench model and compare the planners side\n"
    "                   by side (T_min on each, worst margins of each plan on both models; JSON key\n"
    "                   wrench_model_comparison); the exact design is the slow one\n"
    "  --aerodynamics on|off  body and rotor drag (the airframe's coefficients) in the exact flat\n"
    "                   wrench at the planned velocity; default: the planner block's aerodynamics\n"
    "                   (off: the paper's vacuum). The linearised model does not see the drag\n"
    "  --design-wind VX,VY,VZ  a steady wind in {g} (ENU) [m/s], at most 50 m/s; repeated, a list:\n"
    "                   every sample's exact wrench holds the fault sets at each wind (in place of the\n"
    "                   planner block's design_winds); turns the aerodynamics on\n"
    "  --require-contingency  the RIP and RSP minimum-time searches accept a time only when the plan's\n"
    "                   contingency tree (every mode of interest x fault times on a grid, as\n"
    "                   `mavrisk contingency` plans it) has a branch in every cell: the fastest plans\n"
    "                   with a way out everywhere, with what that costs against the plain minimum times\n"
    "                   (RCP searches are not subject to it); default: the planner block's\n"
    "                   require_contingency. Trees are slow: a coarse grid makes fewer cells\n"
    "  --contingency-step S  the fault-time grid [s] (default 0.25)\n"
    "  --detection D    the detector whose expected delay the branches start after (default: the plan\n"
    "                   flights' rls: measured once per search by probe flights of its plain plan)\n"
    "  --detection-delay S  the expected delay [s] as given\n"
    "  --branches K     continue,stop (default), continue or stop;  --stop-max S  longest stop (8 s)\n"
    "  --continue-pace P  minimum (default) or schedule: a continue branch's time (`mavrisk contingency`)\n"
    "  --stop-stretch F  a stop branch F times its minimum time (default 1)\n"
    "  --contingency-tolerance S  the final bracket of that search (default: the time search's)\n"
    "  --json FILE      JSON (fields in docs/cli.md); - for standard output\n"
    "  --csv FILE       trajectories, wrenches and readiness margins per sample; - for standard output\n"
    "  --tables DIR     also write every table printed below as DIR/<id>.csv and DIR/<id>.json\n"
    "                   (the planner panel's tables; DIR is created when missing)\n"
    "  --save-results FILE  the project with this comparison stored in it (its `results` block, what\n"
    "                   the studio shows and reports); FILE may be PROJECT itself. Modes and wrench\n"
    "                   model given here are written into its planner block, so the stored result\n"
    "                   describes its inputs and the studio knows it is current.\n"
    "Without --json/--csv readable tables (like the paper's Tables 8-13) are printed.\n";

}  // namespace

int runPlan(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kPlanHelp;
        return kExitOk;
    }
    std::string projectPath, jsonTarget, csvTarget, saveTarget, tablesDir, value, modeList, planner = "all";
    int modeOrder = 0;  // 1 all single, 2 all double
    std::optional<double> fixedTime;
    bool minTime = false, haveModes = false, bothModels = false;
    std::optional<planning::WrenchModel> wrenchModel;
    std::optional<bool> aerodynamics;
    std::vector<Eigen::Vector3d> designWinds;
    bool requireContingency = false;
    ContingencyOptions contingency("--contingency-step");
    std::optional<double> contingencyTolerance;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (contingency.take(args, i)) {
        } else if (args[i] == "--require-contingency") {
            requireContingency = true;
        } else if (takeValue(args, i, "--contingency-tolerance", value)) {
            char* end = nullptr;
            const double t = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !std::isfinite(t))
                throw UsageError{"--contingency-tolerance needs a number, got '" + printableText(value.substr(0, 40)) +
                                 "'"};
            if (!(t >= 1e-3 && t <= 100))
                throw ValidationError("--contingency-tolerance", "must be between 0.001 and 100 s, got " + value);
            contingencyTolerance = t;
        } else if (takeValue(args, i, "--modes", value)) {
            if (value.empty()) throw UsageError{"--modes needs mode names (M1,M16,...), got ''"};
            modeList = value;
            haveModes = true;
        } else if (args[i] == "--all-single") {
            modeOrder = 1;
        } else if (args[i] == "--all-double") {
            modeOrder = 2;
        } else if (takeValue(args, i, "--planner", value)) {
            if (value != "rip" && value != "rcp" && value != "rsp" && value != "rsp-star" && value != "all")
                throw UsageError{"--planner must be rip, rcp, rsp, rsp-star or all, got '" + value + "'"};
            planner = value;
        } else if (takeValue(args, i, "--time", value)) {
            char* end = nullptr;
            const double t = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !(t > 0))
                throw UsageError{"--time needs a positive number of seconds, got '" + value + "'"};
            if (!(t >= planning::kMinMissionTime_s && t <= planning::kMaxMissionTime_s))
                throw ValidationError("--time", "must be a time between 0.01 and 100000 s, got " + value);
            fixedTime = t;
        } else if (takeValue(args, i, "--wrench-model", value)) {
            if (value != "linearised" && value != "exact")
                throw UsageError{"--wrench-model must be linearised or exact, got '" + value + "'"};
            wrenchModel = planning::parseWrenchModel(value, "--wrench-model");
        } else if (takeValue(args, i, "--aerodynamics", value)) {
            if (value != "on" && value != "off")
                throw ValidationError("--aerodynamics",
                                      "must be on or off, got '" + printableText(value.substr(0, 40)) + "'");
            aerodynamics = value == "on";
        } else if (takeValue(args, i, "--design-wind", value)) {
            designWinds.push_back(parseWindVector(value, "--design-wind"));
        } else if (args[i] == "--both-models") {
            bothModels = true;
        } else if (args[i] == "--min-time") {
            minTime = true;
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (takeValue(args, i, "--tables", value)) {
            if (value.empty() || value == "-") throw UsageError{"--tables needs a folder name"};
            tablesDir = value;
        } else if (takeValue(args, i, "--save-results", value)) {
            saveTarget = value;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    if (fixedTime && minTime) throw UsageError{"--time and --min-time exclude each other"};
    if (haveModes && modeOrder) throw UsageError{"--modes excludes --all-single / --all-double"};
    if (aerodynamics && !*aerodynamics && !designWinds.empty())
        throw ValidationError("--aerodynamics", "off is the vacuum: it excludes --design-wind");
    if ((contingency.given() || contingencyTolerance) && !requireContingency)
        throw UsageError{
            "--contingency-step, --detection, --detection-delay, --branches, --stop-max, --continue-pace, "
            "--stop-stretch and "
            "--contingency-tolerance go with --require-contingency"};
    if (requireContingency && fixedTime)
        throw UsageError{"--require-contingency applies to the minimum-time searches: it excludes --time"};
    if ((jsonTarget == "-") + (csvTarget == "-") + (saveTarget == "-") > 1)
        throw UsageError{"only one of --json, --csv and --save-results can go to standard output"};
    // --save-results may name the project itself (it stores the comparison in it); the others may not.
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}, {"--csv", csvTarget}});
    checkOutputTargets({}, {{"--json", jsonTarget}, {"--csv", csvTarget}, {"--save-results", saveTarget}});

    const Project project = loadProject(projectPath);
    const int rotors = project.airframe.rotorCount();
    PlanRequest request;
    if (!modeList.empty())
        request.modes = parseFaultList(modeList, rotors);
    else if (modeOrder)
        request.modes = faultCasesOfOrder(rotors, modeOrder);
    request.fixedTime_s = fixedTime;
    request.wrenchModel = wrenchModel;
    request.aerodynamics = aerodynamics;
    request.designWinds_mps = designWinds;
    if (planner != "all") request.planners.clear();
    if (planner == "rcp") request.planners = {planning::Planner::Rcp};
    if (planner == "rsp") request.planners = {planning::Planner::Rsp};
    if (planner == "rsp-star") request.planners = {planning::Planner::Rsp, planning::Planner::RspStar};
    request.bothModels = bothModels;
    if (requireContingency) {
        // The project's block is the base: the options given replace its values.
        planning::ContingencyRequirementBlock block = project.planner && project.planner->requireContingency
                                                          ? *project.planner->requireContingency
                                                          : planning::ContingencyRequirementBlock{};
        block.enabled = true;
        if (contingency.step_s) block.step_s = *contingency.step_s;
        if (!contingency.detection.empty()) {
            if (sim::parseDetection(contingency.detection, "--detection").mode == sim::DetectionMode::Estimate)
                throw ValidationError("--detection",
                                      "contingency needs a detector that declares faults (rls, "
                                      "ideal or delay:D), got estimate");
            block.detection = contingency.detection;
            block.detectionDelay_s.reset();
        }
        if (contingency.detectionDelay_s) block.detectionDelay_s = contingency.detectionDelay_s;
        contingency.applyBranches(block.branch);
        if (contingencyTolerance) block.tolerance_s = *contingencyTolerance;
        request.requireContingency = block;
    }
    const PlanOutcome outcome = namingProject(projectPath, [&] {
        const std::unique_ptr<StderrProgress> progress = commandProgress("plan", err);
        return planProject(project, request, progress.get());
    });
    const Project& planned = outcome.planned;
    const planning::DesignResult& result = planned.design->result;
    const std::optional<planning::DesignResult>& other = outcome.otherModel;
    const planning::PlannerSettings& block =
        planned.planner ? planned.planner->settings : project.planner.value_or(planning::PlannerBlock{}).settings;
    const planning::Mission mission = projectMission(planned).mission;
    const bool primaryIsLinearised = result.wrenchModel == planning::WrenchModel::Linearised;
    auto linearisedResult = [&]() -> const planning::DesignResult& { return primaryIsLinearised ? result : *other; };
    auto exactResult = [&]() -> const planning::DesignResult& { return primaryIsLinearised ? *other : result; };
    Outputs outputs(out);
    if (!saveTarget.empty()) {
        validateAirframe(planned.airframe);
        const std::string text = projectToJsonText(planned);
        (void)projectFromJsonText(text, saveTarget);  // what is saved must load: never store an unreadable result
        outputs.add(saveTarget, text);
    }
    planning::ReportOptions options;
    options.planners = request.planners;
    if (!jsonTarget.empty()) {
        nlohmann::json j = planning::designResultToJson(result, options);
        j["project"] = project.name;
        if (other)
            j["wrench_model_comparison"] = planning::wrenchModelComparisonToJson(linearisedResult(), exactResult());
        outputs.add(jsonTarget, j.dump(1) + "\n");
    }
    if (!csvTarget.empty()) outputs.add(csvTarget, planning::designResultToCsv(result, options));
    if (!tablesDir.empty()) {
        planning::DesignTableOptions tableOptions;
        tableOptions.planners = request.planners;
        tableOptions.timeTolerance_s = block.timeSearch.tolerance_s;
        std::vector<Table> tables = planning::designTables(result, tableOptions);
        if (other) tables.push_back(planning::wrenchModelTable(linearisedResult(), exactResult(), tableOptions));
        std::error_code error;
        std::filesystem::create_directories(tablesDir, error);
        if (error || !std::filesystem::is_directory(tablesDir))
            throw ValidationError("--tables", "'" + tablesDir + "' cannot be created as a folder");
        const std::filesystem::path dir(tablesDir);
        for (const Table& t : tables) {
            outputs.add((dir / (t.id + ".csv")).string(), tableToCsv(t));
            outputs.add((dir / (t.id + ".json")).string(), tableToJson(t).dump(1) + "\n");
        }
    }
    outputs.commit();
    if (!jsonTarget.empty() || !csvTarget.empty() || saveTarget == "-") return kExitOk;
    out << project.name << ": " << mission.waypoints.size() << " waypoints, " << block.samples
        << " samples, waypoint tolerance " << block.waypointTolerance_m << " m, wrench model "
        << planning::wrenchModelName(result.wrenchModel) << "\n\n";
    out << planning::designResultToText(result, options);
    if (other) out << "\n" << planning::wrenchModelComparisonToText(linearisedResult(), exactResult());
    return kExitOk;
}

}  // namespace mavrisk::cli
