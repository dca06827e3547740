#pragma once
// Internal to the minimum-time search (time_search.cpp) on the exact wrench model: a trial only needs
// to know whether an acceptable plan exists at T, not the SCP's converged plan.
#include "core/planning/planner.h"

namespace mavrisk::planning {

// solveExactPlan that stops at the first iterate which is acceptable (holds every imposed inequality
// on the exact wrench within the violation tolerance and passes the waypoints); stop reason
// "acceptable (search trial)". An SCP that never reaches such an iterate runs and ends exactly as
// solveExactPlan (same iterates, same plan), so a trial it rejects solveExactPlan rejects too.
Plan solveExactPlanUntilAcceptable(const PlanningContext& ctx, const PlanModel& model,
                                   const ConstraintSet& constraints);

}  // namespace mavrisk::planning
