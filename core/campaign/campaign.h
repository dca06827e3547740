#pragma once
// Fault campaigns: many closed-loop flights of a project's plans with rotor faults injected at
// many moments, counted per plan and mode with Wilson 95 % intervals, and the readiness
// prediction ("margin >= 0") checked against what was flown.
//
// Flights are enumerated in a fixed order (plan, then wind condition, mode and time for a grid, or
// sample for Monte Carlo); flight k's fault event and noise seed depend only on the settings and k, so the
// result is the same for any thread count and a shard (the flights with k % N == i) is a
// deterministic part of the whole. Qt-free; cancellable with progress (core/base/progress.h).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/planning/design_store.h"
#include "core/project/campaign_result.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"

namespace mavrisk::campaign {

// Throws ValidationError naming the field when a campaign with these settings cannot fly on the
// project: no mission block ("mission"), or settings out of range (validateCampaignSettings).
// Cheap: callers check before the design procedure runs.
void checkInputs(const Project& project, const CampaignSettings& settings);

// Flights as they finish, for outputs that grow with the run (streamed files) and runs that go on
// from what a killed one wrote.
struct CampaignStream {
    // Called once the plans, modes and flight count are resolved, before any flight flies (the
    // result has no flights then); returns the flights of this shard flown before (a resumed run),
    // which must be its first ones in order: they are counted and not flown again.
    std::function<std::vector<FlightOutcome>(const CampaignResult& resolved)> onStart;
    // Called for every flight flown now, in index order, one at a time (from a pool thread), after
    // it was counted in the result's aggregates.
    std::function<void(const CampaignResult& result, const FlightOutcome& flight)> onFlight;
    // False: the result's flights stay empty and only the aggregates grow, so memory does not grow
    // with the flights (the flights go to onFlight only).
    bool keepFlights = true;
};

// Flies the campaign on the project's airframe and the plans of `design` (usually the project's
// stored design, or runProjectDesign's). CancelledError when `progress` asks.
CampaignResult runCampaign(const Project& project, const planning::StoredDesign& design,
                           const CampaignSettings& settings, ProgressSink* progress = nullptr,
                           CampaignStream* stream = nullptr);

// --- One case, as runCampaign flies and judges it (the studio flies a clicked cell with these) ---
// The settings every flight of a campaign starts from: planFlightSettings(project) with the
// detection of `settings`.
sim::SimulationSettings campaignBaseSettings(const Project& project, const CampaignSettings& settings);
// The flight of one case: `plan` (planFlight(project, run, {}, campaignBaseSettings(...))) with the
// case's fault events (the mode's rotors at `capacities`, all at `faultTime_s`), noise seed and, in
// a wind sweep, its wind (withFlightWind).
PlanFlight campaignCaseFlight(const PlanFlight& plan, const FaultCase& mode, const std::vector<double>& capacities,
                              double faultTime_s, std::uint64_t noiseSeed,
                              const std::optional<FlightWind>& wind = std::nullopt);
// The flight of result.flights[k] on the project (its stored design's plan); ValidationError when
// the plan is not in the design.
PlanFlight campaignCaseFlight(const Project& project, const planning::StoredDesign& design,
                              const CampaignResult& result, const FlightOutcome& flight);
// Fills the outcome, crash reason and time, errors after o.faultTime_s and theta settling of `o`
// from a flown result (threshold: CampaignSettings::degradedThreshold_m).
void judgeFlight(const sim::SimulationResult& flown, double degradedThreshold_m, FlightOutcome& o);
// Readiness margins of `plan` at its samples for each of `modes` (at their own capacities), as
// [sample][mode]: the signed distance of the planned wrench to the mode's admissible set.
std::vector<std::vector<double>> planMargins(const Airframe& airframe, const planning::Plan& plan,
                                             const std::vector<FaultCase>& modes);

}  // namespace mavrisk::campaign
