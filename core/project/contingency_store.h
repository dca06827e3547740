#pragma once
// Contingency trees kept in the project file (its "results.contingency" block), with what they were
// planned from: stale when the project's design inputs or its stored design change.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/contingency.h"

namespace mavrisk {

struct Project;

struct StoredContingency {
    std::vector<planning::ContingencyTree> trees;  // with their branches' trajectories
    std::vector<std::string> delaySources;         // per tree: where its detection delay came from
    // {"design": the project's design inputs, "design_created": the stored design's stamp} when planned.
    nlohmann::json inputs;
    std::string createdAt;  // ISO 8601 UTC, informative
    const planning::ContingencyTree* treeOf(const std::string& planner) const;
};

nlohmann::json storedContingencyToJson(const StoredContingency& stored);
// Validated key by key: errors name the field ("results.contingency.trees[0].cells[3].branch").
StoredContingency storedContingencyFromJson(const nlohmann::json& j, int rotorCount,
                                            const std::string& path = "results.contingency");

// What stored trees of `project` depend on, and whether its stored trees were planned from them.
nlohmann::json contingencyInputsJson(const Project& project);
bool contingencyIsCurrent(const Project& project);

}  // namespace mavrisk
