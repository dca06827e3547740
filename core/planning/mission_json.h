#pragma once
// The project file's `mission` and `planner` blocks (docs/project-format.md),
// read key by key with errors naming the field.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/planning/mission.h"
#include "core/planning/planner.h"

namespace mavrisk::planning {

struct MissionBlock {
    Mission mission;                                  // the waypoints in use (generated or given)
    std::optional<VivianiMissionSettings> generator;  // set: `mission` was generated from it
    bool operator==(const MissionBlock&) const = default;
};

struct PlannerBlock {
    PlannerSettings settings;
    std::vector<std::string> modes;               // fault specs ("M1", "1,6"); empty: the CLI's choice
    std::vector<double> rotorFailureProbability;  // optional, one per rotor
    double minimumModeProbability = 0;
    int rspStarMaxRounds = 10;
    bool operator==(const PlannerBlock&) const = default;
};

MissionBlock missionFromJson(const nlohmann::json& j, const std::string& path = "mission");
nlohmann::json missionToJson(const MissionBlock& block);
PlannerBlock plannerFromJson(const nlohmann::json& j, const std::string& path = "planner");
// The block's modes as fault cases for an airframe; checks specs and the probability count against
// its rotors (ValidationError "planner.modes[1]: ...").
std::vector<FaultCase> plannerModes(const PlannerBlock& block, int rotorCount, const std::string& path = "planner");
nlohmann::json plannerToJson(const PlannerBlock& block);
// The air of a result's exact wrench: {"air_density": rho, "design_wind": [vx, vy, vz]} (written
// only when on); the reader turns it on.
nlohmann::json plannerAerodynamicsToJson(const PlannerAerodynamics& air);
PlannerAerodynamics plannerAerodynamicsFromJson(const nlohmann::json& j, const std::string& path);

}  // namespace mavrisk::planning
