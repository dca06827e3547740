#include "core/planning/mission_json.h"

#include <cmath>
#include <limits>

#include "core/base/json_fields.h"
#include "core/planning/design_procedure.h"

namespace mavrisk::planning {

using nlohmann::json;
namespace jf = mavrisk::jsonio;

namespace {

// Four numbers; null entries mean "unbounded" (+/- infinity by `sign`).
Eigen::Vector4d boundVector(const json& v, const std::string& field, double sign) {
    if (!v.is_array() || v.size() != 4)
        throw ValidationError(field, "must be an array of 4 numbers or nulls [x, y, z, psi], got " + jf::describe(v));
    Eigen::Vector4d out;
    for (std::size_t i = 0; i < 4; ++i)
        out[static_cast<Eigen::Index>(i)] =
            v[i].is_null() ? sign * std::numeric_limits<double>::infinity() : jf::toNumber(v[i], jf::index(field, i));
    return out;
}

json boundJson(const Eigen::Vector4d& v) {
    json a = json::array();
    for (int i = 0; i < 4; ++i) a.push_back(std::isfinite(v[i]) ? json(v[i]) : json(nullptr));
    return a;
}

int requireInt(const json& obj, const std::string& key, const std::string& path, int fallback, int lo, int hi) {
    if (!obj.contains(key)) return fallback;
    return static_cast<int>(jf::toInteger(obj.at(key), jf::join(path, key), lo, hi));
}

}  // namespace

MissionBlock missionFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + jf::describe(j));
    jf::rejectUnknownKeys(j, {"generator", "waypoints", "duration", "bounds"}, path);
    MissionBlock block;
    const bool hasGen = j.contains("generator"), hasWp = j.contains("waypoints");
    if (hasGen == hasWp) throw ValidationError(path, "needs exactly one of `generator` and `waypoints`");
    if (hasGen) {
        const std::string gp = jf::join(path, "generator");
        const json& g = j.at("generator");
        if (!g.is_object()) throw ValidationError(gp, "must be an object, got " + jf::describe(g));
        jf::rejectUnknownKeys(g, {"type", "radius", "base_height", "yaw", "waypoints", "spacing"}, gp);
        const std::string type = jf::requireString(g, "type", gp);
        if (type != "viviani")
            throw ValidationError(jf::join(gp, "type"), "must be \"viviani\", got \"" + jf::cutText(type) + "\"");
        VivianiMissionSettings vs;
        vs.curve.radius_m = g.contains("radius") ? jf::requirePositive(g, "radius", gp) : vs.curve.radius_m;
        vs.curve.baseHeight_m = jf::optionalNumber(g, "base_height", gp, vs.curve.baseHeight_m);
        vs.curve.yaw_rad = jf::optionalNumber(g, "yaw", gp, vs.curve.yaw_rad);
        vs.waypointCount = requireInt(g, "waypoints", gp, vs.waypointCount, 2, kMaxWaypoints);
        for (const auto& [key, value] : {std::pair<const char*, double>{"radius", vs.curve.radius_m},
                                         {"base_height", vs.curve.baseHeight_m},
                                         {"yaw", vs.curve.yaw_rad}})
            if (std::abs(value) > kMaxCoordinate_m)
                throw ValidationError(jf::join(gp, key),
                                      "must be within +-10000 (m or rad), got " + jf::describe(g.at(key)));
        if (g.contains("spacing")) {
            const std::string sp = jf::requireString(g, "spacing", gp);
            if (sp != "arc_length" && sp != "parameter")
                throw ValidationError(jf::join(gp, "spacing"),
                                      "must be \"arc_length\" or \"parameter\", got \"" + jf::cutText(sp) + "\"");
            vs.uniformInArcLength = sp == "arc_length";
        }
        if (j.contains("duration")) vs.curve.duration_s = jf::requirePositive(j, "duration", path);
        block.generator = vs;
        block.mission = makeVivianiMission(vs);
    } else {
        const json& wps = jf::requireArray(j, "waypoints", path);
        for (std::size_t i = 0; i < wps.size(); ++i) {
            const std::string wp = jf::index(jf::join(path, "waypoints"), i);
            if (!wps[i].is_object()) throw ValidationError(wp, "must be an object, got " + jf::describe(wps[i]));
            jf::rejectUnknownKeys(wps[i], {"q", "weight", "time"}, wp);
            Waypoint w;
            w.q = jf::toVector(jf::require(wps[i], "q", wp), jf::join(wp, "q"), 4);
            w.weight = jf::optionalNumber(wps[i], "weight", wp, 1.0);
            if (wps[i].contains("time")) w.time_s = jf::requireNumber(wps[i], "time", wp);
            block.mission.waypoints.push_back(w);
        }
        if (j.contains("duration")) block.mission.duration_s = jf::requirePositive(j, "duration", path);
    }
    if (j.contains("bounds")) {
        const std::string bp = jf::join(path, "bounds");
        const json& b = j.at("bounds");
        if (!b.is_object()) throw ValidationError(bp, "must be an object, got " + jf::describe(b));
        jf::rejectUnknownKeys(b, {"q_min", "q_max", "qdot_min", "qdot_max", "qddot_min", "qddot_max"}, bp);
        MissionBounds& mb = block.mission.bounds;
        struct Item {
            const char* key;
            Eigen::Vector4d* v;
            double sign;
        } items[] = {{"q_min", &mb.qMin, -1},      {"q_max", &mb.qMax, 1},          {"qdot_min", &mb.qdotMin, -1},
                     {"qdot_max", &mb.qdotMax, 1}, {"qddot_min", &mb.qddotMin, -1}, {"qddot_max", &mb.qddotMax, 1}};
        for (const Item& it : items)
            if (b.contains(it.key)) *it.v = boundVector(b.at(it.key), jf::join(bp, it.key), it.sign);
    }
    validateMission(block.mission);
    return block;
}

