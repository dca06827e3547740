#include "core/optimise/optimise_json.h"

#include <cmath>

#include "core/analysis/exports.h"
#include "core/base/json_fields.h"

namespace mavrisk::optimise {

using nlohmann::json;

namespace {

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

nlohmann::json exactAnalysisToJson(const ExactAnalysis& x) {
    json rotors = json::array();
    for (std::size_t k = 0; k < x.geometry.size(); ++k) {
        const RotorGeometry& g = x.geometry[k];
        const Rotor& r = x.airframe.rotors[k];
        rotors.push_back({{"rotor", k + 1},
                          {"azimuth_deg", g.azimuth_deg},
                          {"arm_length", g.armLength_m},
                          {"cant_deg", g.cant_deg},
                          {"dihedral_deg", g.dihedral_deg},
                          {"height", g.height_m},
                          {"omega_max", g.omegaMax_radps},
                          {"spin", spinName(r.spin)},
                          {"position", jsonio::toJsonArray(r.position_m)},
                          {"axis", jsonio::toJsonArray(Eigen::Vector3d(r.axis.normalized()))}});
    }
    json cases = json::array();
    for (const HoverAnalysis& h : x.table.cases)
        cases.push_back({{"fault", h.fault.name()},
                         {"order", h.fault.order()},
                         {"class", hoverClassName(h.hoverClass)},
                         {"margin", h.margin},
                         {"set_dimension", h.setDimension},
                         {"wrench_dimension", h.wrenchDimension}});
    const LayoutEvaluation& e = x.evaluation;
    json j = {{"rotors", rotors},
              {"healthy_class", hoverClassName(x.healthyClass)},
              {"healthy_margin", x.healthyMargin},
              {"worst_margin", e.worstMargin},
              {"worst_fault", e.worstFault},
              {"expected_margin", e.expectedMargin},
              {"objective", e.objective},
              {"fault_tolerant", x.faultTolerant},
              {"hover_thrust_ratio", e.hoverThrustRatio},
              {"hover_speed_squared_sum", e.hoverSpeedSquaredSum},
              {"min_rotor_distance", e.minRotorDistance_m},
              {"feasible", e.feasible()},
              {"infeasibility", e.infeasibility},
              {"summary", summaryToJson(x.table.summary)},
              {"cases", cases}};
    return j;
}

nlohmann::json optimiseResultToJson(const OptimiseResult& r) {
    const OptimiseSettings& s = r.settings;
    json vary = json::array();
    for (VariableKind k : s.vary) vary.push_back(variableKindName(k));
    json probabilities = s.rotorFailureProbability;
    json variables = json::array();
    for (std::size_t i = 0; i < r.variables.size(); ++i) {
        const DesignVariable& v = r.variables[i];
        json rotors = json::array();
        for (int k : v.rotors) rotors.push_back(k + 1);
        variables.push_back({{"name", v.name},
                             {"kind", variableKindName(v.kind)},
                             {"unit", variableKindUnit(v.kind)},
                             {"rotors", rotors},
                             {"lower", v.lower},
                             {"upper", v.upper},
                             {"start", v.start},
                             {"value", r.values[i]}});
    }
    json starts = json::array();
    for (const StartRun& run : r.runs) {
        json history = json::array(), best = json::array();
        for (double v : run.history) history.push_back(numberOrNull(v));
        for (double v : run.bestHistory) best.push_back(numberOrNull(v));
        starts.push_back({{"start", run.index + 1},
                          {"start_values", run.startValues},
                          {"values", run.values},
                          {"start_objective", run.startObjective},
                          {"objective", run.objective},
                          {"feasible", run.feasible},
                          {"violation", run.violation},
                          {"evaluations", run.evaluations},
                          {"stop", run.stop},
                          {"history", history},
                          {"best_history", best}});
    }
    const ExactAnalysis& a = r.start;
    const ExactAnalysis& b = r.optimum;
    json comparison = {{"worst_margin_gain", b.evaluation.worstMargin - a.evaluation.worstMargin},
                       {"objective_gain", b.evaluation.objective - a.evaluation.objective},
                       {"hover_thrust_ratio_change", b.evaluation.hoverThrustRatio - a.evaluation.hoverThrustRatio},
                       {"start_fault_tolerant", a.faultTolerant},
                       {"optimum_fault_tolerant", b.faultTolerant}};
    const bool orders = s.objective != ObjectiveKind::WorstSingle;
    return {{"format", "mavrisk-geometry-optimisation"},
            {"version", 1},
            {"settings",
             {{"vary", vary},
              {"symmetry", symmetryName(s.symmetry)},
              {"objective", objectiveKindName(s.objective)},
              {"fault_order", orders ? s.faultOrder : 1},
              {"wrench", wrenchModelName(s.controllability.wrench)},
              {"full_actuation", s.fullActuation},
              {"rotor_failure_probability", probabilities},
              {"min_margin", s.minMargin},
              {"power_weight", s.powerWeight},
              {"min_hover_thrust_ratio", s.minHoverThrustRatio},
              {"prop_diameter", s.propDiameter_m},
              {"starts", s.starts},
              {"seed", s.seed},
              {"max_evaluations", s.maxEvaluations}}},
            {"method", r.method},
            {"variables", variables},
            {"starts", starts},
            {"best_start", r.bestRun + 1},
            {"feasible", r.feasible},
            {"infeasibility", r.feasible ? std::string() : r.optimum.evaluation.infeasibility},
            {"evaluations", r.evaluations},
            {"start_layout", exactAnalysisToJson(r.start)},
            {"optimum", exactAnalysisToJson(r.optimum)},
            {"comparison", comparison}};
}

}  // namespace mavrisk::optimise
