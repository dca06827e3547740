#pragma once
// JSON, CSV and text tables of a design-procedure result (the CLI's `plan` output; fields in the
// README under "mavrisk plan").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/design_procedure.h"

namespace mavrisk::planning {

struct ReportOptions {
    int plannerSelection = 0;  // bit 1 RIP, 2 RCP, 4 RSP, 8 RSP*; 0: all
    bool includeSamples = true;
};
bool plannerSelected(const std::string& name, int selection);

nlohmann::json designResultToJson(const DesignResult& r, const ReportOptions& options = {});
// One row per (planner, sample) at the comparison time: trajectory, wrench, readiness per mode.
std::string designResultToCsv(const DesignResult& r, const ReportOptions& options = {});
// Tables like the paper's 8-13 plus the step log.
std::string designResultToText(const DesignResult& r, const ReportOptions& options = {});

}  // namespace mavrisk::planning
