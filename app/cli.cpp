#include "app/cli.h"
#include "app/cli_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>

#include "core/base/errors.h"
#include "core/planning/contingency.h"
#include "core/project/project.h"

namespace mavrisk::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        {"analyze", "fault table: controllability of hover for every fault case (Sec. 3)", runAnalyze},
        {"audit", "pre-flight fault audit: allocation after removal, margins, PX4 and ArduPilot settings", runAudit},
        {"contingency", "recovery branches for every fault at every moment of a plan (contingency trees)",
         runContingency},
        {"hull", "admissible set of one case: facets, CGAL cross-check, sections (Figs. 6-9)", runHull},
        {"preset", "write one of the paper's airframes as a project file", runPreset},
        {"paper-check", "the paper's Tables 1-7, printed vs computed, cell by cell", runPaperCheck},
        {"simulate", "closed-loop flight with mid-flight rotor faults, PD + allocation + RLS (Sec. 4)", runSimulate},
        {"plan", "RIP, RCP, RSP and RSP* planners with the design procedure (a)-(f) of Sec. 5", runPlan},
        {"campaign", "fault campaigns: every fault at many moments flown, survival per plan, shards", runCampaign},
        {"export", "airframe to PX4 parameters, an ArduPilot motor matrix or a Gazebo model (docs/flight-stacks.md)",
         runExport},
        {"import", "PX4 parameters or an ArduPilot motor matrix to a project (docs/flight-stacks.md)", runImport},
        {"search", "layout search: spin strings and geometries ranked by fault tolerance, Pareto front", runSearch},
        {"optimize", "geometry optimiser: arm angles, cant, dihedral chosen by NLopt for fault tolerance", runOptimize},
    };
    return table;
}

const Command* findCommand(const std::string& name) {
    for (const Command& c : commands())
        if (name == c.name) return &c;
    return nullptr;
}

int runCommand(const Command& command, const Args& args, std::ostream& out, std::ostream& err) {
    const std::string prefix = std::string("mavrisk ") + command.name + ": ";
    try {
        Args rest = args;
        setProgressMode(takeProgressMode(rest));
        return command.run(rest, out, err);
    } catch (const UsageError& e) {
        err << prefix << printableText(e.message) << " (see mavrisk " << command.name << " --help)\n";
        return kExitUsage;
    } catch (const CancelledError&) {
        err << prefix << "cancelled\n";
        return kExitInternal;
    } catch (const ValidationError& e) {
        err << prefix << e.what() << "\n";
        return kExitBadInput;
    } catch (const FileError& e) {
        err << prefix << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        err << prefix << "out of memory (fewer --jobs, or a smaller input, may fit)\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        err << prefix << "internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

std::string tableNumber(double v, const char* spec) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, std::abs(v) < 5e-13 ? 0.0 : v);
    return buf;
}

std::string printfNumber(const char* spec, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return buf;
}

bool hasFlag(const Args& args, const std::string& flag) {
    for (const std::string& a : args)
        if (a == flag) return true;
    return false;
}

namespace {
// Options whose value names a file (or "-"): an empty name is a usage error, not "no file".
bool namesAFile(const std::string& flag) {
    for (const char* f : {"--json", "--csv", "-o", "--output", "--obj", "--vtp", "--save-results", "--write-project",
                          "--tables", "--base"})
        if (flag == f) return true;
    return false;
}
}  // namespace

bool ModeOptions::take(const Args& args, std::size_t& i) {
    if (takeValue(args, i, "--modes", list)) return true;
    if (args[i] == "--all-single" || args[i] == "--all-double") {
        order = args[i] == "--all-single" ? 1 : 2;
        return true;
    }
    return false;
}

void ModeOptions::check() const {
    if (!list.empty() && order) throw UsageError{"--modes excludes --all-single / --all-double"};
}

namespace {
double optionNumber(const std::string& text, const std::string& flag) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError{flag + " needs a number, got '" + printableText(text.substr(0, 40)) + "'"};
    return v;
}
}  // namespace

double parseStopStretch(const std::string& value) {
    const double f = optionNumber(value, "--stop-stretch");
    if (!(f >= 1 && f <= 100)) throw ValidationError("--stop-stretch", "must be between 1 and 100, got " + value);
    return f;
}

