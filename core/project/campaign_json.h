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

// The whole file; `inputs` as given by campaignInputsJson. Without flights: the aggregates only
// (the key "flights" left out; such a file is a summary and cannot be merged).
nlohmann::json campaignToJson(const CampaignResult& result, const nlohmann::json& inputs, bool withFlights = true);
std::string campaignJsonText(const CampaignResult& result, const nlohmann::json& inputs,
                             bool withFlights = true);  // dump(2) + "\n"
// One flight as the file's flights[] entry.
nlohmann::json flightJson(const CampaignResult& result, const FlightOutcome& flight);
// One row per flight with a header row (units in brackets); the header and a row alone for files
// written as the flights finish.
std::string campaignCsv(const CampaignResult& result);
std::string campaignCsvHeader(const CampaignResult& result);
std::string campaignCsvRow(const CampaignResult& result, const FlightOutcome& flight);

// One part read back.
struct CampaignPart {
    std::string source;  // file name, for messages
    nlohmann::json inputs;
    CampaignResult result;  // settings.shardIndex / shardCount from `shard` (0/1 when absent)
    bool isShard = false;   // the file has a `shard` block
};
// Throws ValidationError naming the source and the field ("a.json: flights[3].outcome: ...").
CampaignPart campaignPartFromJson(const nlohmann::json& j, const std::string& source);

// Streamed flights, JSON lines ("format": "mavrisk-campaign-flights"): a header line with the
// part's `format`, `version`, `inputs`, `total_flights`, `plans` (`planner`, `duration`) and, for a
// shard, `shard`; then one line per flight (flightJson), in index order. Each line is one compact
// JSON value ended by a newline.
std::string campaignFlightsHeaderLine(const CampaignResult& resolved, const nlohmann::json& inputs);
std::string campaignFlightLine(const CampaignResult& result, const FlightOutcome& flight);
// Reads such a file back as a part (its flights, not necessarily all of the shard's). A last line
// without its newline (a writer killed in the middle of it) is left out: completeBytes is where the
// complete lines end. Throws ValidationError naming the source and the line or field.
struct StreamedCampaignPart {
    CampaignPart part;
    std::size_t completeBytes = 0;
};

StreamedCampaignPart campaignPartFromJsonLines(const std::string& text, const std::string& source);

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
