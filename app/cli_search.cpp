// mavrisk search: the layout search of core/search (docs/cli.md). This file only reads
// arguments and writes the engine's results.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "app/cli.h"
#include "app/cli_progress.h"
#include "core/base/errors.h"
#include "core/project/project.h"
#include "core/search/layout_search.h"
#include "core/search/search_json.h"

namespace mavrisk::cli {

namespace {

const char* kSearchHelp =
    "Usage: mavrisk search --rotors N [--spins all|balanced|PNPN...[,PPNN...]] [--arm-offset DEG,...]\n"
    "                      [--cant DEG,...] [--dihedral DEG,...] [--arm-length M] [--max-order K]\n"
    "                      [--base PROJECT] [--jobs J] [--json FILE|-] [--csv FILE|-] [--top K]\n"
    "                      [--wrench 4d|6d] [--write-project FILE|- [--rank R]]\n"
    "\n"
    "Every spin string of an N-rotor frame (4..12), one per symmetry class, on a grid of geometries,\n"
    "scored by the hover fault analysis of every fault of order 1..K and ranked: the Pareto front of\n"
    "(worst single-fault margin, double faults controllable, double faults at least stabilizable,\n"
    "mean margin, max thrust), all maximised, then the rest; within each by those in that order.\n"
    "  --rotors N        rotor count, 4..12 (required)\n"
    "  --spins S         all (default: balanced and unbalanced), balanced (as many P as N), or given\n"
    "                    strings of P (counter-clockwise) and N (clockwise), comma-separated\n"
    "  --arm-offset DEG  arm-angle offsets: the arm pairs (1,2), (3,4), ... closer by DEG (even N only)\n"
    "  --cant DEG        thrust-axis tilts in the arm's vertical plane, > 0 away from the centre\n"
    "  --dihedral DEG    arm rise angles (rotor axis perpendicular to the arm)\n"
    "  --arm-length M    arm length (default: the base's mean rotor distance)\n"
    "  --max-order K     faults of order 1..K (default 2)\n"
    "  --wrench 4d|6d    the paper's u = [T, tau] (default) or with the lateral forces F_x, F_y of\n"
    "                    tilted rotors (the same on planar frames)\n"
    "  --base PROJECT    mass, gravity, inertias, b, d, omega_max from this project (default: the paper's\n"
    "                    airframe with N rotors: quad 4, hexa 6, octo 8; else the paper's octocopter)\n"
    "  --jobs J          threads (default: every core); the result does not depend on it\n"
    "  --json FILE       every candidate, rank order (fields in docs/cli.md); - for standard output\n"
    "  --csv FILE        one row per candidate, rank order; - for standard output\n"
    "  --top K           rows of the printed table (default 10; 0: all)\n"
    "  --write-project F the layout of rank R (default 1) as a project: the base project (its\n"
    "                    mission, planner and simulation blocks) with this airframe\n"
    "Without --json/--csv a readable table is printed. With --wrench 4d (the paper's analysis) canted and\n"
    "dihedral frames are scored without their lateral thrust; --wrench 6d keeps it at zero (docs/engine.md).\n";

long long wholeNumber(const std::string& option, const std::string& value) {
    long long v = 0;
    const char* begin = value.data();
    const char* end = begin + value.size();
    const auto r = std::from_chars(begin, end, v);
    if (value.empty() || r.ec != std::errc() || r.ptr != end)
        throw ValidationError(option, "must be a whole number, got '" + value + "'");
    return v;
}

double number(const std::string& option, const std::string& value) {
    // strtod also reads nan and inf, which the engine then refuses by name.
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE)
        throw ValidationError(option, "must be a number, got '" + value + "'");
    return v;
}

std::vector<std::string> splitCommas(const std::string& option, const std::string& text) {
    std::vector<std::string> items;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = text.find(',', start);
        std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        if (item.empty())
            throw ValidationError(option, "item " + std::to_string(items.size() + 1) + " of '" + text + "' is empty");
        items.push_back(item);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return items;
}

std::vector<double> degrees(const std::string& option, const std::string& text) {
    std::vector<double> values;
    for (const std::string& item : splitCommas(option, text)) values.push_back(number(option, item));
    return values;
}

// The engine names settings fields ("cants_deg[1]"); the command names its options ("--cant, value 2").
[[noreturn]] void rethrowAsOption(const ValidationError& e) {
    static const std::pair<const char*, const char*> kOptions[] = {
        {"rotors", "--rotors"},
        {"spins", "--spins"},
        {"arm_offsets_deg", "--arm-offset"},
        {"cants_deg", "--cant"},
        {"dihedrals_deg", "--dihedral"},
        {"arm_length", "--arm-length"},
        {"max_fault_order", "--max-order"},
        {"threads", "--jobs"},
        {"grid", "--arm-offset/--cant/--dihedral"},
    };
    const std::string& field = e.field();
    const std::string problem = std::string(e.what()).substr(field.empty() ? 0 : field.size() + 2);
    for (const auto& [name, option] : kOptions) {
        const std::string prefix = name;
        if (field == prefix) throw ValidationError(option, problem);
        if (field.rfind(prefix + "[", 0) == 0) {
            const int index = std::atoi(field.c_str() + prefix.size() + 1);
            throw ValidationError(std::string(option) + " (value " + std::to_string(index + 1) + ")", problem);
        }
    }
    // Physical parameters come from the base project.
    throw ValidationError("--base: " + field, problem);
}

}  // namespace