bool ContingencyOptions::take(const Args& args, std::size_t& i) {
    std::string value;
    if (takeValue(args, i, stepFlag, value)) {
        step_s = optionNumber(value, stepFlag);
        if (!(*step_s > 0)) throw ValidationError(stepFlag, "must be positive, got " + value);
        if (*step_s < 1e-3) throw ValidationError(stepFlag, "must be at least 0.001 s, got " + value);
        return true;
    }
    if (takeValue(args, i, "--detection", value)) {
        if (value.empty()) throw ValidationError("--detection", "needs rls, ideal or delay:D, got ''");
        detection = value;
        return true;
    }
    if (takeValue(args, i, "--detection-delay", value)) {
        detectionDelay_s = optionNumber(value, "--detection-delay");
        if (!(*detectionDelay_s >= 0)) throw ValidationError("--detection-delay", "must be non-negative, got " + value);
        return true;
    }
    if (takeValue(args, i, "--branches", value)) {
        planning::BranchSettings check;
        planning::parseBranchKinds(value, "--branches", check);
        branches = value;
        return true;
    }
    if (takeValue(args, i, "--stop-stretch", value)) {
        stopStretch = parseStopStretch(value);
        return true;
    }
    if (takeValue(args, i, "--continue-pace", value)) {
        continuePace = planning::continuePaceFromName(value, "--continue-pace");
        return true;
    }
    if (takeValue(args, i, "--stop-max", value)) {
        stopMax_s = optionNumber(value, "--stop-max");
        planning::BranchSettings check;
        check.stopMaxDuration_s = *stopMax_s;
        try {
            planning::validateBranchSettings(check, "");
        } catch (const ValidationError&) {
            throw ValidationError("--stop-max", "must be between 0.2 and 100000 s, got " + value);
        }
        return true;
    }
    return false;
}

bool ContingencyOptions::given() const {
    return step_s || !detection.empty() || detectionDelay_s || !branches.empty() || stopMax_s || continuePace ||
           stopStretch;
}

void ContingencyOptions::applyBranches(planning::BranchSettings& branch) const {
    if (!branches.empty()) planning::parseBranchKinds(branches, "--branches", branch);
    if (stopMax_s) branch.stopMaxDuration_s = *stopMax_s;
    if (continuePace) branch.continuePace = *continuePace;
    if (stopStretch) branch.stopStretch = *stopStretch;
}

std::vector<FaultCase> ModeOptions::resolve(int rotorCount) const {
    if (order) return faultCasesOfOrder(rotorCount, order);
    std::vector<FaultCase> modes;
    std::size_t start = 0;
    while (start <= list.size() && !list.empty()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string spec = list.substr(start, comma - start);
        start = comma + 1;
        if (spec.empty()) continue;
        try {
            modes.push_back(parseFaultSpec(spec, rotorCount));
        } catch (const ValidationError& e) {
            throw ValidationError("--modes", e.what());
        }
        if (modes.back().order() == 0) throw ValidationError("--modes", spec + " names no failed rotor");
    }
    return modes;
}

bool takeValue(const Args& args, std::size_t& i, const std::string& flag, std::string& value) {
    const std::string& a = args[i];
    if (a == flag) {
        if (i + 1 >= args.size()) throw UsageError{flag + " needs a value"};
        value = args[++i];
    } else if (a.rfind(flag + "=", 0) == 0) {
        value = a.substr(flag.size() + 1);
    } else {
        return false;
    }
    if (value.empty() && namesAFile(flag)) throw UsageError{flag + " needs a file name, got ''"};
    return true;
}

void takeProjectArgument(const std::string& arg, std::string& projectPath) {
    if (!arg.empty() && arg[0] == '-' && arg != "-") throw UsageError{"unknown option '" + arg + "'"};
    if (!projectPath.empty()) throw UsageError{"more than one project given ('" + projectPath + "', '" + arg + "')"};
    projectPath = arg;
}

void writeOutput(const std::string& target, const std::string& text, std::ostream& out) {
    if (target == "-") {
        out << text;
        return;
    }
    out.flush();  // a stream target may be this process's standard output: keep the order
    writeFileAtomically(target, text);
}

void checkOutputTargets(const std::vector<std::string>& inputs,
                        const std::vector<std::pair<std::string, std::string>>& targets) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
        const auto& [option, path] = targets[i];
        if (path.empty() || path == "-") continue;
        try {
            checkOutputPath(path);
        } catch (const FileError& e) {
            throw ValidationError(option, e.what());
        }
        for (const std::string& input : inputs)
            if (!input.empty() && sameFile(path, input))
                throw ValidationError(option, "'" + path + "' is an input of this command; refusing to overwrite it");
        if (isStreamTarget(path)) continue;  // /dev/null twice, say: written through, nothing replaced
        for (std::size_t k = 0; k < i; ++k)
            if (!targets[k].second.empty() && targets[k].second != "-" && sameFile(path, targets[k].second))
                throw ValidationError(option, "'" + path + "' is also the file of " + targets[k].first);
    }
}

void Outputs::add(const std::string& target, const std::string& text) {
    if (target == "-")
        standardOutput_ += text;
    else
        files_.stage(target, text);
}

void Outputs::commit() {
    // Test hook (tests/core/test_cli.cpp): stop with every file staged, so a test can signal the
    // process at the moment a run is most likely to leave temporary files behind.
    if (files_.size() > 0 && std::getenv("MAVRISK_TEST_HOLD_BEFORE_COMMIT")) {
        std::fputs("mavrisk: outputs staged\n", stderr);
        std::fflush(stderr);
        for (;;) ::pause();
    }
    out_.flush();  // a stream target may be this process's standard output: keep the order
    files_.commit();
    out_ << standardOutput_;
    standardOutput_.clear();
}

}  // namespace mavrisk::cli
