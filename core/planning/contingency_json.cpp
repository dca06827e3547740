// Contingency trees as JSON (contingency.h; fields in docs/file-format.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/planning/contingency.h"
#include "core/planning/design_store.h"

namespace mavrisk::planning {

using nlohmann::json;
using namespace mavrisk::jsonio;

namespace {

json vec4(const Eigen::Vector4d& v) { return json::array({v[0], v[1], v[2], v[3]}); }

// +inf (no samples) is not JSON: written as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json branchSamples(const Plan& p) {
    json t = json::array(), q = json::array(), w = json::array();
    for (const PlanSample& s : p.samples) {
        t.push_back(s.t);
        q.push_back(vec4(s.flat.q));
        w.push_back(vec4(s.exactWrench));
    }
    return {{"t", t}, {"q", q}, {"wrench", w}};
}

}  // namespace

json contingencyTreeToJson(const ContingencyTree& tree, bool withBranches, bool withSamples) {
    json modes = json::array();
    for (std::size_t i = 0; i < tree.modes.size(); ++i) {
        json faults = json::array();
        if (i < tree.faults.size())
            for (const RotorFault& f : tree.faults[i].faults)
                faults.push_back({{"rotor", f.rotor + 1}, {"capacity", f.capacity}});
        modes.push_back({{"name", tree.modes[i]}, {"faults", faults}});
    }
    json cells = json::array();
    for (const ContingencyCell& c : tree.cells) {
        const Branch& b = c.branch;
        json cj = {{"mode", tree.modes.at(static_cast<std::size_t>(c.mode))},
                   {"fault_time", c.faultTime_s},
                   {"detection_time", c.detectionTime_s},
                   {"branch", branchKindName(b.kind)},
                   {"duration", b.duration_s},
                   {"min_margin", b.exists() ? number(b.minMargin) : json(nullptr)},
                   {"reason", b.reason},
                   {"trials", b.trials},
                   {"solve_time", b.solveTime_s}};
        if (b.exists()) {
            cj["end"] = vec4(b.end);
            if (withBranches) cj["plan"] = storedPlanToJson(b.plan, true);
            if (withSamples) cj["samples"] = branchSamples(b.plan);
        }
        cells.push_back(std::move(cj));
    }
    const ContingencySettings& s = tree.settings;
    return {{"planner", tree.planner},
            {"plan_duration", tree.planDuration_s},
            {"step", s.step_s},
            {"detection", s.detection},
            {"detection_delay", s.detectionDelay_s},
            {"branches", branchKindsSpec(s.branch)},
            {"stop_max_duration", s.branch.stopMaxDuration_s},
            {"continue_max_stretch", s.branch.continueMaxStretch},
            {"continue_pace", continuePaceName(s.branch.continuePace)},
            {"stop_stretch", s.branch.stopStretch},
            {"time_tolerance", s.branch.timeTolerance_s},
            {"samples_per_second", s.branch.samplesPerSecond},
            {"max_scp_iterations", s.branch.maxScpIterations},
            {"modes", modes},
            {"contingency_ready", tree.ready()},
            {"counts",
             {{"cells", tree.cells.size()},
              {"continue", tree.count(BranchKind::Continue)},
              {"stop", tree.count(BranchKind::Stop)},
              {"none", tree.count(BranchKind::None)}}},
            {"wall_time", tree.wallTime_s},
            {"cells", cells}};
}