namespace {
// True when the generator reproduces the block's waypoints and time exactly: edited waypoints
// are then written out instead of the generator, so no edit is lost on saving.
bool generatorDescribes(const MissionBlock& block) {
    const Mission generated = makeVivianiMission(*block.generator);
    const Mission& m = block.mission;
    if (generated.waypoints.size() != m.waypoints.size() || generated.duration_s != m.duration_s) return false;
    for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
        const Waypoint &a = generated.waypoints[i], &b = m.waypoints[i];
        if (a.q != b.q || a.weight != b.weight || a.time_s != b.time_s) return false;
    }
    return true;
}
}  // namespace

json missionToJson(const MissionBlock& block) {
    json j = json::object();
    const Mission& m = block.mission;
    if (block.generator && generatorDescribes(block)) {
        const VivianiMissionSettings& vs = *block.generator;
        j["generator"] = {{"type", "viviani"},
                          {"radius", vs.curve.radius_m},
                          {"base_height", vs.curve.baseHeight_m},
                          {"yaw", vs.curve.yaw_rad},
                          {"waypoints", vs.waypointCount},
                          {"spacing", vs.uniformInArcLength ? "arc_length" : "parameter"}};
        j["duration"] = vs.curve.duration_s;
    } else {
        json wps = json::array();
        for (const Waypoint& w : m.waypoints) {
            json o = {{"q", jf::toJsonArray(w.q)}, {"weight", w.weight}};
            if (w.time_s) o["time"] = *w.time_s;
            wps.push_back(o);
        }
        j["waypoints"] = wps;
        if (m.duration_s) j["duration"] = *m.duration_s;
    }
    const MissionBounds& b = m.bounds;
    json bj = json::object();
    auto put = [&](const char* key, const Eigen::Vector4d& v) {
        if (v.allFinite() || (v.array().abs() < std::numeric_limits<double>::infinity()).any()) bj[key] = boundJson(v);
    };
    put("q_min", b.qMin);
    put("q_max", b.qMax);
    put("qdot_min", b.qdotMin);
    put("qdot_max", b.qdotMax);
    put("qddot_min", b.qddotMin);
    put("qddot_max", b.qddotMax);
    if (!bj.empty()) j["bounds"] = bj;
    return j;
}

