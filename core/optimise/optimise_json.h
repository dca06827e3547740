#pragma once
// Geometry-optimisation results as JSON (fields documented in docs/cli.md), shared by
// `mavrisk optimize` and the studio.
#include <nlohmann/json.hpp>

#include "core/optimise/geometry_optimiser.h"

namespace mavrisk::optimise {

// {format, version, settings, method, variables, starts, best_start, feasible, infeasibility,
//  evaluations, start_layout, optimum, comparison}
nlohmann::json optimiseResultToJson(const OptimiseResult& result);
// One layout's exact analysis: rotors, classes and margins of every case, the constraints.
nlohmann::json exactAnalysisToJson(const ExactAnalysis& analysis);

}  // namespace mavrisk::optimise