ContingencyTree contingencyTreeFromJson(const json& j, int rotorCount, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    ContingencyTree t;
    t.planner = requireString(j, "planner", path);
    t.planDuration_s = requireNumber(j, "plan_duration", path);
    requireMissionTime(t.planDuration_s, join(path, "plan_duration"));
    ContingencySettings& s = t.settings;
    s.step_s = requireNumber(j, "step", path);
    s.detection = requireString(j, "detection", path);
    s.detectionDelay_s = requireNumber(j, "detection_delay", path);
    parseBranchKinds(requireString(j, "branches", path), join(path, "branches"), s.branch);
    s.branch.stopMaxDuration_s = requireNumber(j, "stop_max_duration", path);
    s.branch.continueMaxStretch = requireNumber(j, "continue_max_stretch", path);
    s.branch.stopStretch = optionalNumber(j, "stop_stretch", path, 1.0);
    if (j.contains("continue_pace"))
        s.branch.continuePace =
            continuePaceFromName(requireString(j, "continue_pace", path), join(path, "continue_pace"));
    s.branch.timeTolerance_s = requireNumber(j, "time_tolerance", path);
    s.branch.samplesPerSecond = requireNumber(j, "samples_per_second", path);
    s.branch.maxScpIterations =
        static_cast<int>(toInteger(require(j, "max_scp_iterations", path), join(path, "max_scp_iterations"), 1, 1000));
    validateContingencySettings(s, path);
    t.wallTime_s = optionalNumber(j, "wall_time", path, 0);

    const json& modes = requireArray(j, "modes", path);
    for (std::size_t i = 0; i < modes.size(); ++i) {
        const std::string mp = index(join(path, "modes"), i);
        t.modes.push_back(requireString(modes[i], "name", mp));
        FaultCase f;
        const json& faults = requireArray(modes[i], "faults", mp);
        for (std::size_t k = 0; k < faults.size(); ++k) {
            const std::string fp = index(join(mp, "faults"), k);
            RotorFault rf;
            rf.rotor =
                static_cast<int>(toInteger(require(faults[k], "rotor", fp), join(fp, "rotor"), 1, rotorCount)) - 1;
            rf.capacity = requireNumber(faults[k], "capacity", fp);
            if (!(rf.capacity >= 0 && rf.capacity < 1))
                throw ValidationError(join(fp, "capacity"),
                                      "must be in [0, 1), got " + describe(faults[k]["capacity"]));
            f.faults.push_back(rf);
        }
        t.faults.push_back(f);
    }
    const json& cells = requireArray(j, "cells", path);
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string cp = index(join(path, "cells"), i);
        const json& cj = cells[i];
        ContingencyCell c;
        const std::string mode = requireString(cj, "mode", cp);
        const auto it = std::find(t.modes.begin(), t.modes.end(), mode);
        if (it == t.modes.end()) throw ValidationError(join(cp, "mode"), "names no mode of the tree: \"" + mode + "\"");
        c.mode = static_cast<int>(it - t.modes.begin());
        c.faultTime_s = requireNumber(cj, "fault_time", cp);
        c.detectionTime_s = requireNumber(cj, "detection_time", cp);
        if (!(c.faultTime_s >= 0) || !(c.detectionTime_s >= c.faultTime_s) ||
            c.detectionTime_s > t.planDuration_s + 1e-9)
            throw ValidationError(join(cp, "detection_time"),
                                  "must lie between the fault time and the plan's duration");
        Branch& b = c.branch;
        b.kind = branchKindFromName(requireString(cj, "branch", cp), join(cp, "branch"));
        b.startTime_s = c.detectionTime_s;
        b.duration_s = requireNumber(cj, "duration", cp);
        b.reason = requireString(cj, "reason", cp);
        b.trials = static_cast<int>(toInteger(require(cj, "trials", cp), join(cp, "trials"), 0, 1000000));
        b.solveTime_s = optionalNumber(cj, "solve_time", cp, 0);
        if (b.exists()) {
            const json& mm = require(cj, "min_margin", cp);
            b.minMargin = mm.is_null() ? std::numeric_limits<double>::infinity() : toNumber(mm, join(cp, "min_margin"));
            b.end = toVector(require(cj, "end", cp), join(cp, "end"), 4);
            if (cj.contains("plan")) {
                b.plan = storedPlanFromJson(cj.at("plan"), join(cp, "plan"));
                if (!b.plan.trajectory) throw ValidationError(join(cp, "plan"), "must hold the branch's trajectory");
                if (std::abs(b.plan.duration_s - b.duration_s) > 1e-9 * (1 + b.duration_s))
                    throw ValidationError(join(cp, "duration"), "must equal the branch plan's duration");
                b.qpIterations = b.plan.iterations;
            }
        }
        t.cells.push_back(std::move(c));
    }
    return t;
}

}  // namespace mavrisk::planning
