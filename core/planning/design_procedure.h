#pragma once
// The design procedure of Sec. 5.3, steps (a)-(f), as one cancellable job, plus RSP* (beyond the
// paper): iterate the selection of step (e) on the RSP plan until no inequality of a selected mode
// is violated.
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/planning/contingency.h"
#include "core/planning/planner.h"

namespace mavrisk::planning {

// The planner families a design runs besides RIP (which always runs: the others start from its time).
enum class Planner { Rcp, Rsp, RspStar };
using PlannerSet = std::set<Planner>;
inline const PlannerSet kAllPlanners = {Planner::Rcp, Planner::Rsp, Planner::RspStar};
// The family of a comparison run's name ("RCP M1", "RCP M1+M2" -> Rcp, "RSP*" -> RspStar); none for RIP.
std::optional<Planner> plannerOfRun(const std::string& runName);

// The detector's expected delay from a fault to its detection for one plan, as the layer that flies
// plans measures it (the project's rls detector flies probe flights of the plan).
struct ExpectedDetectionDelay {
    double delay_s = 0;
    std::string how;  // "ideal: 0 s", "rls: median of 24 probe flights (24 detected)"
};
using DetectionDelayFunction =
    std::function<ExpectedDetectionDelay(const std::string& planner, const Plan& plan, ProgressSink* progress)>;

// Contingency-ready minimum times: the RIP and RSP searches accept a time only when the plan's
// contingency tree (every mode of interest x fault times on the grid) has a branch in every cell.
// The plain minimum time is searched first; when its tree is not complete the time grows (1.25x, as
// the time search's bracketing) until one is, and the bracket is bisected to `tolerance_s`.
// Completeness is assumed monotone in T, as acceptability is by the time search.
struct ContingencyRequirement {
    bool enabled = false;
    // Grid step, branch settings, threads; the detector's name and delay as stated when
    // `detectionDelay` is unset.
    ContingencySettings tree;
    double tolerance_s = 0;  // final bracket of the search; 0: the time search's tolerance
    // Called once per searched planner with its plain minimum-time plan; its delay is used for every
    // tree of that search. Unset: tree.detectionDelay_s.
    DetectionDelayFunction detectionDelay;
};
// Throws ValidationError naming the field under `path` ("planner.require_contingency.step").
void validateContingencyRequirement(const ContingencyRequirement& requirement, const std::string& path);

struct DesignSettings {
    std::vector<FaultCase> modes;  // step (a): the fault modes of interest
    // Optional per-rotor failure probabilities (0-based rotors): a mode's probability is
    // prod_{i in F} p_i prod_{j not in F} (1 - p_j); modes below `minimumModeProbability` are dropped.
    std::vector<double> rotorFailureProbability;
    double minimumModeProbability = 0;
    bool runRcp = true;              // step (c); off: T_d is the RIP minimum time
    bool runRcpIntersection = true;  // RCP over all modes at once (the paper says infeasible)
    bool runRsp = true;
    bool runRspStar = true;
    int rspStarMaxRounds = 10;
    // Given: no time searches; every planner runs at this time (steps (b)-(d) skipped).
    std::optional<double> fixedTime_s;
    // Threads for the independent planners of step (c) and of the comparison (0: the machine's
    // hardware threads). Every planner writes only its own result: the results do not depend on it.
    int threads = 0;
    // Applied to the RIP search (b) and the RSP search (f); not to the RCP searches (c), whose plans
    // keep each mode's set at every sample, nor to RSP* (not searched). Needs the searches (no fixed time).
    ContingencyRequirement requireContingency;
};

// What the contingency requirement found for one minimum-time search.
struct ContingencySearch {
    enum class Status {
        Ready,           // tMin_s: the shortest time found whose tree is complete
        NoCompleteTree,  // no tried time up to the time search's max has a complete tree
        NoPlan,          // the plain search found no plan: nothing to branch from
    };
    Status status = Status::NoPlan;
    std::optional<double> plainTMin_s;  // the minimum time without the requirement
    std::optional<double> tMin_s;       // with it (Ready only)
    int trees = 0;                      // trees planned (a rejected one stops at its first cell without a branch)
    int cellsPlanned = 0;               // branches planned over all trees
    double wallTime_s = 0;              // of the requirement: delay, trees and the plans beyond the plain search
    double plainWallTime_s = 0;         // of the plain search
    double step_s = 0;                  // the grid
    double tolerance_s = 0;             // the bracket
    std::string detection;              // the detector the delay belongs to
    double detectionDelay_s = 0;
    std::string delaySource;                     // how the delay was found
    std::vector<std::pair<double, bool>> tried;  // (T, tree complete) in the order tried
    int cellsAtPlain = 0, missingAtPlain = 0;    // the plain time's tree: cells, cells found without a branch
    int readyContinue = 0, readyStop = 0;        // the tree at tMin_s: its continue and stop cells (Ready)
    // The complete tree at tMin_s (Ready; not stored in project files).
    std::shared_ptr<const ContingencyTree> tree;
    double cost_s() const { return tMin_s && plainTMin_s ? *tMin_s - *plainTMin_s : 0.0; }
};
const char* contingencySearchStatusName(ContingencySearch::Status status);  // "ready" | "no_complete_tree" | "no_plan"
// ValidationError naming `field` for anything else.
ContingencySearch::Status contingencySearchStatusFromName(const std::string& name, const std::string& field);

struct PlannerRun {
    std::string name;              // "RIP", "RCP M1", "RCP M1+M2", "RSP", "RSP*"
    std::optional<double> tMin_s;  // when searched; none when no acceptable plan up to the limit
    bool searched = false;
    int facetsPerSample = 0;                     // inequalities imposed at every sample
    Plan plan;                                   // at plan.duration_s
    std::vector<ViolationCount> violations;      // per mode of interest
    std::vector<std::vector<double>> readiness;  // [sample][mode] signed distance (> 0 inside)
    // Smallest readiness margin over the samples and modes of interest on each wrench model
    // (whatever model the plan was made on); +inf without modes. Not stored in project files.
    double worstMarginLinearised = 0, worstMarginExact = 0;
    // The contingency requirement's search (DesignSettings::requireContingency), when it applied. When
    // Ready, tMin_s and plan are its time and plan; otherwise the plain search's.
    std::optional<ContingencySearch> contingency;
};

struct RspStarRound {
    int round = 0;
    int facetsAdded = 0;    // selected-mode inequalities added this round
    int facetsTotal = 0;    // selected-mode inequalities imposed after it
    int violatedPairs = 0;  // (sample, inequality) pairs of the modes still violated by its plan
    bool feasible = true;
};

struct ModeInfo {
    std::string name;
    double probability = 1;  // 1 when no rotor probabilities are given
    int facets = 0;          // distinct facets of its admissible set
    int dimension = 4;
    double hoverMargin = 0;  // signed distance of [m g, 0, 0, 0] to its set: < 0, hover impossible
};

struct DesignResult {
    WrenchModel wrenchModel = WrenchModel::Linearised;  // of every plan's inequalities, violations, readiness
    PlannerAerodynamics aerodynamics;                   // the air of every plan's exact wrench
    std::vector<std::string> steps;                     // what each step found, one line each
    std::vector<ModeInfo> modes;                        // after step (a)
    std::vector<std::string> droppedModes;
    int healthyFacets = 0;
    PlannerRun rip;               // step (b), at its minimum time
    std::vector<PlannerRun> rcp;  // step (c), each at its minimum time
    std::optional<PlannerRun> rcpIntersection;
    double missionTime_s = 0;                      // step (d)
    std::vector<std::vector<int>> selected;        // step (e): per mode, the inequalities RIP violates at T_d
    std::vector<ViolationCount> ripAtMissionTime;  // the counts behind the selection
    std::optional<PlannerRun> rsp;                 // step (f), at its minimum time
    double comparisonTime_s = 0;                   // max(T_d, T_min(RSP)): all planners compared there
    std::vector<PlannerRun> atComparison;          // RIP, RCP per mode, [RCP all], RSP, RSP*
    std::vector<RspStarRound> rspStarRounds;
    bool rspStarClean = false;  // RSP* violates no inequality of any selected mode
};

// The runs of the minimum-time searches, in the order of Tables 8, 10, 12: RIP, RCP per mode, RCP
// over all modes, RSP (each when it was searched).
std::vector<const PlannerRun*> searchedRuns(const DesignResult& result);

// Probability of fault mode F from per-rotor failure probabilities p (0-based rotors):
// prod_{i in F} p_i prod_{j not in F} (1 - p_j); 1 when p is empty.
double modeProbability(const FaultCase& mode, const std::vector<double>& rotorFailureProbability);

// The names of the comparison runs the procedure makes for modes of these names, in the order of
// Tables 9, 11, 13: RIP, "RCP M1" per mode, "RCP M1+M2+..." (two or more modes), RSP, RSP*.
std::vector<std::string> comparisonRunNames(const std::vector<std::string>& modeNames);

// The requirement's search for one planner (constraints `cs`) from its plain minimum-time search
// `plain`: the contingency-ready minimum time with its plan in `plan` (left as it is unless Ready).
// Trees are planned on ctx.modes. ValidationError for bad settings, CancelledError when asked.
ContingencySearch searchContingencyTime(const PlanningContext& ctx, const std::string& planner, const ConstraintSet& cs,
                                        const TimeSearchResult& plain, const ContingencyRequirement& requirement,
                                        Plan& plan, ProgressSink* progress = nullptr);

DesignResult runDesignProcedure(const Airframe& airframe, const Mission& mission, const PlannerSettings& settings,
                                const DesignSettings& design, ProgressSink* progress = nullptr);

}  // namespace mavrisk::planning