namespace {

std::vector<Eigen::Vector3d> designWindsFromJson(const json& j, const std::string& path) {
    const std::string wp = jf::join(path, "design_winds");
    if (!j.is_array()) throw ValidationError(wp, "must be a list of [vx, vy, vz] winds [m/s], got " + jf::describe(j));
    if (j.size() > static_cast<std::size_t>(kMaxDesignWinds))
        throw ValidationError(
            wp, "must list at most " + std::to_string(kMaxDesignWinds) + " winds, got " + std::to_string(j.size()));
    std::vector<Eigen::Vector3d> winds;
    for (std::size_t i = 0; i < j.size(); ++i) winds.push_back(jf::toVector3(j[i], jf::index(wp, i)));
    return winds;
}

}  // namespace

PlannerBlock plannerFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + jf::describe(j));
    jf::rejectUnknownKeys(j,
                          {"samples", "knots_per_interval", "rest_at_ends", "snap_weight", "acceleration_weight",
                           "waypoint_tolerance", "yaw_tolerance", "violation_tolerance", "time_search", "modes",
                           "rotor_failure_probability", "minimum_mode_probability", "rsp_star_max_rounds",
                           "wrench_model", "scp", "aerodynamics", "air_density", "design_winds", "require_contingency"},
                          path);
    PlannerBlock b;
    PlannerSettings& s = b.settings;
    s.samples = requireInt(j, "samples", path, s.samples, 5, kMaxSamples);
    s.knotsPerInterval = requireInt(j, "knots_per_interval", path, s.knotsPerInterval, 1, kMaxKnotsPerInterval);
    s.restAtEnds = jf::optionalBool(j, "rest_at_ends", path, s.restAtEnds);
    s.snapWeight = jf::optionalNumber(j, "snap_weight", path, s.snapWeight);
    s.accelerationWeight = jf::optionalNumber(j, "acceleration_weight", path, s.accelerationWeight);
    s.waypointTolerance_m = jf::optionalNumber(j, "waypoint_tolerance", path, s.waypointTolerance_m);
    s.yawTolerance_rad = jf::optionalNumber(j, "yaw_tolerance", path, s.yawTolerance_rad);
    s.violationTolerance = jf::optionalNumber(j, "violation_tolerance", path, s.violationTolerance);
    if (j.contains("wrench_model"))
        s.wrenchModel = parseWrenchModel(jf::requireString(j, "wrench_model", path), jf::join(path, "wrench_model"));
    s.aerodynamics.enabled = jf::optionalBool(j, "aerodynamics", path, s.aerodynamics.enabled);
    s.aerodynamics.airDensity_kgpm3 = jf::optionalNumber(j, "air_density", path, s.aerodynamics.airDensity_kgpm3);
    if (j.contains("design_winds")) s.aerodynamics.designWinds_mps = designWindsFromJson(j.at("design_winds"), path);
    if (j.contains("scp")) {
        const std::string sp = jf::join(path, "scp");
        const json& c = j.at("scp");
        if (!c.is_object()) throw ValidationError(sp, "must be an object, got " + jf::describe(c));
        jf::rejectUnknownKeys(c, {"max_iterations", "trust_radius", "objective_tolerance"}, sp);
        s.scp.maxIterations = requireInt(c, "max_iterations", sp, s.scp.maxIterations, 1, 10000);
        s.scp.trustRadius = jf::optionalNumber(c, "trust_radius", sp, s.scp.trustRadius);
        s.scp.objectiveTolerance = jf::optionalNumber(c, "objective_tolerance", sp, s.scp.objectiveTolerance);
    }
    if (j.contains("time_search")) {
        const std::string tp = jf::join(path, "time_search");
        const json& t = j.at("time_search");
        if (!t.is_object()) throw ValidationError(tp, "must be an object, got " + jf::describe(t));
        jf::rejectUnknownKeys(t, {"method", "min", "max", "tolerance", "step"}, tp);
        TimeSearchSettings& ts = s.timeSearch;
        if (t.contains("method")) {
            const std::string m = jf::requireString(t, "method", tp);
            if (m != "bisection" && m != "grid")
                throw ValidationError(jf::join(tp, "method"),
                                      "must be \"bisection\" or \"grid\", got \"" + jf::cutText(m) + "\"");
            ts.method = m == "grid" ? TimeSearchSettings::Method::Grid : TimeSearchSettings::Method::Bisection;
        }
        ts.min_s = jf::optionalNumber(t, "min", tp, ts.min_s);
        ts.max_s = jf::optionalNumber(t, "max", tp, ts.max_s);
        ts.tolerance_s = jf::optionalNumber(t, "tolerance", tp, ts.tolerance_s);
        ts.step_s = jf::optionalNumber(t, "step", tp, ts.step_s);
    }
    if (j.contains("modes")) {
        const json& m = jf::requireArray(j, "modes", path);
        for (std::size_t i = 0; i < m.size(); ++i) {
            if (!m[i].is_string())
                throw ValidationError(jf::index(jf::join(path, "modes"), i),
                                      "must be a fault spec string like \"M16\"");
            b.modes.push_back(m[i].get<std::string>());
        }
    }
    if (j.contains("rotor_failure_probability")) {
        const Eigen::VectorXd p =
            jf::toVector(j.at("rotor_failure_probability"), jf::join(path, "rotor_failure_probability"));
        for (Eigen::Index i = 0; i < p.size(); ++i) {
            if (p[i] < 0 || p[i] > 1)
                throw ValidationError(
                    jf::index(jf::join(path, "rotor_failure_probability"), static_cast<std::size_t>(i)),
                    "must be in [0, 1]");
            b.rotorFailureProbability.push_back(p[i]);
        }
    }
    b.minimumModeProbability = jf::optionalNumber(j, "minimum_mode_probability", path, 0.0);
    // A probability: above 1 every mode would be dropped (and a design of none compared).
    if (!(b.minimumModeProbability >= 0 && b.minimumModeProbability <= 1))
        throw ValidationError(jf::join(path, "minimum_mode_probability"),
                              "must be a probability in [0, 1], got " + jf::describe(j.at("minimum_mode_probability")));
    if (j.contains("require_contingency"))
        b.requireContingency =
            contingencyRequirementFromJson(j.at("require_contingency"), jf::join(path, "require_contingency"));
    b.rspStarMaxRounds = requireInt(j, "rsp_star_max_rounds", path, b.rspStarMaxRounds, 1, 1000);
    if (b.rspStarMaxRounds < 1) throw ValidationError(jf::join(path, "rsp_star_max_rounds"), "must be at least 1");
    validatePlannerSettings(s);
    return b;
}

