#pragma once
// Project files: versioned JSON ("format": "mavrisk-project", "version": 1), validated key by key.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/analysis/airframe.h"
#include "core/analysis/wrench6d.h"
#include "core/base/output_files.h"
#include "core/base/progress.h"
#include "core/planning/design_store.h"
#include "core/planning/mission_json.h"
#include "core/project/campaign_result.h"
#include "core/sim/simulation_json.h"

namespace mavrisk {

namespace campaign {
struct StoredCampaign;  // core/project/campaign_json.h
}
struct StoredContingency;  // core/project/contingency_store.h

constexpr int kProjectFormatVersion = 1;

// The "analysis" block: settings of the hover analysis (the 4-D or 6-D wrench model).
struct AnalysisBlock {
    WrenchModel wrench = WrenchModel::Planar4D;  // "wrench": "4d" (the paper's, default) or "6d"
    bool operator==(const AnalysisBlock&) const = default;
};

struct Project {
    std::string name;
    Airframe airframe;
    std::optional<sim::SimulationSetup> simulation;  // the "simulation" block (docs/project-format.md)
    std::optional<planning::MissionBlock> mission;   // the "mission" block (docs/project-format.md)
    std::optional<planning::PlannerBlock> planner;   // the "planner" block (docs/project-format.md)
    std::optional<AnalysisBlock> analysis;           // the "analysis" block (docs/project-format.md)
    // The Campaign dock's wind dimensions ("campaign": {"wind": ...}); none: campaigns in the
    // simulation block's air.
    std::optional<campaign::WindSweep> campaignWind;
    // The last planner comparison ("results": {"design": ...}); shared because undo snapshots copy
    // projects and the result is immutable once made.
    std::shared_ptr<const planning::StoredDesign> design;
    // The last fault campaign ("results": {"campaign": ...}, core/project/campaign_json.h), with
    // the inputs it was flown from (campaignIsCurrent there); shared and immutable like `design`.
    std::shared_ptr<const campaign::StoredCampaign> campaign;
    // Contingency trees of the design's plans ("results": {"contingency": ...},
    // core/project/contingency_store.h), shared and immutable like `design`.
    std::shared_ptr<const StoredContingency> contingency;
};

// The wrench model of the project's hover analysis: its analysis block's, "4d" without one.
WrenchModel projectWrenchModel(const Project& project);

// {"airframe", "mission", "planner"} of a project as written to its file: what a stored design
// result was computed from. A stored result whose inputs differ from these is stale.
nlohmann::json designInputsJson(const Project& project);
bool designIsCurrent(const Project& project);

// The project's mission block, or the paper's Viviani mission (with its generator settings) when it
// has none: what the planners plan, the plans are flown against and the views show.
planning::MissionBlock projectMission(const Project& project);

// The design procedure's settings from the project's planner block: its modes (every single
// rotor fault when it names none), rotor failure probabilities and RSP* rounds.
planning::DesignSettings projectDesignSettings(const Project& project);
// Runs the design procedure (a)-(f) on the project's airframe, mission (the paper's Viviani
// mission when it has none) and planner settings, and returns it ready for Project::design.
// The modes of `design` should be the planner block's (see projectDesignSettings) for the stored
// inputs to describe the run.
planning::StoredDesign runProjectDesign(const Project& project, const planning::DesignSettings& design,
                                        ProgressSink* progress = nullptr);

// Parse and validate; errors are ValidationError("airframe.rotors[2].omega_max: ...") or
// FileError for unparsable text. `source` names the file in messages.
Project projectFromJsonText(const std::string& text, const std::string& source = "<text>");
std::string projectToJsonText(const Project& project);

// load: FileError / ValidationError whose message starts with the file path.
Project loadProject(const std::filesystem::path& path);
// Atomic (core/base/output_files.h): a temporary file beside the target, fsync'ed, renamed over it.
void saveProject(const Project& project, const std::filesystem::path& path);

Project projectFromPreset(const Preset& preset);

}  // namespace mavrisk
