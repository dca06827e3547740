// mavrisk optimize: the geometry optimiser of core/optimise (docs/cli.md). This file only reads
// arguments and writes the engine's results.
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "app/cli.h"
#include "app/cli_progress.h"
#include "app/cli_wrench.h"
#include "core/base/errors.h"
#include "core/optimise/geometry_optimiser.h"
#include "core/optimise/optimise_json.h"
#include "core/project/project.h"

namespace mavrisk::cli {

namespace {

const char* kOptimizeHelp =
    "Usage: mavrisk optimize PROJECT --vary KIND[,KIND...] [--symmetry none|alike|alternating|mirror]\n"
    "                        [--objective worst-single|worst-order:K|fmea[:K]|min-power[:K]] [--min-margin M]\n"
    "                        [--power-weight W] [--wrench 4d|6d [--full-actuation]] [--min-hover-thrust-ratio R]\n"
    "                        [--prop-diameter D] [--bounds KIND=LO:HI[,...]] [--starts N] [--seed S]\n"
    "                        [--max-evaluations E] [--jobs J] [--json FILE|-] [--write-project FILE|-]\n"
    "\n"
    "Chooses the project's rotor geometry with NLopt (COBYLA, derivative-free, from N starts) so that\n"
    "hover keeps the largest margin after rotor faults; the optimum is re-analysed by the exact fault\n"
    "analysis (the one of `analyze`). Geometry and variables: docs/engine.md.\n"
    "  --vary KINDS      azimuth, arm-length, cant, dihedral, height, omega-max (required)\n"
    "  --symmetry S      none (a variable per rotor), alike (default: one for every rotor), alternating\n"
    "                    (cant, dihedral +x/-x on odd/even rotors, azimuth the pair offset, the others\n"
    "                    one value per odd and one per even rotor), mirror (about the x-z plane)\n"
    "  --objective O     worst-single (default): the smallest single-fault margin; worst-order:K: the\n"
    "                    smallest over faults of order 1..K; fmea[:K] (K default 2): the expected margin\n"
    "                    with the planner block's rotor failure probabilities (equal weights without);\n"
    "                    min-power[:K] (K default 1): the least thrust lost to tilt with every fault's\n"
    "                    margin at least --min-margin (required with it)\n"
    "  --power-weight W  subtract W (1 - hover thrust ratio) from the margin objectives (default 0)\n"
    "  --wrench 4d|6d    the analysis model (default: the project's analysis.wrench, else 4d)\n"
    "  --full-actuation  with 6d: a case counts only in a 6-D wrench space (every lateral direction\n"
    "                    actuated); elsewhere its margin is capped at 0\n"
    "  --min-hover-thrust-ratio R  weight / total rotor thrust at hover at least R (default 0)\n"
    "  --prop-diameter D rotor centres at least D metres apart (default 0: no constraint)\n"
    "  --bounds B        KIND=LO:HI per kind (azimuth: the offset from the start, deg; cant, dihedral:\n"
    "                    deg; arm-length, height: m; omega-max: rad/s); defaults in docs/cli.md\n"
    "  --starts N        starts (default 8): the project's layout, then N-1 drawn from --seed (default 1)\n"
    "  --max-evaluations E  per start (default 300)\n"
    "  --jobs J          threads (default: every core); the result does not depend on it\n"
    "  --json FILE       variables, every start's history, the exact analysis of the start and the\n"
    "                    optimum (fields in docs/cli.md); - for standard output\n"
    "  --write-project F the project with the optimum's rotors (its other blocks kept)\n";

long long countValue(const std::string& option, const std::string& value) {
    long long v = 0;
    const char* begin = value.data();
    const char* end = begin + value.size();
    const auto r = std::from_chars(begin, end, v);
    if (value.empty() || r.ec != std::errc() || r.ptr != end)
        throw ValidationError(option, "must be a whole number, got '" + value + "'");
    return v;
}

double realValue(const std::string& option, const std::string& value) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw ValidationError(option, "must be a finite number, got '" + value + "'");
    return v;
}

std::vector<std::string> splitOn(const std::string& option, const std::string& text, char separator) {
    std::vector<std::string> items;
    std::size_t start = 0;
    for (;;) {
        const std::size_t at = text.find(separator, start);
        std::string item = text.substr(start, at == std::string::npos ? std::string::npos : at - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        if (item.empty())
            throw ValidationError(option, "item " + std::to_string(items.size() + 1) + " of '" + text + "' is empty");
        items.push_back(item);
        if (at == std::string::npos) break;
        start = at + 1;
    }
    return items;
}

// "worst-order:3" -> the kind and K (fallback when no ":K").
optimise::ObjectiveKind parseObjective(const std::string& value, int& order, bool& orderGiven) {
    const std::size_t colon = value.find(':');
    const std::string name = value.substr(0, colon);
    orderGiven = colon != std::string::npos;
    if (orderGiven) {
        const long long k = countValue("--objective", value.substr(colon + 1));
        if (k < 1 || k > kMaxRotors)
            throw ValidationError("--objective", "the order in '" + value + "' must be 1..the rotor count");
        order = int(k);
    }
    using optimise::ObjectiveKind;
    for (ObjectiveKind o :
         {ObjectiveKind::WorstSingle, ObjectiveKind::WorstOrder, ObjectiveKind::Fmea, ObjectiveKind::MinPower})
        if (name == optimise::objectiveKindName(o)) {
            if (o == ObjectiveKind::WorstSingle && orderGiven)
                throw ValidationError("--objective", "worst-single takes no order, got '" + value + "'");
            if (o == ObjectiveKind::WorstOrder && !orderGiven)
                throw ValidationError("--objective", "worst-order needs its order: worst-order:K, got '" + value + "'");
            return o;
        }
    throw ValidationError("--objective",
                          "unknown objective '" + value + "' (worst-single, worst-order:K, fmea[:K] or min-power[:K])");
}

// The engine names settings fields; the command names its options.
[[noreturn]] void rethrowAsOptimizeOption(const ValidationError& e) {
    static const std::pair<const char*, const char*> kOptions[] = {
        {"vary", "--vary"},
        {"symmetry", "--symmetry"},
        {"bounds", "--bounds"},
        {"fault_order", "--objective"},
        {"rotor_failure_probability", "planner.rotor_failure_probability"},
        {"min_margin", "--min-margin"},
        {"power_weight", "--power-weight"},
        {"min_hover_thrust_ratio", "--min-hover-thrust-ratio"},
        {"prop_diameter", "--prop-diameter"},
        {"starts", "--starts"},
        {"max_evaluations", "--max-evaluations"},
        {"threads", "--jobs"},
        {"full_actuation", "--full-actuation"},
    };
    const std::string& field = e.field();
    const std::string problem = std::string(e.what()).substr(field.empty() ? 0 : field.size() + 2);
    for (const auto& [name, option] : kOptions) {
        const std::string prefix = name;
        if (field == prefix) throw ValidationError(option, problem);
        if (field.rfind(prefix + ".", 0) == 0)
            throw ValidationError(std::string(option) + " " + field.substr(prefix.size() + 1), problem);
        if (field.rfind(prefix + "[", 0) == 0) throw ValidationError(option, field + ": " + problem);
    }
    throw e;
}

}  // namespace

int runOptimize(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kOptimizeHelp;
        return kExitOk;
    }
    optimise::OptimiseSettings settings;
    std::string projectPath, jsonTarget, projectTarget, value, varyText, boundsText;
    std::optional<WrenchModel> wrench;
    std::optional<double> minMargin;
    int order = 0;
    bool orderGiven = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeWrenchOption(args, i, wrench)) {
            continue;
        } else if (args[i] == "--full-actuation") {
            settings.fullActuation = true;
        } else if (takeValue(args, i, "--vary", value)) {
            varyText = value;
            settings.vary.clear();
            for (const std::string& item : splitOn("--vary", value, ','))
                settings.vary.push_back(optimise::parseVariableKind(item, "--vary"));
        } else if (takeValue(args, i, "--symmetry", value)) {
            settings.symmetry = optimise::parseSymmetry(value, "--symmetry");
        } else if (takeValue(args, i, "--objective", value)) {
            settings.objective = parseObjective(value, order, orderGiven);
        } else if (takeValue(args, i, "--min-margin", value)) {
            minMargin = realValue("--min-margin", value);
        } else if (takeValue(args, i, "--power-weight", value)) {
            settings.powerWeight = realValue("--power-weight", value);
        } else if (takeValue(args, i, "--min-hover-thrust-ratio", value)) {
            settings.minHoverThrustRatio = realValue("--min-hover-thrust-ratio", value);
        } else if (takeValue(args, i, "--prop-diameter", value)) {
            settings.propDiameter_m = realValue("--prop-diameter", value);
        } else if (takeValue(args, i, "--bounds", value)) {
            boundsText = value;
            settings.bounds.clear();
            for (const std::string& item : splitOn("--bounds", value, ',')) {
                const std::size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
                if (eq == std::string::npos || colon == std::string::npos)
                    throw ValidationError("--bounds", "'" + item + "' is not KIND=LO:HI");
                optimise::VariableBounds b;
                b.kind = optimise::parseVariableKind(item.substr(0, eq), "--bounds");
                b.lower = realValue("--bounds", item.substr(eq + 1, colon - eq - 1));
                b.upper = realValue("--bounds", item.substr(colon + 1));
                settings.bounds.push_back(b);
            }
        } else if (takeValue(args, i, "--starts", value)) {
            const long long n = countValue("--starts", value);
            if (n < 1 || n > 1024) throw ValidationError("--starts", "must be 1..1024, got " + value);
            settings.starts = int(n);
        } else if (takeValue(args, i, "--seed", value)) {
            const long long s = countValue("--seed", value);
            if (s < 0) throw ValidationError("--seed", "must be a whole number >= 0, got " + value);
            settings.seed = static_cast<std::uint64_t>(s);
        } else if (takeValue(args, i, "--max-evaluations", value)) {
            const long long e = countValue("--max-evaluations", value);
            if (e < 10 || e > 100000) throw ValidationError("--max-evaluations", "must be 10..100000, got " + value);
            settings.maxEvaluations = int(e);
        } else if (takeValue(args, i, "--jobs", value)) {
            const long long j = countValue("--jobs", value);
            if (j < 1 || j > 1024) throw ValidationError("--jobs", "must be 1..1024 threads, got " + value);
            settings.threads = int(j);
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--write-project", value)) {
            projectTarget = value;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    if (settings.vary.empty()) throw UsageError{"--vary KIND[,KIND...] is required"};
    if (settings.objective == optimise::ObjectiveKind::MinPower && !minMargin)
        throw UsageError{"--objective min-power needs --min-margin M"};
    if (minMargin && settings.objective != optimise::ObjectiveKind::MinPower)
        throw UsageError{"--min-margin belongs to --objective min-power"};
    if (minMargin) settings.minMargin = *minMargin;
    if (settings.objective == optimise::ObjectiveKind::Fmea) settings.faultOrder = orderGiven ? order : 2;
    if (settings.objective == optimise::ObjectiveKind::MinPower) settings.faultOrder = orderGiven ? order : 1;
    if (settings.objective == optimise::ObjectiveKind::WorstOrder) settings.faultOrder = order;
    if (jsonTarget == "-" && projectTarget == "-")
        throw UsageError{"only one of --json, --write-project can be standard output"};
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}, {"--write-project", projectTarget}});

    const Project project = loadProject(projectPath);
    settings.controllability.wrench = chosenWrenchModel(project, wrench);
    if (settings.objective == optimise::ObjectiveKind::Fmea && project.planner)
        settings.rotorFailureProbability = project.planner->rotorFailureProbability;
    try {
        (void)optimise::designVariables(project.airframe, settings);
    } catch (const ValidationError& e) {
        if (e.field().rfind("airframe.", 0) == 0) throw e.inSource(projectPath);
        rethrowAsOptimizeOption(e);
    }
    std::unique_ptr<StderrProgress> terminal = commandProgress("optimize", err);
    const optimise::OptimiseResult result =
        optimise::runGeometryOptimisation(project.airframe, settings, terminal.get());
    terminal.reset();

    Outputs outputs(out);
    if (!jsonTarget.empty()) outputs.add(jsonTarget, optimise::optimiseResultToJson(result).dump(2) + "\n");
    if (!projectTarget.empty()) {
        Project written = project;
        written.airframe = result.optimum.airframe;
        written.design.reset();  // a stored comparison belongs to the old airframe
        written.campaign.reset();
        std::string text;
        try {
            text = projectToJsonText(written);
            (void)projectFromJsonText(text, "--write-project");
        } catch (const ValidationError& e) {
            throw ValidationError("--write-project",
                                  std::string("the project's blocks do not fit the new airframe: ") + e.what());
        }
        outputs.add(projectTarget, text);
    }
    outputs.commit();
    if (jsonTarget == "-" || projectTarget == "-") return kExitOk;

    const optimise::StartRun& best = result.runs[std::size_t(result.bestRun)];
    out << "geometry optimisation: " << project.airframe.rotorCount() << " rotors, vary " << varyText << ", symmetry "
        << optimise::symmetryName(settings.symmetry) << ", objective "
        << optimise::objectiveKindName(settings.objective);
    if (settings.objective != optimise::ObjectiveKind::WorstSingle) out << " (orders 1.." << settings.faultOrder << ")";
    out << ", wrench " << wrenchModelName(settings.controllability.wrench) << "\n"
        << result.method << ", " << settings.starts << " starts (seed " << settings.seed << "), " << result.evaluations
        << " evaluations; best: start " << best.index + 1 << " (" << best.evaluations << " evaluations, " << best.stop
        << ")\n";
    if (!result.feasible)
        out << "no feasible layout found; the best infeasible one: " << result.optimum.evaluation.infeasibility << "\n";
    out << "\nvariable                                          start      optimum\n";
    for (std::size_t i = 0; i < result.variables.size(); ++i) {
        std::string name = result.variables[i].name + " [" + optimise::variableKindUnit(result.variables[i].kind) + "]";
        name.resize(std::max<std::size_t>(name.size(), 46), ' ');
        out << name << ' ' << tableNumber(result.variables[i].start, "%10.4f") << ' '
            << tableNumber(result.values[i], "%12.4f") << "\n";
    }
    auto row = [&](const char* label, const optimise::ExactAnalysis& a) {
        const optimise::LayoutEvaluation& e = a.evaluation;
        out << label << tableNumber(e.worstMargin, "%10.4f") << " (" << e.worstFault << ")  "
            << tableNumber(e.objective, "%10.4f") << "  " << tableNumber(e.hoverThrustRatio, "%7.4f") << "  "
            << (a.faultTolerant ? "yes" : "no") << "\n";
    };
    out << "\nexact analysis   worst margin (fault)   objective  thrust ratio  fault tolerant\n";
    row("start layout   ", result.start);
    row("optimum        ", result.optimum);
    for (const OrderSummary& o : result.optimum.table.summary)
        if (o.order > 0)
            out << "optimum, order " << o.order << ": " << o.controllable << " controllable, " << o.marginal
                << " marginal, " << o.stabilizable << " stabilizable, " << o.unstable << " unstable of " << o.cases
                << "\n";
    if (!projectTarget.empty()) out << "\noptimum written to " << projectTarget << "\n";
    return kExitOk;
}

}  // namespace mavrisk::cli
