#pragma once
// Layout-search results as JSON and CSV (fields documented in docs/cli.md), shared by
// `mavrisk search` and the studio.
#include <nlohmann/json.hpp>
#include <string>

#include "core/search/layout_search.h"

namespace mavrisk::search {

// {format, version, settings, objectives, symmetry, front_size, candidates[] in rank order}
nlohmann::json searchResultToJson(const SearchResult& result);
// One row per candidate in rank order; header names carry units.
std::string searchResultToCsv(const SearchResult& result);

}  // namespace mavrisk::search
