#pragma once
// The project file's `mission` and `planner` blocks (docs/project-format.md),
// read key by key with errors naming the field.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/planning/contingency.h"
#include "core/planning/mission.h"
#include "core/planning/planner.h"

namespace mavrisk::planning {

struct MissionBlock {
    Mission mission;                                  // the waypoints in use (generated or given)
    std::optional<VivianiMissionSettings> generator;  // set: `mission` was generated from it
    bool operator==(const MissionBlock&) const = default;
};

// The planner block's `require_contingency`: the design procedure's ContingencyRequirement as a file
// keeps it. The detector is its spec text ("rls", "ideal", "delay:0.5"), read by the project layer,
// which knows the detectors.
struct ContingencyRequirementBlock {
    bool enabled = false;
    double step_s = 0.25;                    // fault-time grid
    std::string detection;                   // empty: the plan flights' detector
    std::optional<double> detectionDelay_s;  // given; none: the detector's expected delay
    double tolerance_s = 0;                  // 0: the time search's
    BranchSettings branch;                   // branches tried, longest stop
    bool operator==(const ContingencyRequirementBlock&) const = default;
};

struct PlannerBlock {
    PlannerSettings settings;
    std::vector<std::string> modes;               // fault specs ("M1", "1,6"); empty: the CLI's choice
    std::vector<double> rotorFailureProbability;  // optional, one per rotor
    double minimumModeProbability = 0;
    int rspStarMaxRounds = 10;
    std::optional<ContingencyRequirementBlock> requireContingency;  // written only when set
    bool operator==(const PlannerBlock&) const = default;
};

MissionBlock missionFromJson(const nlohmann::json& j, const std::string& path = "mission");
nlohmann::json missionToJson(const MissionBlock& block);
PlannerBlock plannerFromJson(const nlohmann::json& j, const std::string& path = "planner");
// The block's modes as fault cases for an airframe; checks specs and the probability count against
// its rotors (ValidationError "planner.modes[1]: ...").
std::vector<FaultCase> plannerModes(const PlannerBlock& block, int rotorCount, const std::string& path = "planner");
nlohmann::json plannerToJson(const PlannerBlock& block);
// `require_contingency` alone (the detector's spec is checked by the project layer); errors naming
// the field under `path` ("planner.require_contingency.step").
ContingencyRequirementBlock contingencyRequirementFromJson(const nlohmann::json& j, const std::string& path);
nlohmann::json contingencyRequirementToJson(const ContingencyRequirementBlock& block);
// Ranges of the block (step, delay, tolerance, branches): ValidationError naming the field under `path`.
void validateContingencyRequirementBlock(const ContingencyRequirementBlock& block, const std::string& path);
// The air of a result's exact wrench: {"air_density": rho, "design_wind": [vx, vy, vz]} (written
// only when on); the reader turns it on.
nlohmann::json plannerAerodynamicsToJson(const PlannerAerodynamics& air);
PlannerAerodynamics plannerAerodynamicsFromJson(const nlohmann::json& j, const std::string& path);

}  // namespace mavrisk::planning
