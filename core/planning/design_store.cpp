#include "core/planning/design_store.h"

#include <cmath>

#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/planning/mission_json.h"

namespace mavrisk::planning {

using nlohmann::json;
using namespace mavrisk::jsonio;

namespace {

json storedTime(const std::optional<double>& t) { return t ? json(*t) : json(nullptr); }

std::optional<double> optionalTime(const json& j, const std::string& key, const std::string& path) {
    const json& v = require(j, key, path);
    if (v.is_null()) return std::nullopt;
    const double t = toNumber(v, join(path, key));
    requireMissionTime(t, join(path, key));
    return t;
}

}  // namespace

json contingencySearchToJson(const ContingencySearch& c) {
    json tried = json::array();
    for (const auto& [T, complete] : c.tried) tried.push_back({{"time", T}, {"complete", complete}});
    return {{"status", contingencySearchStatusName(c.status)},
            {"t_min_plain", storedTime(c.plainTMin_s)},
            {"t_min", storedTime(c.tMin_s)},
            {"cost", c.tMin_s && c.plainTMin_s ? json(c.cost_s()) : json(nullptr)},
            {"trees", c.trees},
            {"branches_planned", c.cellsPlanned},
            {"wall_time", c.wallTime_s},
            {"plain_wall_time", c.plainWallTime_s},
            {"step", c.step_s},
            {"tolerance", c.tolerance_s},
            {"detection", c.detection},
            {"detection_delay", c.detectionDelay_s},
            {"detection_delay_source", c.delaySource},
            {"cells_at_plain", c.cellsAtPlain},
            {"missing_at_plain", c.missingAtPlain},
            {"ready_continue", c.readyContinue},
            {"ready_stop", c.readyStop},
            {"tried", tried}};
}

ContingencySearch contingencySearchFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    rejectUnknownKeys(j,
                      {"status", "t_min_plain", "t_min", "cost", "trees", "branches_planned", "wall_time",
                       "plain_wall_time", "step", "tolerance", "detection", "detection_delay", "detection_delay_source",
                       "cells_at_plain", "missing_at_plain", "ready_continue", "ready_stop", "tried"},
                      path);
    ContingencySearch c;
    c.status = contingencySearchStatusFromName(requireString(j, "status", path), join(path, "status"));
    c.plainTMin_s = optionalTime(j, "t_min_plain", path);
    c.tMin_s = optionalTime(j, "t_min", path);
    if ((c.status == ContingencySearch::Status::Ready) != c.tMin_s.has_value())
        throw ValidationError(join(path, "t_min"), "is a time exactly when the status is ready");
    if (c.status != ContingencySearch::Status::NoPlan && !c.plainTMin_s)
        throw ValidationError(join(path, "t_min_plain"), "must be a time unless the status is no_plan");
    auto count = [&](const char* key) {
        return static_cast<int>(toInteger(require(j, key, path), join(path, key), 0, 2147483647LL));
    };
    auto seconds = [&](const char* key) {
        const double v = requireNumber(j, key, path);
        if (!(v >= 0) || !std::isfinite(v)) throw ValidationError(join(path, key), "must be non-negative");
        return v;
    };
    c.trees = count("trees");
    c.cellsPlanned = count("branches_planned");
    c.cellsAtPlain = count("cells_at_plain");
    c.missingAtPlain = count("missing_at_plain");
    c.readyContinue = count("ready_continue");
    c.readyStop = count("ready_stop");
    c.wallTime_s = seconds("wall_time");
    c.plainWallTime_s = seconds("plain_wall_time");
    c.step_s = seconds("step");
    c.tolerance_s = seconds("tolerance");
    c.detectionDelay_s = seconds("detection_delay");
    c.detection = requireString(j, "detection", path);
    c.delaySource = requireString(j, "detection_delay_source", path);
    const json& tried = requireArray(j, "tried", path);
    for (std::size_t i = 0; i < tried.size(); ++i) {
        const std::string tp = index(join(path, "tried"), i);
        if (!tried[i].is_object()) throw ValidationError(tp, "must be an object, got " + describe(tried[i]));
        rejectUnknownKeys(tried[i], {"time", "complete"}, tp);
        const double T = requireNumber(tried[i], "time", tp);
        requireMissionTime(T, join(tp, "time"));
        const json& complete = require(tried[i], "complete", tp);
        if (!complete.is_boolean()) throw ValidationError(join(tp, "complete"), "must be true or false");
        c.tried.emplace_back(T, complete.get<bool>());
    }
    return c;
}