std::vector<FaultCase> plannerModes(const PlannerBlock& b, int rotorCount, const std::string& path) {
    if (!b.rotorFailureProbability.empty() && static_cast<int>(b.rotorFailureProbability.size()) != rotorCount)
        throw ValidationError(jf::join(path, "rotor_failure_probability"),
                              "needs one entry per rotor (" + std::to_string(rotorCount) + "), got " +
                                  std::to_string(b.rotorFailureProbability.size()));
    std::vector<FaultCase> out;
    for (std::size_t i = 0; i < b.modes.size(); ++i) {
        try {
            out.push_back(parseFaultSpec(b.modes[i], rotorCount));
        } catch (const ValidationError& e) {
            throw ValidationError(jf::index(jf::join(path, "modes"), i), e.what());
        }
    }
    return out;
}

json plannerToJson(const PlannerBlock& b) {
    const PlannerSettings& s = b.settings;
    const TimeSearchSettings& ts = s.timeSearch;
    json j = {{"samples", s.samples},
              {"knots_per_interval", s.knotsPerInterval},
              {"rest_at_ends", s.restAtEnds},
              {"snap_weight", s.snapWeight},
              {"acceleration_weight", s.accelerationWeight},
              {"waypoint_tolerance", s.waypointTolerance_m},
              {"yaw_tolerance", s.yawTolerance_rad},
              {"violation_tolerance", s.violationTolerance},
              {"time_search",
               {{"method", ts.method == TimeSearchSettings::Method::Grid ? "grid" : "bisection"},
                {"min", ts.min_s},
                {"max", ts.max_s},
                {"tolerance", ts.tolerance_s},
                {"step", ts.step_s}}},
              {"rsp_star_max_rounds", b.rspStarMaxRounds},
              {"wrench_model", wrenchModelName(s.wrenchModel)},
              {"scp",
               {{"max_iterations", s.scp.maxIterations},
                {"trust_radius", s.scp.trustRadius},
                {"objective_tolerance", s.scp.objectiveTolerance}}}};
    // Written only when on, so that a project planned in the vacuum is saved as before.
    if (s.aerodynamics.enabled) {
        j["aerodynamics"] = true;
        j.update(plannerAerodynamicsToJson(s.aerodynamics));
    }
    if (!b.modes.empty()) j["modes"] = b.modes;
    if (!b.rotorFailureProbability.empty()) j["rotor_failure_probability"] = b.rotorFailureProbability;
    if (b.minimumModeProbability > 0) j["minimum_mode_probability"] = b.minimumModeProbability;
    if (b.requireContingency) j["require_contingency"] = contingencyRequirementToJson(*b.requireContingency);
    return j;
}

