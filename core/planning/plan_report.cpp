#include "core/planning/plan_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/base/errors.h"
#include "core/planning/design_store.h"
#include "core/planning/design_tables.h"
#include "core/planning/mission_json.h"

namespace mavrisk::planning {

using nlohmann::json;

bool plannerSelected(const std::string& runName, const PlannerSet& planners) {
    if (runName == "RIP") return true;  // the reference of every comparison
    const std::optional<Planner> p = plannerOfRun(runName);
    return p && planners.count(*p) > 0;
}

namespace {

json timeOrNull(const std::optional<double>& t) { return t ? json(*t) : json(nullptr); }

const PlannerRun* searchedByName(const DesignResult& r, const std::string& name) {
    if (r.rip.name == name && r.rip.searched) return &r.rip;
    for (const PlannerRun& p : r.rcp)
        if (p.name == name) return &p;
    if (r.rcpIntersection && r.rcpIntersection->name == name) return &*r.rcpIntersection;
    if (r.rsp && r.rsp->name == name && r.rsp->searched) return &*r.rsp;
    return nullptr;
}

json runJson(const DesignResult& r, const PlannerRun& run, const ReportOptions& o) {
    const Plan& p = run.plan;
    json j = {{"name", run.name},
              {"time", p.duration_s},
              {"feasible", p.feasible()},
              {"status", qpStatusName(p.status)},
              {"passes_waypoints", p.passesWaypoints},
              {"e_R", p.eR_m},
              {"e_R_per_waypoint", p.eR_m / p.waypointCount},
              {"e_psi", p.ePsi_rad},
              {"e_psi_per_waypoint", p.ePsi_rad / p.waypointCount},
              {"max_position_deviation", p.maxPositionDeviation_m},
              {"max_yaw_deviation", p.maxYawDeviation_rad},
              {"objective", p.objective},
              {"inequalities_per_sample", run.facetsPerSample},
              {"constraints", p.constraintCount},
              {"iterations", p.iterations},
              {"kkt",
               {{"stationarity", p.kkt.stationarity},
                {"primal", p.kkt.primal},
                {"complementarity", p.kkt.complementarity},
                {"duality_gap", p.kkt.dualityGap},
                {"dual_bound", p.kkt.dualBound}}}};
    j["wrench_model"] = wrenchModelName(p.wrenchModel);
    auto finiteOrNull = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    j["worst_margin"] = {{"linearised", finiteOrNull(run.worstMarginLinearised)},
                         {"exact", finiteOrNull(run.worstMarginExact)}};
    if (p.wrenchModel == WrenchModel::Exact)
        j["scp"] = {{"iterations", p.scp.iterations},
                    {"qp_solves", p.scp.qpSolves},
                    {"accepted_steps", p.scp.acceptedSteps},
                    {"max_exact_violation", p.scp.maxExactViolation},
                    {"stop_reason", p.scp.stopReason}};
    const PlannerRun* searched = run.searched ? &run : searchedByName(r, run.name);
    j["t_min"] = searched ? timeOrNull(searched->tMin_s) : json(nullptr);
    if (searched && searched->contingency) j["contingency"] = contingencySearchToJson(*searched->contingency);
    if (!p.message.empty()) j["message"] = p.message;
    json v = json::object();
    for (std::size_t m = 0; m < r.modes.size() && m < run.violations.size(); ++m)
        v[r.modes[m].name] = {{"pairs", run.violations[m].pairs},
                              {"samples", run.violations[m].samples},
                              {"inequalities", run.violations[m].facets},
                              {"worst", run.violations[m].worst}};
    j["violations"] = v;
    if (o.includeSamples) {
        json s = json::array();
        for (std::size_t k = 0; k < p.samples.size(); ++k) {
            const PlanSample& ps = p.samples[k];
            json row = {
                {"t", ps.t},
                {"q", {ps.flat.q[0], ps.flat.q[1], ps.flat.q[2], ps.flat.q[3]}},
                {"wrench", {ps.wrench[0], ps.wrench[1], ps.wrench[2], ps.wrench[3]}},
                {"wrench_linearised",
                 {ps.linearisedWrench[0], ps.linearisedWrench[1], ps.linearisedWrench[2], ps.linearisedWrench[3]}},
                {"wrench_exact", {ps.exactWrench[0], ps.exactWrench[1], ps.exactWrench[2], ps.exactWrench[3]}}};
            if (k < run.readiness.size()) row["readiness"] = run.readiness[k];
            s.push_back(row);
        }
        j["samples"] = s;
    }
    return j;
}

}  // namespace

json designResultToJson(const DesignResult& r, const ReportOptions& o) {
    json j;
    j["wrench_model"] = wrenchModelName(r.wrenchModel);
    if (r.aerodynamics.enabled) j["aerodynamics"] = plannerAerodynamicsToJson(r.aerodynamics);
    j["steps"] = r.steps;
    json modes = json::array();
    for (const ModeInfo& m : r.modes)
        modes.push_back({{"name", m.name},
                         {"probability", m.probability},
                         {"facets", m.facets},
                         {"dimension", m.dimension},
                         {"hover_margin", m.hoverMargin}});
    j["modes"] = modes;
    j["dropped_modes"] = r.droppedModes;
    j["healthy_facets"] = r.healthyFacets;
    j["mission_time"] = r.missionTime_s;
    j["comparison_time"] = r.comparisonTime_s;
    json sel = json::object();
    for (std::size_t m = 0; m < r.modes.size() && m < r.selected.size(); ++m) sel[r.modes[m].name] = r.selected[m];
    j["selected_inequalities"] = sel;
    json planners = json::array();
    for (const PlannerRun& run : r.atComparison)
        if (plannerSelected(run.name, o.planners)) planners.push_back(runJson(r, run, o));
    j["planners"] = planners;
    ReportOptions brief = o;
    brief.includeSamples = false;
    json atMin = json::array();
    for (const PlannerRun* p : searchedRuns(r))
        if (plannerSelected(p->name, o.planners)) atMin.push_back(runJson(r, *p, brief));
    j["at_minimum_time"] = atMin;
    json rounds = json::array();
    for (const RspStarRound& s : r.rspStarRounds)
        rounds.push_back({{"round", s.round},
                          {"inequalities_added", s.facetsAdded},
                          {"inequalities_total", s.facetsTotal},
                          {"violated_pairs", s.violatedPairs},
                          {"feasible", s.feasible}});
    j["rsp_star"] = {{"rounds", rounds}, {"clean", r.rspStarClean}};
    return j;
}

std::string designResultToCsv(const DesignResult& r, const ReportOptions& o) {
    std::ostringstream os;
    os << "planner,time,t,x,y,z,psi,T,tau_x,tau_y,tau_z";
    for (const ModeInfo& m : r.modes) os << ",margin_" << m.name;
    os << "\n";
    os.precision(10);
    for (const PlannerRun& run : r.atComparison) {
        if (!plannerSelected(run.name, o.planners)) continue;
        for (std::size_t k = 0; k < run.plan.samples.size(); ++k) {
            const PlanSample& s = run.plan.samples[k];
            os << '"' << run.name << '"' << ',' << run.plan.duration_s << ',' << s.t;
            for (int a = 0; a < 4; ++a) os << ',' << s.flat.q[a];
            for (int a = 0; a < 4; ++a) os << ',' << s.wrench[a];
            if (k < run.readiness.size())
                for (double d : run.readiness[k]) os << ',' << d;
            os << "\n";
        }
    }
    return os.str();
}

std::string designResultToText(const DesignResult& r, const ReportOptions& o) {
    std::ostringstream os;
    os << "Design procedure (Sec. 5.3), wrench model " << wrenchModelName(r.wrenchModel)
       << (r.wrenchModel == WrenchModel::Exact ? " (inequalities on the exact flat wrench, SCP)"
                                               : " (the paper's linearised flat map)")
       << ":\n";
    for (const std::string& s : r.steps) os << "  " << s << "\n";
    DesignTableOptions to;
    to.planners = o.planners;
    for (const Table& t : {minimumTimesTable(r, to), comparisonTable(r, to), rspComparisonTable(r, to),
                           rspStarRoundsTable(r), readinessTable(r, to)})
        if (!t.rows.empty()) os << "\n" << tableToText(t);
    return os.str();
}

std::vector<WrenchModelRow> compareWrenchModels(const DesignResult& linearised, const DesignResult& exact) {
    if (linearised.wrenchModel != WrenchModel::Linearised)
        throw ValidationError("wrench_model",
                              std::string("the first design must be made on the linearised model, got ") +
                                  wrenchModelName(linearised.wrenchModel));
    if (exact.wrenchModel != WrenchModel::Exact)
        throw ValidationError("wrench_model", std::string("the second design must be made on the exact model, got ") +
                                                  wrenchModelName(exact.wrenchModel));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<WrenchModelRow> rows;
    auto rowOf = [&](const std::string& name) -> WrenchModelRow& {
        for (WrenchModelRow& r : rows)
            if (r.name == name) return r;
        WrenchModelRow r;
        r.name = name;
        r.linearisedPlanOnLinearised = r.linearisedPlanOnExact = r.exactPlanOnLinearised = r.exactPlanOnExact = nan;
        rows.push_back(r);
        return rows.back();
    };
    for (const PlannerRun& run : linearised.atComparison) {
        WrenchModelRow& r = rowOf(run.name);
        r.inLinearised = true;
        const PlannerRun* searched = searchedByName(linearised, run.name);
        if (searched) r.tMinLinearised_s = searched->tMin_s;
        r.feasibleLinearised = run.plan.feasible();
        r.linearisedPlanOnLinearised = run.worstMarginLinearised;
        r.linearisedPlanOnExact = run.worstMarginExact;
    }
    for (const PlannerRun& run : exact.atComparison) {
        WrenchModelRow& r = rowOf(run.name);
        r.inExact = true;
        const PlannerRun* searched = searchedByName(exact, run.name);
        if (searched) r.tMinExact_s = searched->tMin_s;
        r.feasibleExact = run.plan.feasible();
        r.exactPlanOnLinearised = run.worstMarginLinearised;
        r.exactPlanOnExact = run.worstMarginExact;
    }
    return rows;
}

json wrenchModelComparisonToJson(const DesignResult& linearised, const DesignResult& exact) {
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json planners = json::array();
    for (const WrenchModelRow& r : compareWrenchModels(linearised, exact)) {
        planners.push_back(
            {{"name", r.name},
             {"t_min", {{"linearised", timeOrNull(r.tMinLinearised_s)}, {"exact", timeOrNull(r.tMinExact_s)}}},
             {"time_cost",
              r.tMinLinearised_s && r.tMinExact_s ? json(*r.tMinExact_s - *r.tMinLinearised_s) : json(nullptr)},
             {"feasible",
              {{"linearised", r.inLinearised ? json(r.feasibleLinearised) : json(nullptr)},
               {"exact", r.inExact ? json(r.feasibleExact) : json(nullptr)}}},
             {"worst_margin",
              {{"linearised_plan",
                {{"linearised", num(r.linearisedPlanOnLinearised)}, {"exact", num(r.linearisedPlanOnExact)}}},
               {"exact_plan", {{"linearised", num(r.exactPlanOnLinearised)}, {"exact", num(r.exactPlanOnExact)}}}}}});
    }
    return {
        {"linearised", {{"mission_time", linearised.missionTime_s}, {"comparison_time", linearised.comparisonTime_s}}},
        {"exact", {{"mission_time", exact.missionTime_s}, {"comparison_time", exact.comparisonTime_s}}},
        {"planners", planners}};
}

std::string wrenchModelComparisonToText(const DesignResult& linearised, const DesignResult& exact) {
    return tableToText(wrenchModelTable(linearised, exact));
}

}  // namespace mavrisk::planning