namespace {

json vec(const Eigen::VectorXd& v) {
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
    return a;
}

json planToJson(const Plan& p, bool withSamples) {
    json j = {{"duration", p.duration_s},
              {"status", qpStatusName(p.status)},
              {"passes_waypoints", p.passesWaypoints},
              {"max_position_deviation", p.maxPositionDeviation_m},
              {"max_yaw_deviation", p.maxYawDeviation_rad},
              {"e_R", p.eR_m},
              {"e_psi", p.ePsi_rad},
              {"waypoints", p.waypointCount},
              {"objective", p.objective},
              {"iterations", p.iterations},
              {"working_set_rounds", p.workingSetRounds},
              {"working_set_rows", p.workingSetRows},
              {"constraints", p.constraintCount},
              {"kkt",
               {{"stationarity", p.kkt.stationarity},
                {"primal", p.kkt.primal},
                {"complementarity", p.kkt.complementarity},
                {"dual_sign", p.kkt.dualSign}}},
              {"message", p.message},
              {"wrench_model", wrenchModelName(p.wrenchModel)}};
    // Results stored before the certified solver carry no dual bound (read back as NaN, not written).
    if (std::isfinite(p.kkt.dualBound)) j["kkt"]["dual_bound"] = p.kkt.dualBound;
    if (std::isfinite(p.kkt.dualityGap)) j["kkt"]["duality_gap"] = p.kkt.dualityGap;
    if (p.wrenchModel == WrenchModel::Exact)
        j["scp"] = {{"iterations", p.scp.iterations},
                    {"qp_solves", p.scp.qpSolves},
                    {"accepted_steps", p.scp.acceptedSteps},
                    {"max_exact_violation", p.scp.maxExactViolation},
                    {"final_trust_radius", p.scp.finalTrustRadius},
                    {"stop_reason", p.scp.stopReason}};
    if (withSamples && p.trajectory) {
        json axes = json::array();
        for (int a = 0; a < 4; ++a) {
            const BSplineBasis& b = p.trajectory->basis(a);
            axes.push_back({{"degree", b.degree()},
                            {"intervals", b.intervals()},
                            {"duration", b.duration()},
                            {"control", vec(p.trajectory->controlPoints(a))}});
        }
        j["trajectory"] = {{"axes", axes}};
        json t = json::array(), w = json::array(), wl = json::array(), we = json::array();
        for (const PlanSample& s : p.samples) {
            t.push_back(s.t);
            w.push_back({s.wrench[0], s.wrench[1], s.wrench[2], s.wrench[3]});
            wl.push_back(vec(s.linearisedWrench));
            we.push_back(vec(s.exactWrench));
        }
        j["samples"] = {{"t", t}, {"wrench", w}, {"wrench_linearised", wl}, {"wrench_exact", we}};
    }
    return j;
}

QpStatus statusFromName(const std::string& name, const std::string& field) {
    for (QpStatus s : {QpStatus::Optimal, QpStatus::Infeasible, QpStatus::NotConverged})
        if (name == qpStatusName(s)) return s;
    throw ValidationError(field, "unknown solver status \"" + name + "\"");
}

// Counts and indices: within int, never wrapped.
constexpr long long kIntMax = 2147483647;
// A stored spline: at most the planner's knot intervals (kMaxSplineIntervals), control points
// within 100 times the largest waypoint coordinate.
constexpr double kMaxControlPoint = 100 * kMaxCoordinate_m;
int requireInt(const json& obj, const std::string& key, const std::string& path, long long lo = -1,
               long long hi = kIntMax) {
    return static_cast<int>(toInteger(require(obj, key, path), join(path, key), lo, hi));
}

// `mayBeEmpty`: a run that was neither searched nor planned (files written before fixed-time runs
// stored their RIP plan hold a duration of 0 there): read as an empty plan.
Plan planFromJson(const json& j, const std::string& path, bool mayBeEmpty) {
    Plan p;
    p.duration_s = requireNumber(j, "duration", path);
    if (!(mayBeEmpty && p.duration_s == 0 && !j.contains("trajectory")))
        requireMissionTime(p.duration_s, join(path, "duration"));  // as every mission time of the file
    p.status = statusFromName(requireString(j, "status", path), join(path, "status"));
    p.passesWaypoints = optionalBool(j, "passes_waypoints", path, false);
    p.maxPositionDeviation_m = requireNumber(j, "max_position_deviation", path);
    p.maxYawDeviation_rad = requireNumber(j, "max_yaw_deviation", path);
    p.eR_m = requireNumber(j, "e_R", path);
    p.ePsi_rad = requireNumber(j, "e_psi", path);
    p.waypointCount = requireInt(j, "waypoints", path);
    p.objective = requireNumber(j, "objective", path);
    p.iterations = requireInt(j, "iterations", path);
    p.workingSetRounds = requireInt(j, "working_set_rounds", path);
    p.workingSetRows = requireInt(j, "working_set_rows", path);
    p.constraintCount = requireInt(j, "constraints", path);
    const json& kkt = require(j, "kkt", path);
    const std::string kp = join(path, "kkt");
    p.kkt.stationarity = requireNumber(kkt, "stationarity", kp);
    p.kkt.primal = requireNumber(kkt, "primal", kp);
    p.kkt.complementarity = requireNumber(kkt, "complementarity", kp);
    p.kkt.dualSign = requireNumber(kkt, "dual_sign", kp);
    p.kkt.dualBound = optionalNumber(kkt, "dual_bound", kp, std::nan(""));
    p.kkt.dualityGap = optionalNumber(kkt, "duality_gap", kp, std::nan(""));
    p.message = requireString(j, "message", path);
    if (j.contains("wrench_model"))
        p.wrenchModel = parseWrenchModel(requireString(j, "wrench_model", path), join(path, "wrench_model"));
    if (j.contains("scp")) {
        const json& c = require(j, "scp", path);
        const std::string cp = join(path, "scp");
        p.scp.iterations = requireInt(c, "iterations", cp);
        p.scp.qpSolves = requireInt(c, "qp_solves", cp);
        p.scp.acceptedSteps = requireInt(c, "accepted_steps", cp);
        p.scp.maxExactViolation = requireNumber(c, "max_exact_violation", cp);
        p.scp.finalTrustRadius = requireNumber(c, "final_trust_radius", cp);
        p.scp.stopReason = requireString(c, "stop_reason", cp);
    }
    if (!j.contains("trajectory")) return p;

    const std::string tp = join(path, "trajectory");
    const json& axes = requireArray(require(j, "trajectory", path), "axes", tp);
    if (axes.size() != 4) throw ValidationError(join(tp, "axes"), "must hold 4 axes (x, y, z, psi)");
    std::vector<BSplineBasis> bases;
    std::vector<Eigen::VectorXd> control;
    for (std::size_t a = 0; a < 4; ++a) {
        const std::string ap = index(join(tp, "axes"), a);
        if (!axes[a].is_object()) throw ValidationError(ap, "must be an object, got " + describe(axes[a]));
        const int degree = requireInt(axes[a], "degree", ap, 1, 9);
        const int intervals = requireInt(axes[a], "intervals", ap, 1, kMaxSplineIntervals);
        // The plan's own duration (a knot spacing of at least 1e-8 s): a denormal or huge value would
        // give a knot spacing of 0 or a spline the simulation cannot fly.
        const double duration = requireNumber(axes[a], "duration", ap);
        requireMissionTime(duration, join(ap, "duration"));
        if (std::abs(duration - p.duration_s) > 1e-9 * p.duration_s)
            throw ValidationError(join(ap, "duration"), "must equal the plan's duration " + describe(j.at("duration")) +
                                                            ", got " + describe(axes[a].at("duration")));
        bases.emplace_back(degree, intervals, duration);
        control.push_back(toVector(require(axes[a], "control", ap), join(ap, "control"), intervals + degree));
        for (Eigen::Index i = 0; i < control.back().size(); ++i)
            if (std::abs(control.back()[i]) > kMaxControlPoint)
                throw ValidationError(index(join(ap, "control"), static_cast<std::size_t>(i)),
                                      "must be within +-1e+06 (100 times the largest waypoint coordinate), got " +
                                          describe(axes[a].at("control")[static_cast<std::size_t>(i)]));
    }
    p.trajectory = std::make_shared<SplineTrajectory>(bases, control);

    const std::string sp = join(path, "samples");
    const json& samples = require(j, "samples", path);
    const json& t = requireArray(samples, "t", sp);
    const json& w = requireArray(samples, "wrench", sp);
    if (t.size() != w.size()) throw ValidationError(join(sp, "wrench"), "must have one row per sample time");
    // Both models' wrenches (older files: only the plan's own, which then stands for its model).
    const bool both = samples.contains("wrench_linearised") && samples.contains("wrench_exact");
    const json* wl = both ? &requireArray(samples, "wrench_linearised", sp) : nullptr;
    const json* we = both ? &requireArray(samples, "wrench_exact", sp) : nullptr;
    if (both && (wl->size() != t.size() || we->size() != t.size()))
        throw ValidationError(join(sp, "wrench_exact"), "must have one row per sample time");
    for (std::size_t k = 0; k < t.size(); ++k) {
        PlanSample s;
        s.t = toNumber(t[k], index(join(sp, "t"), k));
        s.flat = p.trajectory->evaluate(s.t);
        s.wrench = toVector(w[k], index(join(sp, "wrench"), k), 4);
        if (both) {
            s.linearisedWrench = toVector((*wl)[k], index(join(sp, "wrench_linearised"), k), 4);
            s.exactWrench = toVector((*we)[k], index(join(sp, "wrench_exact"), k), 4);
        } else {
            (p.wrenchModel == WrenchModel::Exact ? s.exactWrench : s.linearisedWrench) = s.wrench;
        }
        p.samples.push_back(s);
    }
    return p;
}

json runToJson(const PlannerRun& r, bool withSamples) {
    json v = json::array();
    for (const ViolationCount& c : r.violations)
        v.push_back({{"pairs", c.pairs}, {"samples", c.samples}, {"inequalities", c.facets}, {"worst", c.worst}});
    json j = {{"name", r.name},
              {"t_min", r.tMin_s ? json(*r.tMin_s) : json(nullptr)},
              {"searched", r.searched},
              {"inequalities_per_sample", r.facetsPerSample},
              {"plan", planToJson(r.plan, withSamples)},
              {"violations", v}};
    if (withSamples) j["readiness"] = r.readiness;
    if (r.contingency) j["contingency"] = contingencySearchToJson(*r.contingency);
    return j;
}

ViolationCount violationFromJson(const json& j, const std::string& path) {
    ViolationCount c;
    c.pairs = requireInt(j, "pairs", path);
    c.samples = requireInt(j, "samples", path);
    c.worst = requireNumber(j, "worst", path);
    const json& f = requireArray(j, "inequalities", path);
    for (std::size_t i = 0; i < f.size(); ++i) {
        c.facets.push_back(static_cast<int>(toInteger(f[i], index(join(path, "inequalities"), i), 0, kIntMax)));
    }
    return c;
}

std::vector<std::vector<double>> matrixFromJson(const json& j, const std::string& field) {
    if (!j.is_array()) throw ValidationError(field, "must be an array of rows");
    std::vector<std::vector<double>> m;
    for (std::size_t r = 0; r < j.size(); ++r) {
        const Eigen::VectorXd row = toVector(j[r], index(field, r));
        m.emplace_back(row.data(), row.data() + row.size());
    }
    return m;
}

PlannerRun runFromJson(const json& j, const std::string& path) {
    PlannerRun r;
    r.name = requireString(j, "name", path);
    const json& t = require(j, "t_min", path);
    if (!t.is_null()) r.tMin_s = toNumber(t, join(path, "t_min"));
    r.searched = optionalBool(j, "searched", path, false);
    r.facetsPerSample = requireInt(j, "inequalities_per_sample", path);
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    r.plan = planFromJson(require(j, "plan", path), join(path, "plan"), !r.searched && !r.tMin_s);
    const json& v = requireArray(j, "violations", path);
    for (std::size_t i = 0; i < v.size(); ++i)
        r.violations.push_back(violationFromJson(v[i], index(join(path, "violations"), i)));
    if (j.contains("readiness")) r.readiness = matrixFromJson(j.at("readiness"), join(path, "readiness"));
    if (!r.readiness.empty() && r.readiness.size() != r.plan.samples.size())
        throw ValidationError(join(path, "readiness"), "must have one row per plan sample");
    if (j.contains("contingency"))
        r.contingency = contingencySearchFromJson(j.at("contingency"), join(path, "contingency"));
    return r;
}

json optionalRun(const std::optional<PlannerRun>& r, bool withSamples) {
    return r ? runToJson(*r, withSamples) : json(nullptr);
}

std::optional<PlannerRun> optionalRunFromJson(const json& obj, const std::string& key, const std::string& path) {
    const json& v = require(obj, key, path);
    if (v.is_null()) return std::nullopt;
    return runFromJson(v, join(path, key));
}

}  // namespace

