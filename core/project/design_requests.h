#pragma once
// The use cases of a project's design, one call each, shared by the CLI and the studio: plan the
// project (with the choices a user can override), get its design (stored, or the design procedure
// run now), find a plan by its name, and the worst fault of a plan.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/faults.h"
#include "core/base/progress.h"
#include "core/planning/design_store.h"
#include "core/planning/mission_json.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"

namespace mavrisk {

// What a user chooses for one design run; every unset choice is the project's.
struct PlanRequest {
    std::optional<std::vector<FaultCase>> modes;       // none: the planner block's (every single fault if none)
    std::optional<double> fixedTime_s;                 // none: the minimum-time searches of steps (b)-(d)
    std::optional<planning::WrenchModel> wrenchModel;  // none: the planner block's
    // Drag in the exact flat wrench (none: the planner block's) and its design winds (empty: the
    // planner block's); a design wind turns the aerodynamics on.
    std::optional<bool> aerodynamics;
    std::vector<Eigen::Vector3d> designWinds_mps;
    planning::PlannerSet planners = planning::kAllPlanners;
    bool bothModels = false;  // also run the same design on the other wrench model (not stored)
    // Contingency-ready minimum times (none: the planner block's require_contingency); given, it is
    // written into the planner block like the modes.
    std::optional<planning::ContingencyRequirementBlock> requireContingency;
};

struct PlanOutcome {
    // The project with the design stored; modes and wrench model the request overrides are written
    // into its planner block, so that the stored result describes its inputs.
    Project planned;
    std::optional<planning::DesignResult> otherModel;  // bothModels: the other wrench model's result
};

// The design procedure (a)-(f) on the project with the request's choices. ValidationError naming the
// field for bad choices, CancelledError when `progress` asks. With bothModels the progress is split
// by the models' usual cost (the exact model takes 15-70 times as long).
PlanOutcome planProject(const Project& project, const PlanRequest& request, ProgressSink* progress = nullptr);

// The design a command or view works on: the project's stored one, or the design procedure run now
// with the project's choices (as planProject with an empty request).
struct ProjectDesign {
    std::shared_ptr<const planning::StoredDesign> design;
    bool stored = false;   // the project's own
    bool current = false;  // stored and computed from the project's present inputs
    // "the project's stored design", "... (stale: computed from other inputs)" or "the design
    // procedure run now (the project stores no design)".
    std::string source() const;
};
ProjectDesign ensureDesign(const Project& project, ProgressSink* progress = nullptr);

// Throws ValidationError naming `field` unless the design procedure makes a run of this name for
// the project's modes (planning::comparisonRunNames): checked before a design runs for minutes.
void requirePlannerRunName(const Project& project, const std::string& name, const std::string& field);

// The comparison run `name` with a plan. ValidationError naming `field` otherwise, with the runs
// that have one: "no planner "X" with a plan in the project's stored design (planners: RIP, RSP)".
const planning::PlannerRun& findPlan(const ProjectDesign& design, const std::string& name, const std::string& field);

// Where a plan is least ready (planning::worstMoment over the single faults, or every mode when none
// is single), as the fault to inject there.
struct WorstFault {
    TimedFault fault;   // the mode at the worst sample's time
    double margin = 0;  // its readiness margin [N, N m]; < 0: outside that mode's set
    std::vector<sim::FaultEvent> events() const { return sim::faultEvents(fault); }
};
std::optional<WorstFault> worstFault(const planning::StoredDesign& design, const planning::PlannerRun& run);

}  // namespace mavrisk