void validateContingencyRequirementBlock(const ContingencyRequirementBlock& b, const std::string& path) {
    ContingencyRequirement r;
    r.tree.step_s = b.step_s;
    r.tree.detectionDelay_s = b.detectionDelay_s.value_or(0);
    r.tree.branch = b.branch;
    r.tolerance_s = b.tolerance_s;
    validateContingencyRequirement(r, path);
    if (b.detectionDelay_s && !(*b.detectionDelay_s >= 0))
        throw ValidationError(jf::join(path, "detection_delay"), "must be non-negative");
}

ContingencyRequirementBlock contingencyRequirementFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + jf::describe(j));
    jf::rejectUnknownKeys(j,
                          {"enabled", "step", "detection", "detection_delay", "tolerance", "branches",
                           "stop_max_duration", "continue_pace", "stop_stretch"},
                          path);
    ContingencyRequirementBlock b;
    b.enabled = jf::optionalBool(j, "enabled", path, b.enabled);
    b.step_s = jf::optionalNumber(j, "step", path, b.step_s);
    if (j.contains("detection")) b.detection = jf::requireString(j, "detection", path);
    if (j.contains("detection_delay") && !j.at("detection_delay").is_null())
        b.detectionDelay_s = jf::requireNumber(j, "detection_delay", path);
    b.tolerance_s = jf::optionalNumber(j, "tolerance", path, b.tolerance_s);
    if (j.contains("branches"))
        parseBranchKinds(jf::requireString(j, "branches", path), jf::join(path, "branches"), b.branch);
    b.branch.stopMaxDuration_s = jf::optionalNumber(j, "stop_max_duration", path, b.branch.stopMaxDuration_s);
    b.branch.stopStretch = jf::optionalNumber(j, "stop_stretch", path, b.branch.stopStretch);
    if (j.contains("continue_pace"))
        b.branch.continuePace =
            continuePaceFromName(jf::requireString(j, "continue_pace", path), jf::join(path, "continue_pace"));
    validateContingencyRequirementBlock(b, path);
    return b;
}

json contingencyRequirementToJson(const ContingencyRequirementBlock& b) {
    json j = {{"enabled", b.enabled},
              {"step", b.step_s},
              {"tolerance", b.tolerance_s},
              {"branches", branchKindsSpec(b.branch)},
              {"stop_max_duration", b.branch.stopMaxDuration_s}};
    if (b.branch.continuePace != ContinuePace::Minimum) j["continue_pace"] = continuePaceName(b.branch.continuePace);
    if (b.branch.stopStretch != 1) j["stop_stretch"] = b.branch.stopStretch;
    if (!b.detection.empty()) j["detection"] = b.detection;
    if (b.detectionDelay_s) j["detection_delay"] = *b.detectionDelay_s;
    return j;
}

json plannerAerodynamicsToJson(const PlannerAerodynamics& air) {
    json winds = json::array();
    for (const Eigen::Vector3d& w : air.designWinds_mps) winds.push_back({w[0], w[1], w[2]});
    return {{"air_density", air.airDensity_kgpm3}, {"design_winds", winds}};
}

PlannerAerodynamics plannerAerodynamicsFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + jf::describe(j));
    jf::rejectUnknownKeys(j, {"air_density", "design_winds"}, path);
    PlannerAerodynamics air;
    air.enabled = true;
    air.airDensity_kgpm3 = jf::optionalNumber(j, "air_density", path, air.airDensity_kgpm3);
    if (j.contains("design_winds")) air.designWinds_mps = designWindsFromJson(j.at("design_winds"), path);
    validatePlannerAerodynamics(air, path);
    return air;
}

}  // namespace mavrisk::planning
