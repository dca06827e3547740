#pragma once
// Contingency on a project: the trees of a design's plans (core/planning/contingency.h) with the
// detector's expected delay, and the supervisor that flies them: at a detection the flight switches
// to the branch of the detected mode, `tree` (the precomputed branch of the latest grid cell at or
// before the detection, joined smoothly) or `online` (a branch planned from the flown state at the
// detection, taking effect a fixed latency later so results are deterministic).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/planning/contingency.h"
#include "core/planning/design_store.h"
#include "core/planning/mission_json.h"
#include "core/project/contingency_settings.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"

namespace mavrisk {

// The planning context of a stored design's plans: the project's mission and planner settings with
// the design's wrench model and air, no modes.
planning::PlanningContext designPlanningContext(const Project& project, const planning::StoredDesign& design);

// The detector's expected delay from fault to detection: 0 for ideal, D for delay:D; for rls (and
// estimate) the median over probe flights of the plan, each mode failing at 1/4, 1/2 and 3/4 of it.
struct DetectionDelay {
    double delay_s = 0;
    int probes = 0;    // flights flown to measure it (0: from the detector's settings)
    int detected = 0;  // of them, with a declaration of the failed rotor
    std::string how;   // "ideal: 0", "delay:0.5", "rls: median of 24 probe flights (24 detected)"
};
DetectionDelay expectedDetectionDelay(const Project& project, const PlanFlight& flight,
                                      const std::vector<FaultCase>& modes, ProgressSink* progress = nullptr);

// The design procedure's contingency requirement from a planner block's `require_contingency`: the
// detector (the block's spec on the plan flights' detector, or theirs) and, for each plan searched,
// its expected delay (the block's, or expectedDetectionDelay over `modes`, measured once per search).
// ValidationError naming the field under `path` ("planner.require_contingency.detection").
planning::ContingencyRequirement contingencyRequirement(const Project& project,
                                                        const planning::ContingencyRequirementBlock& block,
                                                        const std::vector<FaultCase>& modes,
                                                        const std::string& path = "planner.require_contingency");

struct ContingencyRequest {
    std::vector<std::string> planners;                // empty: every comparison run with a plan
    std::optional<std::vector<FaultCase>> modes;      // none: the design's modes of interest
    planning::ContingencySettings tree;               // step, branch settings, threads (delay: below)
    std::optional<sim::DetectionSettings> detection;  // none: the plan-flight default
    std::optional<double> detectionDelay_s;           // none: expectedDetectionDelay
};

struct ContingencyResult {
    std::vector<planning::ContingencyTree> trees;  // request.planners order
    std::vector<DetectionDelay> delays;            // per tree
};

// The trees of the request. ValidationError naming the field ("--planners", "contingency.step"),
// CancelledError when `progress` asks.
ContingencyResult planContingency(const Project& project, const planning::StoredDesign& design,
                                  const ContingencyRequest& request, ProgressSink* progress = nullptr);

// The project's stored tree of `planner` when it is current (contingencyIsCurrent) and was planned
// as asked: every one of `modes` (by their rotors) among its modes, the same grid step, branch
// settings and detector. Null otherwise (plan it: planContingency).
std::shared_ptr<const planning::ContingencyTree> storedTreeFor(const Project& project, const std::string& planner,
                                                               const std::vector<FaultCase>& modes, double step_s,
                                                               const planning::BranchSettings& branch,
                                                               const sim::DetectionSettings& detection);

// The supervisor of a flight of `run` (nullptr for mode Off). Tree mode needs `tree` (of that run).
std::shared_ptr<const sim::ReferenceSupervisor> makeContingencySupervisor(
    const Project& project, const planning::StoredDesign& design, const planning::PlannerRun& run,
    const ContingencyFlightSettings& settings, std::shared_ptr<const planning::ContingencyTree> tree = nullptr);

}  // namespace mavrisk
