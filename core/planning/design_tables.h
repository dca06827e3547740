#pragma once
// The design procedure's tables (the paper's Tables 8-13 and what goes beyond them), defined once:
// `mavrisk plan` prints them, the report typesets them, the studio's planner panel shows them.
#include <optional>

#include "core/base/table.h"
#include "core/planning/design_procedure.h"

namespace mavrisk::planning {

struct DesignTableOptions {
    PlannerSet planners = kAllPlanners;     // the families shown besides RIP (always shown)
    double violationTolerance = 1e-6;       // [N | N m]: margins below minus this count as negative
    std::optional<double> timeTolerance_s;  // of the minimum-time bisection, named in the caption
};

// Each planner at its own minimum time (Tables 8, 10, 12). Id planner_minimum_times.
Table minimumTimesTable(const DesignResult& r, const DesignTableOptions& o = {});
// Every planner at the comparison time with violations per mode (Tables 9, 11, 13). Id planner_violations.
Table comparisonTable(const DesignResult& r, const DesignTableOptions& o = {});
// Smallest signed margin of each plan to each mode's set. Id planner_readiness.
Table readinessTable(const DesignResult& r, const DesignTableOptions& o = {});
// RSP (one selection round) against RSP* (iterated). Id rsp_comparison; no rows when neither ran.
Table rspComparisonTable(const DesignResult& r, const DesignTableOptions& o = {});
// RSP*'s rounds. Id rsp_star_rounds; no rows when RSP* needed none.
Table rspStarRoundsTable(const DesignResult& r);
// What each step found. Id design_steps.
Table designStepsTable(const DesignResult& r);
// Every planner on both wrench models (`plan --both-models`). Id wrench_model_comparison.
// ValidationError when a design was made on the other model.
Table wrenchModelTable(const DesignResult& linearised, const DesignResult& exact, const DesignTableOptions& o = {});
// The tables of one design in reading order (the ones without rows left out).
std::vector<Table> designTables(const DesignResult& r, const DesignTableOptions& o = {});

}  // namespace mavrisk::planning
