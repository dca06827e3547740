#include "core/project/design_requests.h"

#include <algorithm>
#include <cmath>

#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/project/contingency_flight.h"

namespace mavrisk {

namespace {

planning::WrenchModel otherWrenchModel(planning::WrenchModel m) {
    return m == planning::WrenchModel::Exact ? planning::WrenchModel::Linearised : planning::WrenchModel::Exact;
}

std::string nameList(const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return list;
}

}  // namespace

PlanOutcome planProject(const Project& project, const PlanRequest& request, ProgressSink* progress) {
    if (request.fixedTime_s && !(std::isfinite(*request.fixedTime_s) && *request.fixedTime_s > 0))
        throw ValidationError("fixed_time", "must be a positive number of seconds, got " +
                                                jsonio::cutText(std::to_string(*request.fixedTime_s)));
    PlanOutcome out;
    out.planned = project;
    planning::DesignSettings design = projectDesignSettings(project);
    if (request.modes) design.modes = *request.modes;
    design.fixedTime_s = request.fixedTime_s;
    design.runRcp = request.planners.count(planning::Planner::Rcp) > 0;
    design.runRcpIntersection = design.runRcp;
    design.runRsp = request.planners.count(planning::Planner::Rsp) > 0;
    design.runRspStar = request.planners.count(planning::Planner::RspStar) > 0;
    if (request.aerodynamics && !*request.aerodynamics && !request.designWinds_mps.empty())
        throw ValidationError("aerodynamics", "off is the vacuum: it excludes a design wind");
    if (request.requireContingency)
        planning::validateContingencyRequirementBlock(*request.requireContingency, "require_contingency");
    if (request.modes || request.wrenchModel || request.aerodynamics || !request.designWinds_mps.empty() ||
        request.requireContingency) {
        planning::PlannerBlock block = project.planner.value_or(planning::PlannerBlock{});
        if (request.requireContingency) block.requireContingency = request.requireContingency;
        if (request.wrenchModel) block.settings.wrenchModel = *request.wrenchModel;
        planning::PlannerAerodynamics& air = block.settings.aerodynamics;
        if (request.aerodynamics && !*request.aerodynamics) air = planning::PlannerAerodynamics{};
        if ((request.aerodynamics && *request.aerodynamics) || !request.designWinds_mps.empty()) air.enabled = true;
        if (!request.designWinds_mps.empty()) air.designWinds_mps = request.designWinds_mps;
        planning::validatePlannerAerodynamics(air, "planner");
        block.modes.clear();
        for (const FaultCase& f : design.modes) block.modes.push_back(f.spec());
        out.planned.planner = block;
    }
    const planning::WrenchModel model =
        out.planned.planner ? out.planned.planner->settings.wrenchModel : planning::PlannerSettings{}.wrenchModel;
    if (out.planned.planner && out.planned.planner->requireContingency &&
        out.planned.planner->requireContingency->enabled) {
        // Checked (the detector too) before the searches run for minutes.
        design.requireContingency =
            contingencyRequirement(out.planned, *out.planned.planner->requireContingency, design.modes,
                                   request.requireContingency ? "require_contingency" : "planner.require_contingency");
        if (design.fixedTime_s && request.requireContingency)
            throw ValidationError("require_contingency", "applies to the minimum-time searches, not to a fixed time");
    }
    if (!request.bothModels) {
        out.planned.design =
            std::make_shared<const planning::StoredDesign>(runProjectDesign(out.planned, design, progress));
        return out;
    }
    // The progress bar's share of each design: the exact one takes 15-70 times as long.
    const double split = model == planning::WrenchModel::Exact ? 0.9 : 0.1;
    const auto prefix = [](planning::WrenchModel m) { return std::string(planning::wrenchModelName(m)) + " model, "; };
    SubProgress first(progress, 0, split, prefix(model));
    out.planned.design = std::make_shared<const planning::StoredDesign>(runProjectDesign(out.planned, design, &first));
    Project other = out.planned;
    if (!other.planner) other.planner = planning::PlannerBlock{};
    other.planner->settings.wrenchModel = otherWrenchModel(model);
    SubProgress second(progress, split, 1, prefix(otherWrenchModel(model)));
    out.otherModel = runProjectDesign(other, design, &second).result;
    return out;
}

std::string ProjectDesign::source() const {
    if (!stored) return "the design procedure run now (the project stores no design)";
    return current ? "the project's stored design" : "the project's stored design (stale: computed from other inputs)";
}

ProjectDesign ensureDesign(const Project& project, ProgressSink* progress) {
    ProjectDesign d;
    if (project.design) {
        d.design = project.design;
        d.stored = true;
        d.current = designIsCurrent(project);
        return d;
    }
    d.design = planProject(project, PlanRequest{}, progress).planned.design;
    return d;
}

void requirePlannerRunName(const Project& project, const std::string& name, const std::string& field) {
    std::vector<std::string> modeNames;
    for (const FaultCase& f : projectDesignSettings(project).modes) modeNames.push_back(f.name());
    const std::vector<std::string> names = planning::comparisonRunNames(modeNames);
    if (std::find(names.begin(), names.end(), name) == names.end())
        throw ValidationError(field, "no planner \"" + jsonio::cutText(name) +
                                         "\" in the design procedure for the project's modes (planners: " +
                                         jsonio::cutText(nameList(names), 200) + ")");
}

const planning::PlannerRun& findPlan(const ProjectDesign& design, const std::string& name, const std::string& field) {
    const planning::PlannerRun* run = planning::findComparisonRun(design.design->result, name);
    if (run && run->plan.trajectory) return *run;
    std::vector<std::string> names;
    for (const planning::PlannerRun& r : design.design->result.atComparison)
        if (r.plan.trajectory) names.push_back(r.name);
    throw ValidationError(field, "no planner \"" + jsonio::cutText(name) + "\" with a plan in " + design.source() +
                                     (names.empty() ? std::string(" (it has none)")
                                                    : " (planners: " + jsonio::cutText(nameList(names), 200) + ")"));
}

std::optional<WorstFault> worstFault(const planning::StoredDesign& design, const planning::PlannerRun& run) {
    const std::optional<planning::WorstMoment> w = planning::worstMoment(design, run);
    if (!w) return std::nullopt;
    return WorstFault{TimedFault{design.modes[w->mode], w->time_s}, w->margin};
}

}  // namespace mavrisk
