#pragma once
// The design procedure of Sec. 5.3, steps (a)-(f), as one cancellable job, plus RSP* (beyond the
// paper): iterate the selection of step (e) on the RSP plan until no inequality of a selected mode
// is violated.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/planning/planner.h"

namespace mavrisk::planning {

// The planner families a design runs besides RIP (which always runs: the others start from its time).
enum class Planner { Rcp, Rsp, RspStar };
using PlannerSet = std::set<Planner>;
inline const PlannerSet kAllPlanners = {Planner::Rcp, Planner::Rsp, Planner::RspStar};
// The family of a comparison run's name ("RCP M1", "RCP M1+M2" -> Rcp, "RSP*" -> RspStar); none for RIP.
std::optional<Planner> plannerOfRun(const std::string& runName);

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
};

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

DesignResult runDesignProcedure(const Airframe& airframe, const Mission& mission, const PlannerSettings& settings,
                                const DesignSettings& design, ProgressSink* progress = nullptr);

}  // namespace mavrisk::planning
