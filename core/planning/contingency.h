#pragma once
// Contingency: for a plan, a way out after each rotor fault at each moment, planned before take-off.
//
// A branch starts from a state of the plan (position, velocity, acceleration, yaw and yaw rate at
// the detection time, matched exactly) and is planned on the detected fault mode's admissible set
// with the exact flat wrench (SCP of scp.cpp), minimum-time unless the settings ask for the plan's
// own schedule (continue) or a longer brake (stop):
//   continue  through the waypoints still ahead to the mission's end (their times stretched with
//             the branch's duration);
//   stop      brake to rest and hold where the branch ends (the point it chooses);
// the policy of a cell tries continue, then stop, else the cell has none (with the reason). The
// tree is every mode of interest at fault times on a grid. Qt-free; cancellable with progress.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/planning/planner.h"

namespace mavrisk::planning {

enum class BranchKind { Continue, Stop, None };
const char* branchKindName(BranchKind kind);  // "continue" | "stop" | "none"
// ValidationError naming `field` for anything else.
BranchKind branchKindFromName(const std::string& name, const std::string& field);

// How fast a continue branch flies the waypoints ahead: `minimum`, the shortest time the fault
// mode's set allows (down to 0.8 of the schedule); `schedule`, the plan's own schedule, hurried by
// nothing, stretched only when the set does not allow it.
enum class ContinuePace : int { Minimum, Schedule };
const char* continuePaceName(ContinuePace pace);  // "minimum" | "schedule"
// ValidationError naming `field` for anything else.
ContinuePace continuePaceFromName(const std::string& name, const std::string& field);

struct BranchSettings {
    bool tryContinue = true;
    bool tryStop = true;
    double stopMaxDuration_s = 8.0;  // longest stop branch tried
    // A stop branch's duration: its minimum time times this (at most stopMaxDuration_s), when that
    // longer brake is acceptable too; 1: the minimum time.
    double stopStretch = 1.0;
    double continueMaxStretch = 1.25;  // continue: the schedule ahead stretched at most this much
    ContinuePace continuePace = ContinuePace::Minimum;
    double timeTolerance_s = 0.05;  // the minimum-time search's final bracket
    // SCP linearisations per trial (the planner's scp.max_iterations for the mission): a branch is a
    // replan with a budget; a trial not feasible within it is rejected.
    int maxScpIterations = 10;
    // Constraint samples per second of branch (at least 21 per branch); 0: the plan's own density.
    double samplesPerSecond = 0;
    bool operator==(const BranchSettings&) const = default;
};
// The branches tried as text: "continue,stop", "continue" or "stop" (files and options).
std::string branchKindsSpec(const BranchSettings& settings);
// Sets tryContinue / tryStop from that text; ValidationError naming `field` for anything else.
void parseBranchKinds(const std::string& spec, const std::string& field, BranchSettings& settings);
// Throws ValidationError naming the field under `path` ("contingency.stop_max_duration").
void validateBranchSettings(const BranchSettings& settings, const std::string& path);

struct Branch {
    BranchKind kind = BranchKind::None;
    double startTime_s = 0;  // on the plan's clock (the detection time)
    double duration_s = 0;   // of the branch (0 for none)
    Plan plan;               // its clock starts at 0; empty for none
    // Smallest signed distance of the branch's exact wrench to the fault mode's set over its samples
    // (> 0 inside) [N, N m].
    double minMargin = 0;
    Eigen::Vector4d end = Eigen::Vector4d::Zero();  // [x, y, z, psi] where it ends (stop: the hold point)
    std::string reason;                             // none: why neither kind was found
    double solveTime_s = 0;                         // wall time of the searches (informative)
    int trials = 0;        // exact-wrench plans tried by the searches (the stop's linearised guess not counted)
    int qpIterations = 0;  // interior point iterations of the plans kept
    bool exists() const { return kind != BranchKind::None; }
};

// One branch of the given kind (Continue or Stop) from `start` at `startTime_s` of the plan `plan`
// (made in `context`, whose mission and settings it takes) on `mode`'s admissible set. An infeasible
// branch is a result (kind None with its reason), never an exception; ValidationError for bad
// settings, CancelledError when `progress` asks.
Branch planBranch(const PlanningContext& context, const Plan& plan, const ModeSet& mode, double startTime_s,
                  const FlatOutputSample& start, BranchKind kind, const BranchSettings& settings,
                  ProgressSink* progress = nullptr);
// The policy: continue, else stop, else none (with both reasons).
Branch planBranch(const PlanningContext& context, const Plan& plan, const ModeSet& mode, double startTime_s,
                  const FlatOutputSample& start, const BranchSettings& settings, ProgressSink* progress = nullptr);

struct ContingencySettings {
    double step_s = 0.25;  // fault times 0, step, 2 step, ... below the plan's duration
    // Expected time from the fault to its detection [s]: a cell's branch starts from the plan's state
    // at fault time + this (the detector's expected delay, stated with the tree).
    double detectionDelay_s = 0;
    std::string detection = "ideal";  // the detector the delay belongs to (recorded, informative)
    BranchSettings branch;
    int threads = 0;  // 0: every core
    bool operator==(const ContingencySettings&) const = default;
};
// Throws ValidationError naming the field under `path` ("contingency.step: must be positive ...").
void validateContingencySettings(const ContingencySettings& settings, const std::string& path);

struct ContingencyCell {
    int mode = 0;  // into ContingencyTree::modes
    double faultTime_s = 0;
    double detectionTime_s = 0;  // where the branch starts (capped at the plan's end)
    Branch branch;
};

struct ContingencyTree {
    std::string planner;  // the plan's run name
    double planDuration_s = 0;
    ContingencySettings settings;
    std::vector<std::string> modes;      // names
    std::vector<FaultCase> faults;       // the same modes
    std::vector<ContingencyCell> cells;  // mode-major, fault times ascending
    double wallTime_s = 0;               // of the whole tree (informative)
    // Cells left unplanned (branch none, reason "not planned ...") because the tree was asked to stop
    // at its first cell without a branch (TreeScope::UntilMissing).
    int skipped = 0;
    // Every cell has a branch.
    bool ready() const;
    int count(BranchKind kind) const;
    // The cell of `mode` whose detection time is the latest at or before `detectionTime_s` (the
    // first cell when none is); null when the mode has no cells.
    const ContingencyCell* cellFor(int mode, double detectionTime_s) const;
    // The cell of `mode` whose detection time is the earliest at or after `detectionTime_s`; null
    // when none is (a detection after the last cell's).
    const ContingencyCell* nextCellFor(int mode, double detectionTime_s) const;
};

// Fault times of the grid: 0, step, ... while below `duration_s`.
std::vector<double> contingencyFaultTimes(double duration_s, double step_s);

// Every cell, or only until a cell without a branch is found: enough to tell that a tree is not
// complete (ready() is then false whichever cells were left; which ones may depend on the schedule).
enum class TreeScope { Full, UntilMissing };

// The tree of `plan` for `modes` (admissible sets of the context's airframe). Cells run in
// parallel; each writes only its own slot, so a full tree does not depend on the thread count.
ContingencyTree planContingencyTree(const PlanningContext& context, const std::string& planner, const Plan& plan,
                                    const std::vector<ModeSet>& modes, const ContingencySettings& settings,
                                    ProgressSink* progress = nullptr, TreeScope scope = TreeScope::Full);

// JSON of a tree (format fields in docs/file-format.md: the results file's "contingency" block and
// `mavrisk contingency --json`): per cell the branch with its trajectory when `withBranches`, and
// its samples (t, q, wrench) when `withSamples`.
nlohmann::json contingencyTreeToJson(const ContingencyTree& tree, bool withBranches, bool withSamples);
// Validated key by key, errors naming the field ("results.contingency[0].cells[3].branch").
ContingencyTree contingencyTreeFromJson(const nlohmann::json& j, int rotorCount, const std::string& path);

}  // namespace mavrisk::planning
