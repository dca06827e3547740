#pragma once
// Campaign results as JSON ("format": "mavrisk-campaign") and CSV, and the merge of shards.
//
// A result file holds `inputs` (everything the flights depend on: the project's name and digest,
// planners, modes, sampling, seed, detection, threshold, the simulation settings), `total_flights`,
// `shard` (parts only: {"index", "count"}), `plans` (aggregates) and `flights`. The text depends only
// on the result, so merging every shard of a campaign gives the file of the one-process run, byte
// for byte.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/project/campaign_result.h"
#include "core/project/project.h"

namespace mavrisk::campaign {

// What the flights of `result` depend on (compared by the merge).
nlohmann::json campaignInputsJson(const Project& project, bool designStored, const CampaignResult& result);

// The whole file; `inputs` as given by campaignInputsJson.
nlohmann::json campaignToJson(const CampaignResult& result, const nlohmann::json& inputs);
std::string campaignJsonText(const CampaignResult& result, const nlohmann::json& inputs);  // dump(2) + "\n"
// One row per flight with a header row (units in brackets).
std::string campaignCsv(const CampaignResult& result);

// One part read back.
struct CampaignPart {
    std::string source;  // file name, for messages
    nlohmann::json inputs;
    CampaignResult result;  // settings.shardIndex / shardCount from `shard` (0/1 when absent)
    bool isShard = false;   // the file has a `shard` block
};
// Throws ValidationError naming the source and the field ("a.json: flights[3].outcome: ...").
CampaignPart campaignPartFromJson(const nlohmann::json& j, const std::string& source);

// Merges parts that together hold every shard of one campaign exactly once. Refuses (with a
// ValidationError naming the field or shard) parts of different inputs, different shard counts,
// missing or duplicated shards. The result is a whole campaign (shard 0/1) with its aggregates.
struct MergedCampaign {
    nlohmann::json inputs;
    CampaignResult result;
};
MergedCampaign mergeCampaignParts(const std::vector<CampaignPart>& parts);

// The Campaign dock's wind dimensions (the project's "campaign": {"wind": ...} block): both forms
// in one object, {"speeds", "directions" (grid), "speed_range", "direction_range", "speed_bins"
// (Monte Carlo), "turbulence"}; each form validated as validateWindSweep says, the fields under
// `path` ("campaign.wind.speeds[1]: ...").
nlohmann::json windSettingsToJson(const WindSweep& wind);
WindSweep windSettingsFromJson(const nlohmann::json& j, const std::string& path);
void validateWindSettings(const WindSweep& wind, const std::string& path);

// --- A campaign stored in a project ("results": {"campaign": ...}) ---
// {"computed_from": what of the project the flights depend on, "result": the campaign file's JSON
// (campaignToJson of a whole campaign)}. The stored campaign is stale once computed_from differs
// from the project's (an edit of the airframe, mission, planner or simulation block, or another
// stored design).
struct StoredCampaign {
    nlohmann::json computedFrom;  // campaignProjectInputsJson of the project it was flown on
    nlohmann::json inputs;        // the file's `inputs` (campaignInputsJson)
    CampaignResult result;        // whole (shard 0/1), aggregates summarised; settings.seed from inputs
};
// {"airframe", "mission", "planner" (designInputsJson), "simulation": the block or null, "design":
// digest64 of the stored design's JSON or null}.
nlohmann::json campaignProjectInputsJson(const Project& project);
// A whole campaign flown on `project` (with its stored design) ready for Project::campaign.
StoredCampaign makeStoredCampaign(const Project& project, CampaignResult result);
nlohmann::json storedCampaignToJson(const StoredCampaign& stored);
// Throws ValidationError naming the field ("results.campaign.result.flights[3].outcome: ..."):
// unknown keys, a shard instead of a whole campaign, modes with rotors the airframe lacks.
StoredCampaign storedCampaignFromJson(const nlohmann::json& j, int rotorCount, const std::string& path);
// True when the project holds a campaign computed from its current airframe, mission, planner,
// simulation block and stored design.
bool campaignIsCurrent(const Project& project);

// The first path where two JSON values differ ("inputs.seed", "inputs.modes[2].faults[0].rotor"); empty when equal.
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path);

// 64-bit FNV-1a of a text, as 16 hex digits (the project digest in `inputs`).
std::string digest64(const std::string& text);

}  // namespace mavrisk::campaign