json storedDesignToJson(const StoredDesign& s) {
    const DesignResult& r = s.result;
    json modes = json::array();
    for (std::size_t i = 0; i < r.modes.size(); ++i) {
        const ModeInfo& m = r.modes[i];
        json faults = json::array();
        if (i < s.modes.size())
            for (const RotorFault& f : s.modes[i].faults)
                faults.push_back({{"rotor", f.rotor + 1}, {"capacity", f.capacity}});
        modes.push_back({{"name", m.name},
                         {"faults", faults},
                         {"probability", m.probability},
                         {"facets", m.facets},
                         {"dimension", m.dimension},
                         {"hover_margin", m.hoverMargin}});
    }
    json rcp = json::array();
    for (const PlannerRun& p : r.rcp) rcp.push_back(runToJson(p, false));
    json comparison = json::array();
    for (const PlannerRun& p : r.atComparison) comparison.push_back(runToJson(p, true));
    json atTd = json::array();
    for (const ViolationCount& c : r.ripAtMissionTime)
        atTd.push_back({{"pairs", c.pairs}, {"samples", c.samples}, {"inequalities", c.facets}, {"worst", c.worst}});
    json rounds = json::array();
    for (const RspStarRound& k : r.rspStarRounds)
        rounds.push_back({{"round", k.round},
                          {"inequalities_added", k.facetsAdded},
                          {"inequalities_total", k.facetsTotal},
                          {"violated_pairs", k.violatedPairs},
                          {"feasible", k.feasible}});
    json result = {{"wrench_model", wrenchModelName(r.wrenchModel)},
                   {"steps", r.steps},
                   {"modes", modes},
                   {"dropped_modes", r.droppedModes},
                   {"healthy_facets", r.healthyFacets},
                   {"rip", runToJson(r.rip, false)},
                   {"rcp", rcp},
                   {"rcp_intersection", optionalRun(r.rcpIntersection, false)},
                   {"mission_time", r.missionTime_s},
                   {"selected_inequalities", r.selected},
                   {"rip_at_mission_time", atTd},
                   {"rsp", optionalRun(r.rsp, false)},
                   {"comparison_time", r.comparisonTime_s},
                   {"planners", comparison},
                   {"rsp_star_rounds", rounds},
                   {"rsp_star_clean", r.rspStarClean}};
    if (r.aerodynamics.enabled) result["aerodynamics"] = plannerAerodynamicsToJson(r.aerodynamics);
    return {{"inputs", s.inputs}, {"created", s.createdAt}, {"result", result}};
}

