#pragma once
// Headless command-line front end. Each command lives in its own cli_*.cpp and is listed in
// cli.cpp's table; commands use only the core engine, so they need no display.
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/analysis/faults.h"
#include "core/base/errors.h"
#include "core/base/output_files.h"

namespace mavrisk::planning {
struct BranchSettings;
enum class ContinuePace : int;
}  // namespace mavrisk::planning

namespace mavrisk::cli {

using Args = std::vector<std::string>;  // arguments after the command name

struct Command {
    const char* name;
    const char* summary;
    int (*run)(const Args& args, std::ostream& out, std::ostream& err);
};

// Exit codes: 0 success, 1 bad input (file, field or argument), 2 usage error, 3 internal error.
constexpr int kExitOk = 0, kExitBadInput = 1, kExitUsage = 2, kExitInternal = 3;

const std::vector<Command>& commands();
const Command* findCommand(const std::string& name);
// Runs a command by name, turning engine exceptions into one-line messages and exit codes.
int runCommand(const Command& command, const Args& args, std::ostream& out, std::ostream& err);

// Small argument helpers shared by the commands.
// A number of the readable tables: printf `spec`, |v| < 5e-13 printed as 0 (no "-0.0000").
std::string tableNumber(double v, const char* spec = "%8.4f");
// A number formatted by printf `spec` as it is.
std::string printfNumber(const char* spec, double v);

bool hasFlag(const Args& args, const std::string& flag);
// Value after `flag` ("--json FILE"); throws UsageError when the value is missing.
bool takeValue(const Args& args, std::size_t& i, const std::string& flag, std::string& value);
// The last branch of every command's argument loop: an unknown option is a UsageError, the first
// positional argument is the project, a second one is a UsageError.
void takeProjectArgument(const std::string& arg, std::string& projectPath);
// --modes LIST | --all-single | --all-double, as the commands that fly or branch for fault modes
// take them.
struct ModeOptions {
    std::string list;  // comma-separated fault specs (M1,M16,3:40%)
    int order = 0;     // 1: every single fault, 2: every double fault
    // True when args[i] is one of the options (consumed, with its value).
    bool take(const Args& args, std::size_t& i);
    // UsageError when --modes and --all-single / --all-double are both given.
    void check() const;
    bool given() const { return !list.empty() || order > 0; }
    // The modes on `rotorCount` rotors (ValidationError naming --modes for a bad spec or one with
    // no failed rotor); empty when neither option was given.
    std::vector<FaultCase> resolve(int rotorCount) const;
};

// The contingency tree's options, shared by `contingency` and `plan --require-contingency`: the
// grid step (under the command's own flag: --step, --contingency-step), --detection,
// --detection-delay, --branches, --stop-max, --stop-stretch and --continue-pace. A bad value is a ValidationError
// naming the option.
// --stop-stretch F: checked (1 .. 100), a ValidationError naming the option otherwise.
double parseStopStretch(const std::string& value);

struct ContingencyOptions {
    explicit ContingencyOptions(std::string stepFlag) : stepFlag(std::move(stepFlag)) {}
    std::string stepFlag;
    std::optional<double> step_s;
    std::string detection;  // the detector's spec ("rls", "ideal", "delay:0.5"); empty: not given
    std::optional<double> detectionDelay_s;
    std::string branches;  // empty: not given
    std::optional<double> stopMax_s;
    std::optional<planning::ContinuePace> continuePace;
    std::optional<double> stopStretch;
    // True when args[i] is one of the options (consumed, with its value).
    bool take(const Args& args, std::size_t& i);
    bool given() const;
    // The branches and the longest stop given into `branch` (checked, naming the option).
    void applyBranches(planning::BranchSettings& branch) const;
};

// Runs `work` on the project read from `source`: a ValidationError it throws names a field of the
// project's blocks ("planner.time_search.max: ... finds no plan"), so it gets the file in front, as
// the errors of loading do.
template <class Work>
auto namingProject(const std::string& source, Work&& work) -> decltype(work()) {
    try {
        return work();
    } catch (const ValidationError& e) {
        throw e.inSource(source);
    }
}

// Writes `text` to `target`: "-" is stdout, anything else a file written atomically.
void writeOutput(const std::string& target, const std::string& text, std::ostream& out);

// Before any work: every output target (option, path; empty paths are skipped, "-" is standard
// output) must be a possible output file (core checkOutputPath), differ from each input file and
// from the other outputs. Throws ValidationError naming the option and the path.
void checkOutputTargets(const std::vector<std::string>& inputs,
                        const std::vector<std::pair<std::string, std::string>>& targets);

// The outputs of one command, committed together or not at all: files are staged (written beside
// their targets) as they are made; text for "-" is held back; commit() renames every file over its
// target and then prints the held text. A command that fails before commit() leaves no file.
class Outputs {
public:
    explicit Outputs(std::ostream& out) : out_(out) {}
    void add(const std::string& target, const std::string& text);
    void commit();

private:
    std::ostream& out_;
    std::string standardOutput_;
    AtomicFileBatch files_;
};

struct UsageError {
    std::string message;
};

int runAnalyze(const Args&, std::ostream&, std::ostream&);
int runHull(const Args&, std::ostream&, std::ostream&);
int runPreset(const Args&, std::ostream&, std::ostream&);
int runPaperCheck(const Args&, std::ostream&, std::ostream&);
int runSimulate(const Args&, std::ostream&, std::ostream&);
int runPlan(const Args&, std::ostream&, std::ostream&);
int runCampaign(const Args&, std::ostream&, std::ostream&);
int runExport(const Args&, std::ostream&, std::ostream&);       // cli_exchange.cpp
int runImport(const Args&, std::ostream&, std::ostream&);       // cli_exchange.cpp
int runSearch(const Args&, std::ostream&, std::ostream&);       // cli_search.cpp
int runAudit(const Args&, std::ostream&, std::ostream&);        // cli_audit.cpp
int runOptimize(const Args&, std::ostream&, std::ostream&);     // cli_optimize.cpp
int runContingency(const Args&, std::ostream&, std::ostream&);  // cli_contingency.cpp

}  // namespace mavrisk::cli
