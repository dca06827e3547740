#pragma once
// A design-procedure result kept in the project file (its "results.design" block): everything the
// studio shows (tables, paths, readiness maps) restored without re-planning. Plans at the
// comparison time keep their spline trajectories, sample wrenches and readiness margins; the runs
// of the minimum-time searches keep their scalars only (their samples are not shown anywhere).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/faults.h"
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
// Errors name the field ("results.design.result.planners[2].plan.trajectory.axes[0].control").
StoredDesign storedDesignFromJson(const nlohmann::json& j, const std::string& path = "results.design");

// The planner runs a table or view can show, in the order of Tables 9, 11, 13 (at the comparison
// time): RIP, RCP per mode, [RCP over all modes], RSP, RSP*.
const PlannerRun* findComparisonRun(const DesignResult& result, const std::string& name);

}  // namespace mavrisk::planning