StoredDesign storedDesignFromJson(const json& j, int rotorCount, const std::string& path) {
    StoredDesign s;
    rejectUnknownKeys(j, {"inputs", "created", "result"}, path);
    s.inputs = require(j, "inputs", path);
    if (!s.inputs.is_object()) throw ValidationError(join(path, "inputs"), "must be an object");
    s.createdAt = j.contains("created") ? requireString(j, "created", path) : std::string();
    const std::string rp = join(path, "result");
    const json& rj = require(j, "result", path);
    DesignResult& r = s.result;

    const json& steps = requireArray(rj, "steps", rp);
    for (std::size_t i = 0; i < steps.size(); ++i) {
        if (!steps[i].is_string()) throw ValidationError(index(join(rp, "steps"), i), "must be a string");
        r.steps.push_back(steps[i].get<std::string>());
    }
    const json& modes = requireArray(rj, "modes", rp);
    for (std::size_t i = 0; i < modes.size(); ++i) {
        const std::string mp = index(join(rp, "modes"), i);
        ModeInfo m;
        m.name = requireString(modes[i], "name", mp);
        m.probability = requireNumber(modes[i], "probability", mp);
        m.facets = requireInt(modes[i], "facets", mp);
        m.dimension = requireInt(modes[i], "dimension", mp);
        m.hoverMargin = requireNumber(modes[i], "hover_margin", mp);
        FaultCase f;
        const json& faults = requireArray(modes[i], "faults", mp);
        for (std::size_t k = 0; k < faults.size(); ++k) {
            const std::string fp = index(join(mp, "faults"), k);
            const int rotor = requireInt(faults[k], "rotor", fp);
            if (rotor < 1) throw ValidationError(join(fp, "rotor"), "rotors are numbered from 1");
            // The airframe of the file: a mode naming a rotor it lacks is refused here, where the
            // field is, not later by whatever flies the mode.
            if (rotor > rotorCount)
                throw ValidationError(join(fp, "rotor"), "rotor " + std::to_string(rotor) +
                                                             " does not exist (the airframe has " +
                                                             std::to_string(rotorCount) + " rotors, numbered from 1)");
            for (const RotorFault& earlier : f.faults)
                if (earlier.rotor == rotor - 1)
                    throw ValidationError(join(fp, "rotor"),
                                          "rotor " + std::to_string(rotor) + " is named twice in this mode");
            const double capacity = requireNumber(faults[k], "capacity", fp);
            if (capacity < 0 || capacity >= 1) throw ValidationError(join(fp, "capacity"), "must be in [0, 1)");
            f.faults.push_back({rotor - 1, capacity});
        }
        r.modes.push_back(m);
        s.modes.push_back(f);
    }
    const json& dropped = requireArray(rj, "dropped_modes", rp);
    for (const json& d : dropped)
        if (d.is_string()) r.droppedModes.push_back(d.get<std::string>());
    r.healthyFacets = requireInt(rj, "healthy_facets", rp);
    if (rj.contains("wrench_model"))
        r.wrenchModel = parseWrenchModel(requireString(rj, "wrench_model", rp), join(rp, "wrench_model"));
    if (rj.contains("aerodynamics"))
        r.aerodynamics = plannerAerodynamicsFromJson(rj.at("aerodynamics"), join(rp, "aerodynamics"));
    r.rip = runFromJson(require(rj, "rip", rp), join(rp, "rip"));
    const json& rcp = requireArray(rj, "rcp", rp);
    for (std::size_t i = 0; i < rcp.size(); ++i) r.rcp.push_back(runFromJson(rcp[i], index(join(rp, "rcp"), i)));
    r.rcpIntersection = optionalRunFromJson(rj, "rcp_intersection", rp);
    r.missionTime_s = requireNumber(rj, "mission_time", rp);
    const json& sel = requireArray(rj, "selected_inequalities", rp);
    for (std::size_t i = 0; i < sel.size(); ++i) {
        std::vector<int> row;
        if (!sel[i].is_array()) throw ValidationError(index(join(rp, "selected_inequalities"), i), "must be an array");
        for (const json& v : sel[i]) {
            row.push_back(static_cast<int>(toInteger(v, index(join(rp, "selected_inequalities"), i), 0, kIntMax)));
        }
        r.selected.push_back(row);
    }
    const json& atTd = requireArray(rj, "rip_at_mission_time", rp);
    for (std::size_t i = 0; i < atTd.size(); ++i)
        r.ripAtMissionTime.push_back(violationFromJson(atTd[i], index(join(rp, "rip_at_mission_time"), i)));
    r.rsp = optionalRunFromJson(rj, "rsp", rp);
    r.comparisonTime_s = requireNumber(rj, "comparison_time", rp);
    const json& planners = requireArray(rj, "planners", rp);
    for (std::size_t i = 0; i < planners.size(); ++i) {
        PlannerRun run = runFromJson(planners[i], index(join(rp, "planners"), i));
        if (run.violations.size() != r.modes.size())
            throw ValidationError(index(join(rp, "planners"), i) + ".violations", "must have one entry per mode");
        for (const auto& row : run.readiness)
            if (row.size() != r.modes.size())
                throw ValidationError(index(join(rp, "planners"), i) + ".readiness", "must have one column per mode");
        r.atComparison.push_back(std::move(run));
    }
    const json& rounds = requireArray(rj, "rsp_star_rounds", rp);
    for (std::size_t i = 0; i < rounds.size(); ++i) {
        const std::string kp = index(join(rp, "rsp_star_rounds"), i);
        RspStarRound k;
        k.round = requireInt(rounds[i], "round", kp);
        k.facetsAdded = requireInt(rounds[i], "inequalities_added", kp);
        k.facetsTotal = requireInt(rounds[i], "inequalities_total", kp);
        k.violatedPairs = requireInt(rounds[i], "violated_pairs", kp);
        k.feasible = optionalBool(rounds[i], "feasible", kp, true);
        r.rspStarRounds.push_back(k);
    }
    r.rspStarClean = optionalBool(rj, "rsp_star_clean", rp, false);
    return s;
}

