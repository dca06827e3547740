// mavrisk contingency: the contingency trees of a project's plans (docs/cli.md#contingency).
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <sstream>

#include "app/cli.h"
#include "app/cli_progress.h"
#include "core/base/errors.h"
#include "core/planning/contingency.h"
#include "core/project/contingency_flight.h"
#include "core/project/contingency_store.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"

namespace mavrisk::cli {

namespace {

const char* kContingencyHelp =
    "Usage: mavrisk contingency PROJECT [--planners LIST] [--modes LIST|--all-single|--all-double]\n"
    "                           [--step S] [--detection rls|ideal|delay:D] [--detection-delay S]\n"
    "                           [--branches continue,stop|continue|stop] [--stop-max S] [--jobs N]\n"
    "                           [--continue-pace minimum|schedule] [--stop-stretch F]\n"
    "                           [--json FILE|-] [--csv FILE|-] [--with-trajectories] [--save-results FILE|-]\n"
    "\n"
    "For each plan, every fault mode at fault times 0, S, 2S, ... (default S = 0.25 s): a recovery\n"
    "branch from the plan's state at the detection time (fault time + the detector's expected delay),\n"
    "planned on the mode's admissible set with the exact flat wrench, minimum-time: `continue` through\n"
    "the waypoints ahead to the mission's end, else `stop` (brake to rest and hold), else `none` with\n"
    "the reason. A plan is contingency-ready when every cell has a branch. Plans come from the\n"
    "project's stored design, or the design procedure run now (as `mavrisk plan`).\n"
    "  --planners LIST   comparison runs (RIP,RSP,\"RCP M1\"; default: every one with a plan)\n"
    "  --modes LIST      fault modes (M1,M16,...; default: the design's modes of interest)\n"
    "  --all-single      every single rotor fault;  --all-double  every double rotor fault\n"
    "  --step S          fault-time grid [s] (default 0.25)\n"
    "  --detection D     the detector whose delay is expected (default: the plan flights' rls)\n"
    "  --detection-delay S  the expected delay [s] as given (default: ideal 0, delay:D D, rls the\n"
    "                    median over probe flights of the plan with each mode at 1/4, 1/2, 3/4 of it)\n"
    "  --branches K      which branches to try (default continue,stop)\n"
    "  --stop-max S      longest stop branch tried [s] (default 8)\n"
    "  --stop-stretch F  a stop branch lasts F times its minimum time (1 .. 100, default 1; at most\n"
    "                    the longest stop), when that longer brake is acceptable too\n"
    "  --continue-pace P  a continue branch's time: minimum (default; down to 0.8 of the plan's\n"
    "                    schedule) or schedule (the plan's own, stretched only when the set needs it)\n"
    "  --jobs N          threads (default: every core); the trees do not depend on it\n"
    "  --json FILE       JSON (format mavrisk-contingency; fields in docs/cli.md); - for stdout\n"
    "  --csv FILE        one row per cell; - for standard output\n"
    "  --with-trajectories  JSON: each branch's spline trajectory too (as the results file stores it)\n"
    "  --save-results FILE  the project with the trees stored (its results.contingency block, with the\n"
    "                    design they branch from): `simulate --contingency tree` and `campaign\n"
    "                    --contingency tree` fly them while they are current; may name the project\n"
    "Without --json/--csv to standard output, a summary per plan is printed.\n";

std::vector<std::string> splitCommas(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

double number(const std::string& text, const std::string& flag) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError{flag + " needs a number, got '" + text + "'"};
    return v;
}

std::string csvText(const ContingencyResult& result) {
    std::ostringstream os;
    os.precision(17);
    os << "planner,mode,fault_time_s,detection_time_s,branch,duration_s,min_margin,end_x_m,end_y_m,end_z_m,end_psi_rad,"
          "trials,solve_time_s,reason\n";
    for (const planning::ContingencyTree& t : result.trees)
        for (const planning::ContingencyCell& c : t.cells) {
            const planning::Branch& b = c.branch;
            std::string reason = b.reason;
            for (char& ch : reason)
                if (ch == '"') ch = '\'';
            os << '"' << t.planner << "\"," << t.modes[static_cast<std::size_t>(c.mode)] << ',' << c.faultTime_s << ','
               << c.detectionTime_s << ',' << planning::branchKindName(b.kind) << ',' << b.duration_s << ',';
            if (b.exists() && std::isfinite(b.minMargin)) os << b.minMargin;
            os << ',';
            for (int a = 0; a < 4; ++a) {
                if (b.exists()) os << b.end[a];
                os << ',';
            }
            os << b.trials << ',' << b.solveTime_s << ",\"" << reason << "\"\n";
        }
    return os.str();
}

}  // namespace

int runContingency(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kContingencyHelp;
        return kExitOk;
    }
    std::string projectPath, jsonTarget, csvTarget, saveTarget, value, planners;
    ModeOptions modes;
    ContingencyOptions tree("--step");
    bool withTrajectories = false;
    ContingencyRequest request;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "--planners", value)) {
            planners = value;
        } else if (modes.take(args, i)) {
        } else if (tree.take(args, i)) {
        } else if (takeValue(args, i, "--jobs", value)) {
            const double j = number(value, "--jobs");
            if (!(j >= 1 && j <= 256 && j == std::floor(j)))
                throw UsageError{"--jobs needs a whole number 1..256, got '" + value + "'"};
            request.tree.threads = static_cast<int>(j);
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (takeValue(args, i, "--save-results", value)) {
            saveTarget = value;
        } else if (args[i] == "--with-trajectories") {
            withTrajectories = true;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    modes.check();
    if ((jsonTarget == "-") + (csvTarget == "-") + (saveTarget == "-") > 1)
        throw UsageError{"only one of --json, --csv and --save-results can go to standard output"};
    if (tree.step_s) request.tree.step_s = *tree.step_s;
    request.detectionDelay_s = tree.detectionDelay_s;
    tree.applyBranches(request.tree.branch);
    planning::validateContingencySettings(request.tree, "");
    // --save-results may name the project itself (it stores the trees in it); the others may not.
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}, {"--csv", csvTarget}});
    checkOutputTargets({}, {{"--json", jsonTarget}, {"--csv", csvTarget}, {"--save-results", saveTarget}});

    const Project project = loadProject(projectPath);
    const int rotors = project.airframe.rotorCount();
    if (modes.given()) request.modes = modes.resolve(rotors);
    if (!tree.detection.empty())
        request.detection = sim::parseDetection(tree.detection, "--detection", planFlightSettings(project).detection);
    if (!project.mission)
        throw ValidationError("mission",
                              "the project has no mission block: contingency branches from the plans of the "
                              "project's own mission (add one, e.g. in the studio's Mission dock)");

    std::unique_ptr<StderrProgress> progress = commandProgress("contingency", err);
    const bool designNeeded = !project.design;
    SubProgress designPart(progress.get(), 0.0, designNeeded ? 0.3 : 0.0, "design: ");
    SubProgress treePart(progress.get(), designNeeded ? 0.3 : 0.0, 1.0);
    const ProjectDesign design = namingProject(projectPath, [&] { return ensureDesign(project, &designPart); });
    if (!planners.empty() && planners != "all")
        for (const std::string& name : splitCommas(planners))
            request.planners.push_back(findPlan(design, name, "--planners").name);
    const ContingencyResult result =
        namingProject(projectPath, [&] { return planContingency(project, *design.design, request, &treePart); });
    progress.reset();

    Outputs outputs(out);
    if (!jsonTarget.empty()) {
        nlohmann::json trees = nlohmann::json::array();
        for (std::size_t i = 0; i < result.trees.size(); ++i) {
            nlohmann::json t = planning::contingencyTreeToJson(result.trees[i], withTrajectories, true);
            t["detection_delay_source"] = result.delays[i].how;
            trees.push_back(std::move(t));
        }
        const nlohmann::json j = {{"format", "mavrisk-contingency"},
                                  {"version", 1},
                                  {"project", project.name},
                                  {"design_source", design.source()},
                                  {"trees", trees}};
        outputs.add(jsonTarget, j.dump(1) + "\n");
    }
    if (!csvTarget.empty()) outputs.add(csvTarget, csvText(result));
    if (!saveTarget.empty()) {
        Project saved = project;
        saved.design = design.design;
        StoredContingency stored;
        stored.trees = result.trees;
        for (const DetectionDelay& d : result.delays) stored.delaySources.push_back(d.how);
        stored.inputs = contingencyInputsJson(saved);
        const std::time_t now = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        stored.createdAt = stamp;
        saved.contingency = std::make_shared<const StoredContingency>(std::move(stored));
        outputs.add(saveTarget, projectToJsonText(saved));
    }
    outputs.commit();
    if (jsonTarget != "-" && csvTarget != "-" && saveTarget != "-") {
        out << "Contingency of " << project.name << " (" << design.source() << ")\n";
        for (std::size_t i = 0; i < result.trees.size(); ++i) {
            const planning::ContingencyTree& t = result.trees[i];
            out << "  " << t.planner << " (T = " << printfNumber("%.2f", t.planDuration_s) << " s): " << t.cells.size()
                << " cells, continue " << t.count(planning::BranchKind::Continue) << ", stop "
                << t.count(planning::BranchKind::Stop) << ", none " << t.count(planning::BranchKind::None)
                << (t.ready() ? "; contingency-ready" : "; not contingency-ready") << "\n"
                << "    detection delay " << printfNumber("%.3f", t.settings.detectionDelay_s) << " s ("
                << result.delays[i].how << "), " << printfNumber("%.1f", t.wallTime_s) << " s to plan\n";
        }
    }
    return kExitOk;
}

}  // namespace mavrisk::cli