int runSearch(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kSearchHelp;
        return kExitOk;
    }
    search::SearchSettings settings;
    std::string basePath, jsonTarget, csvTarget, projectTarget, value;
    std::optional<double> armLength;
    bool haveRotors = false, haveRank = false;
    long long top = 10, rank = 1;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "--rotors", value)) {
            const long long n = wholeNumber("--rotors", value);
            if (n < search::kMinRotors || n > search::kMaxRotors)
                throw ValidationError("--rotors", "must be " + std::to_string(search::kMinRotors) + ".." +
                                                      std::to_string(search::kMaxRotors) + ", got " + value);
            settings.rotorCount = static_cast<int>(n);
            haveRotors = true;
        } else if (takeValue(args, i, "--spins", value)) {
            if (value == "all") {
                settings.spins = search::SpinSelection::All;
            } else if (value == "balanced") {
                settings.spins = search::SpinSelection::Balanced;
            } else {
                settings.spins = search::SpinSelection::Given;
                settings.givenSpins = splitCommas("--spins", value);
            }
        } else if (takeValue(args, i, "--arm-offset", value)) {
            settings.armOffsets_deg = degrees("--arm-offset", value);
        } else if (takeValue(args, i, "--cant", value)) {
            settings.cants_deg = degrees("--cant", value);
        } else if (takeValue(args, i, "--dihedral", value)) {
            settings.dihedrals_deg = degrees("--dihedral", value);
        } else if (takeValue(args, i, "--arm-length", value)) {
            armLength = number("--arm-length", value);
        } else if (takeValue(args, i, "--max-order", value)) {
            const long long k = wholeNumber("--max-order", value);
            if (k < 1 || k > search::kMaxRotors)
                throw ValidationError("--max-order", "must be 1..the rotor count, got " + value);
            settings.maxFaultOrder = static_cast<int>(k);
        } else if (takeValue(args, i, "--wrench", value)) {
            settings.controllability.wrench = parseWrenchModel(value, "--wrench");
        } else if (takeValue(args, i, "--base", value)) {
            basePath = value;
        } else if (takeValue(args, i, "--jobs", value)) {
            const long long j = wholeNumber("--jobs", value);
            if (j < 1 || j > 1024) throw ValidationError("--jobs", "must be 1..1024 threads, got " + value);
            settings.threads = static_cast<int>(j);
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (takeValue(args, i, "--top", value)) {
            top = wholeNumber("--top", value);
            if (top < 0) throw ValidationError("--top", "must be a whole number >= 0, got " + value);
        } else if (takeValue(args, i, "--write-project", value)) {
            projectTarget = value;
        } else if (takeValue(args, i, "--rank", value)) {
            rank = wholeNumber("--rank", value);
            if (rank < 1) throw ValidationError("--rank", "must be 1 or more, got " + value);
            haveRank = true;
        } else {
            throw UsageError{args[i].empty() || args[i][0] != '-' ? "unexpected argument '" + args[i] + "'"
                                                                  : "unknown option '" + args[i] + "'"};
        }
    }
    if (!haveRotors) throw UsageError{"--rotors N is required"};
    if (haveRank && projectTarget.empty()) throw UsageError{"--rank needs --write-project FILE"};
    int stdoutTargets = 0;
    for (const std::string* t : {&jsonTarget, &csvTarget, &projectTarget}) stdoutTargets += *t == "-";
    if (stdoutTargets > 1) throw UsageError{"only one of --json, --csv, --write-project can be standard output"};
    checkOutputTargets({basePath}, {{"--json", jsonTarget}, {"--csv", csvTarget}, {"--write-project", projectTarget}});

    std::optional<Project> base;
    if (!basePath.empty()) {
        base = loadProject(basePath);
        try {
            settings.physics = search::physicalParametersFrom(base->airframe);
            if (!base->name.empty()) settings.physics.baseName = base->name;
        } catch (const ValidationError& e) {
            throw e.inSource("--base " + basePath);
        }
    } else {
        settings.physics = search::defaultPhysicalParameters(settings.rotorCount);
    }
    if (armLength) settings.physics.armLength_m = *armLength;
    try {
        search::validateSearchSettings(settings);
    } catch (const ValidationError& e) {
        rethrowAsOption(e);
    }
    std::unique_ptr<StderrProgress> progress = commandProgress("search", err);
    const search::SearchResult result = search::runLayoutSearch(settings, progress.get());
    progress.reset();  // the bar's line cleared before the results

    Outputs outputs(out);
    if (!jsonTarget.empty()) outputs.add(jsonTarget, search::searchResultToJson(result).dump(2) + "\n");
    if (!csvTarget.empty()) outputs.add(csvTarget, search::searchResultToCsv(result));
    std::string written;
    if (!projectTarget.empty()) {
        if (rank > static_cast<long long>(result.candidates.size()))
            throw ValidationError("--rank", std::to_string(rank) + " but the search has " +
                                                std::to_string(result.candidates.size()) + " layouts");
        const search::LayoutCandidate& chosen = result.ranked(static_cast<int>(rank));
        Project project = base ? *base : Project{};
        project.airframe = search::candidateAirframe(result, chosen);
        project.design.reset();  // a stored comparison belongs to the old airframe
        if (!base) project.name = project.airframe.name;
        // What the base's other blocks say must hold for the new airframe (rotor numbers, modes).
        std::string text;
        try {
            text = projectToJsonText(project);
            (void)projectFromJsonText(text, "--write-project");
        } catch (const ValidationError& e) {
            throw ValidationError("--write-project",
                                  std::string("the base project's blocks do not fit the new airframe: ") + e.what());
        }
        outputs.add(projectTarget, text);
        written = "rank " + std::to_string(rank) + " (" + project.airframe.name + ") written to " + projectTarget;
    }
    outputs.commit();
    if (!jsonTarget.empty() || !csvTarget.empty() || projectTarget == "-") return kExitOk;

    const search::PhysicalParameters& p = settings.physics;
    out << "layout search: " << settings.rotorCount << " rotors, spins " << search::spinSelectionName(settings.spins)
        << ", faults of order 1.." << settings.maxFaultOrder << ", wrench "
        << wrenchModelName(settings.controllability.wrench) << "; " << p.baseName << " (m = " << p.mass_kg
        << " kg, b = " << p.thrustCoefficient << ", d = " << p.dragCoefficient << ", omega_max = " << p.omegaMax_radps
        << " rad/s, arm " << p.armLength_m << " m)\n"
        << result.candidates.size() << " layouts, " << result.frontSize
        << " on the Pareto front (*); margins in N and N m mixed (eq. 31), thrust in N\n\n"
        << "rank   spins         offset   cant  dihedral  worst single    2x ctrl  2x stab  mean margin  max T   "
           "class\n";
    const bool doubles = settings.maxFaultOrder >= 2;
    const std::size_t rows =
        top == 0 ? result.ranking.size() : std::min<std::size_t>(result.ranking.size(), static_cast<std::size_t>(top));
    for (std::size_t r = 0; r < rows; ++r) {
        const search::LayoutCandidate& c = result.ranked(static_cast<int>(r) + 1);
        const search::LayoutScores& s = c.scores;
        std::string spins = c.spins;
        spins.resize(std::max<std::size_t>(spins.size(), 12), ' ');
        out << tableNumber(double(c.rank), "%4.0f") << (c.pareto ? "*  " : "   ") << spins << ' '
            << tableNumber(c.geometry.armOffset_deg, "%6.1f") << ' ' << tableNumber(c.geometry.cant_deg, "%6.1f") << ' '
            << tableNumber(c.geometry.dihedral_deg, "%8.1f") << "  " << tableNumber(s.worstSingleMargin, "%8.4f")
            << ' ';
        std::string fault = s.worstSingleFault;
        fault.resize(5, ' ');
        out << fault << ' ';
        if (doubles)
            out << tableNumber(100 * s.doubleControllableFraction, "%6.1f%%") << ' '
                << tableNumber(100 * s.doubleStabilizableFraction, "%6.1f%%") << ' ';
        else
            out << "     -       - ";
        out << "  " << tableNumber(s.meanMargin, "%9.4f") << "  " << tableNumber(s.maxThrust_N, "%6.2f") << "  "
            << c.classSize << "\n";
    }
    if (!written.empty()) out << "\n" << written << "\n";
    return kExitOk;
}

}  // namespace mavrisk::cli
