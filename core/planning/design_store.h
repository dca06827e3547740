#pragma once
// A design-procedure result kept in the project file (its "results.design" block): everything the
// studio shows (tables, paths, readiness maps) restored without re-planning. Plans at the
// comparison time keep their spline trajectories, sample wrenches and readiness margins; the runs
// of the minimum-time searches keep their scalars only (their samples are not shown anywhere).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/faults.h"
#include "core/planning/design_procedure.h"

namespace mavrisk::planning {

struct StoredDesign {
    DesignResult result;
    std::vector<FaultCase> modes;  // the fault cases behind result.modes, same order
    // What it was computed from ({"airframe", "mission", "planner"} as in the project file): the
    // result is stale when the project's inputs differ.
    nlohmann::json inputs;
    std::string createdAt;  // ISO 8601 UTC, informative
};

nlohmann::json storedDesignToJson(const StoredDesign& stored);
// Validated like the rest of a project file: errors name the field
// ("results.design.result.planners[2].plan.trajectory.axes[0].control"). Plan and trajectory
// durations are mission times (requireMissionTime), the modes' rotors must exist among the
// `rotorCount` rotors of the airframe.
StoredDesign storedDesignFromJson(const nlohmann::json& j, int rotorCount, const std::string& path = "results.design");

// One plan as the results file holds it: scalars, and with `withSamples` its spline trajectory and
// sample wrenches on both models; read back validated, errors naming the field under `path`.
nlohmann::json storedPlanToJson(const Plan& plan, bool withSamples);
Plan storedPlanFromJson(const nlohmann::json& j, const std::string& path);

// A run's contingency requirement (PlannerRun::contingency) as the results file and `mavrisk plan
// --json` hold it (scalars; the accepted tree is not kept); read back validated under `path`.
nlohmann::json contingencySearchToJson(const ContingencySearch& search);
ContingencySearch contingencySearchFromJson(const nlohmann::json& j, const std::string& path);

// The planner runs a table or view can show, in the order of Tables 9, 11, 13 (at the comparison
// time): RIP, RCP per mode, [RCP over all modes], RSP, RSP*.
const PlannerRun* findComparisonRun(const DesignResult& result, const std::string& name);

// Where a plan is least ready: its most negative readiness margin (the first such sample and mode
// on ties, samples in time order).
struct WorstMoment {
    std::size_t mode = 0;    // index into StoredDesign::modes
    std::size_t sample = 0;  // index into the plan's samples
    double time_s = 0;
    double margin = 0;  // signed distance [N, N m]; < 0: that fault there is outside its set
};
// Over the given modes (indices into design.modes); empty: the single-fault modes, or every mode
// when none is a single fault. None when the run holds no margins for them.
std::optional<WorstMoment> worstMoment(const StoredDesign& design, const PlannerRun& run,
                                       const std::vector<std::size_t>& modes = {});

}  // namespace mavrisk::planning
