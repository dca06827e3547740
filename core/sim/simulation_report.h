#pragma once
// Exports of a simulation result: the time series as CSV (header row with units) and the settings
// and metrics as JSON. Text only; callers write it (writeFileAtomically) or show it.
#include <nlohmann/json.hpp>
#include <string>

#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"

namespace mavrisk::sim {

std::string simulationCsv(const SimulationResult& result);
// {"settings": <simulation block as used>, "metrics": {...}, "crash": {...}}
nlohmann::json simulationSummaryJson(const SimulationResult& result, const ReferenceSpec& reference);

}  // namespace mavrisk::sim