json storedPlanToJson(const Plan& plan, bool withSamples) { return planToJson(plan, withSamples); }

Plan storedPlanFromJson(const json& j, const std::string& path) { return planFromJson(j, path, false); }

const PlannerRun* findComparisonRun(const DesignResult& result, const std::string& name) {
    for (const PlannerRun& r : result.atComparison)
        if (r.name == name) return &r;
    return nullptr;
}

std::optional<WorstMoment> worstMoment(const StoredDesign& design, const PlannerRun& run,
                                       const std::vector<std::size_t>& modes) {
    std::vector<std::size_t> chosen = modes;
    if (chosen.empty()) {
        for (std::size_t m = 0; m < design.modes.size(); ++m)
            if (design.modes[m].order() == 1) chosen.push_back(m);
        if (chosen.empty())
            for (std::size_t m = 0; m < design.modes.size(); ++m) chosen.push_back(m);
    }
    std::optional<WorstMoment> worst;
    for (std::size_t k = 0; k < run.readiness.size() && k < run.plan.samples.size(); ++k)
        for (std::size_t m : chosen)
            if (m < run.readiness[k].size() && (!worst || run.readiness[k][m] < worst->margin))
                worst = WorstMoment{m, k, run.plan.samples[k].t, run.readiness[k][m]};
    return worst;
}

}  // namespace mavrisk::planning
