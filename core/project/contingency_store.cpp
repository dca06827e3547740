// Contingency trees in the project file (contingency_store.h).
#include "core/project/contingency_store.h"

#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/project/project.h"

namespace mavrisk {

using nlohmann::json;
using namespace mavrisk::jsonio;

const planning::ContingencyTree* StoredContingency::treeOf(const std::string& planner) const {
    for (const planning::ContingencyTree& t : trees)
        if (t.planner == planner) return &t;
    return nullptr;
}

json storedContingencyToJson(const StoredContingency& s) {
    json trees = json::array();
    for (std::size_t i = 0; i < s.trees.size(); ++i) {
        json t = planning::contingencyTreeToJson(s.trees[i], true, false);
        if (i < s.delaySources.size()) t["detection_delay_source"] = s.delaySources[i];
        trees.push_back(std::move(t));
    }
    return {{"inputs", s.inputs}, {"created", s.createdAt}, {"trees", trees}};
}

StoredContingency storedContingencyFromJson(const json& j, int rotorCount, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    rejectUnknownKeys(j, {"inputs", "created", "trees"}, path);
    StoredContingency s;
    s.inputs = require(j, "inputs", path);
    if (!s.inputs.is_object()) throw ValidationError(join(path, "inputs"), "must be an object");
    s.createdAt = j.contains("created") ? requireString(j, "created", path) : std::string();
    const json& trees = requireArray(j, "trees", path);
    for (std::size_t i = 0; i < trees.size(); ++i) {
        const std::string tp = index(join(path, "trees"), i);
        s.trees.push_back(planning::contingencyTreeFromJson(trees[i], rotorCount, tp));
        for (const planning::ContingencyCell& c : s.trees.back().cells)
            if (c.branch.exists() && !c.branch.plan.trajectory)
                throw ValidationError(tp, "a stored tree must hold every branch's trajectory (plan)");
        s.delaySources.push_back(trees[i].contains("detection_delay_source")
                                     ? requireString(trees[i], "detection_delay_source", tp)
                                     : std::string());
    }
    return s;
}

json contingencyInputsJson(const Project& p) {
    return {{"design", designInputsJson(p)}, {"design_created", p.design ? json(p.design->createdAt) : json(nullptr)}};
}

bool contingencyIsCurrent(const Project& p) {
    return p.contingency && designIsCurrent(p) && p.contingency->inputs == contingencyInputsJson(p);
}

}  // namespace mavrisk
