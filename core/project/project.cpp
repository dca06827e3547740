#include "core/project/project.h"

#include <ctime>

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/base/errors.h"
#include "core/base/input_files.h"
#include "core/base/json_fields.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_store.h"

namespace mavrisk {

using nlohmann::json;
using namespace mavrisk::jsonio;

namespace {

constexpr const char* kFormat = "mavrisk-project";

Rotor rotorFromJson(const json& j, const std::string& path) {
    rejectUnknownKeys(j,
                      {"position", "axis", "spin", "thrust_coefficient", "drag_coefficient", "omega_max", "capacity",
                       "coaxial_efficiency"},
                      path);
    Rotor r;
    r.position_m = toVector3(require(j, "position", path), join(path, "position"));
    if (j.contains("axis")) r.axis = toVector3(j.at("axis"), join(path, "axis"));
    const std::string spin = requireString(j, "spin", path);
    if (spin == "CW" || spin == "N")
        r.spin = Spin::CW;
    else if (spin == "CCW" || spin == "P")
        r.spin = Spin::CCW;
    else
        throw ValidationError(join(path, "spin"), "must be \"CW\" or \"CCW\", got \"" + cutText(spin) + "\"");
    r.thrustCoefficient = requireNumber(j, "thrust_coefficient", path);
    r.dragCoefficient = requireNumber(j, "drag_coefficient", path);
    r.omegaMax_radps = requireNumber(j, "omega_max", path);
    r.capacity = optionalNumber(j, "capacity", path, 1.0);
    r.coaxialEfficiency = optionalNumber(j, "coaxial_efficiency", path, 1.0);
    return r;
}

json rotorToJson(const Rotor& r) {
    json j = {{"position", toJsonArray(r.position_m)},
              {"axis", toJsonArray(r.axis)},
              {"spin", spinName(r.spin)},
              {"thrust_coefficient", r.thrustCoefficient},
              {"drag_coefficient", r.dragCoefficient},
              {"omega_max", r.omegaMax_radps},
              {"capacity", r.capacity}};
    if (r.coaxialEfficiency != 1) j["coaxial_efficiency"] = r.coaxialEfficiency;  // optional, default 1
    return j;
}

AerodynamicCoefficients aerodynamicsFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    rejectUnknownKeys(j,
                      {"body_drag_coefficient", "reference_area", "rotor_drag_coefficient",
                       "rolling_moment_coefficient", "rotor_radius"},
                      path);
    AerodynamicCoefficients c;
    if (j.contains("body_drag_coefficient"))
        c.bodyDragCoefficient = toVector3(j.at("body_drag_coefficient"), join(path, "body_drag_coefficient"));
    if (j.contains("reference_area"))
        c.referenceArea_m2 = toVector3(j.at("reference_area"), join(path, "reference_area"));
    c.rotorDragCoefficient = optionalNumber(j, "rotor_drag_coefficient", path, c.rotorDragCoefficient);
    c.rollingMomentCoefficient = optionalNumber(j, "rolling_moment_coefficient", path, c.rollingMomentCoefficient);
    c.rotorRadius_m = optionalNumber(j, "rotor_radius", path, c.rotorRadius_m);
    return c;
}

json aerodynamicsToJson(const AerodynamicCoefficients& c) {
    return {{"body_drag_coefficient", toJsonArray(c.bodyDragCoefficient)},
            {"reference_area", toJsonArray(c.referenceArea_m2)},
            {"rotor_drag_coefficient", c.rotorDragCoefficient},
            {"rolling_moment_coefficient", c.rollingMomentCoefficient},
            {"rotor_radius", c.rotorRadius_m}};
}

Airframe airframeFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    rejectUnknownKeys(j, {"name", "mass", "gravity", "inertia", "rotor_inertia", "rotors", "aerodynamics"}, path);
    Airframe a;
    a.name = requireString(j, "name", path);
    a.mass_kg = requireNumber(j, "mass", path);
    a.gravity_mps2 = optionalNumber(j, "gravity", path, 9.81);
    a.inertia_kgm2 = toVector3(require(j, "inertia", path), join(path, "inertia"));
    a.rotorInertia_kgm2 = optionalNumber(j, "rotor_inertia", path, 0.0);
    const json& rotors = requireArray(j, "rotors", path);
    for (std::size_t i = 0; i < rotors.size(); ++i)
        a.rotors.push_back(rotorFromJson(rotors[i], index(join(path, "rotors"), i)));
    if (j.contains("aerodynamics"))
        a.aerodynamics = aerodynamicsFromJson(j.at("aerodynamics"), join(path, "aerodynamics"));
    validateAirframe(a);  // ranges, NaN, coincident rotors, counts
    return a;
}

json airframeToJson(const Airframe& a) {
    json rotors = json::array();
    for (const Rotor& r : a.rotors) rotors.push_back(rotorToJson(r));
    json out = {{"name", a.name},
                {"mass", a.mass_kg},
                {"gravity", a.gravity_mps2},
                {"inertia", toJsonArray(a.inertia_kgm2)},
                {"rotor_inertia", a.rotorInertia_kgm2},
                {"rotors", rotors}};
    // An airframe without aerodynamic properties is written as before.
    if (a.aerodynamics != AerodynamicCoefficients{}) out["aerodynamics"] = aerodynamicsToJson(a.aerodynamics);
    return out;
}

AnalysisBlock analysisFromJson(const json& j, const std::string& path) {
    rejectUnknownKeys(j, {"wrench"}, path);
    AnalysisBlock a;
    if (j.contains("wrench")) a.wrench = parseWrenchModel(requireString(j, "wrench", path), join(path, "wrench"));
    return a;
}

json analysisToJson(const AnalysisBlock& a) { return {{"wrench", wrenchModelName(a.wrench)}}; }

}  // namespace

WrenchModel projectWrenchModel(const Project& project) {
    return project.analysis ? project.analysis->wrench : WrenchModel::Planar4D;
}

Project projectFromJsonText(const std::string& text, const std::string& source) {
    const json root = parseJsonText(text, source);
    try {
        if (!root.is_object()) throw ValidationError("", "the file must hold a JSON object");
        const std::string format = requireString(root, "format", "");
        if (format != kFormat)
            throw ValidationError("format",
                                  "must be \"" + std::string(kFormat) + "\", got \"" + cutText(format) + "\"");
        const json& version = require(root, "version", "");
        if (!version.is_number_integer())
            throw ValidationError("version", "must be an integer, got " + describe(version));
        // Compared as written (no wrap: 4294967297 is not version 1).
        if (!(version.is_number_unsigned() ? version.get<std::uint64_t>() == kProjectFormatVersion
                                           : version.get<long long>() == kProjectFormatVersion))
            throw ValidationError("version", "version " + describe(version) +
                                                 " is not supported (this build reads version " +
                                                 std::to_string(kProjectFormatVersion) + ")");
        // Blocks of later subsystems (mission, planner, simulation, results) are read here too.
        rejectUnknownKeys(root,
                          {"format", "version", "name", "airframe", "analysis", "mission", "planner", "simulation",
                           "campaign", "results"},
                          "");
        Project p;
        p.name = root.contains("name") ? requireString(root, "name", "") : std::string();
        p.airframe = airframeFromJson(require(root, "airframe", ""), "airframe");
        if (p.name.empty()) p.name = p.airframe.name;
        if (root.contains("analysis")) p.analysis = analysisFromJson(root.at("analysis"), "analysis");
        if (root.contains("simulation"))
            p.simulation = sim::simulationSetupFromJson(root.at("simulation"), p.airframe.rotorCount(), "simulation");
        if (root.contains("mission")) p.mission = planning::missionFromJson(root.at("mission"), "mission");
        if (root.contains("planner")) {
            p.planner = planning::plannerFromJson(root.at("planner"), "planner");
            (void)planning::plannerModes(*p.planner, p.airframe.rotorCount(), "planner");
            // The detector's grammar is the simulation's: checked here, where both are known.
            if (p.planner->requireContingency && !p.planner->requireContingency->detection.empty())
                (void)sim::parseDetection(p.planner->requireContingency->detection,
                                          "planner.require_contingency.detection");
        }
        if (root.contains("campaign")) {
            const json& block = root.at("campaign");
            if (!block.is_object()) throw ValidationError("campaign", "must be an object, got " + describe(block));
            rejectUnknownKeys(block, {"wind"}, "campaign");
            if (block.contains("wind"))
                p.campaignWind = campaign::windSettingsFromJson(block.at("wind"), "campaign.wind");
        }
        if (root.contains("results")) {
            const json& results = root.at("results");
            rejectUnknownKeys(results, {"design", "campaign", "contingency"}, "results");
            if (results.contains("design"))
                p.design = std::make_shared<const planning::StoredDesign>(
                    planning::storedDesignFromJson(results.at("design"), p.airframe.rotorCount(), "results.design"));
            if (results.contains("campaign"))
                p.campaign = std::make_shared<const campaign::StoredCampaign>(campaign::storedCampaignFromJson(
                    results.at("campaign"), p.airframe.rotorCount(), "results.campaign"));
            if (results.contains("contingency"))
                p.contingency = std::make_shared<const StoredContingency>(
                    storedContingencyFromJson(results.at("contingency"), p.airframe.rotorCount()));
        }
        return p;
    } catch (const ValidationError& e) {
        throw e.inSource(source);
    }
}

std::string projectToJsonText(const Project& p) {
    json root = {{"format", kFormat},
                 {"version", kProjectFormatVersion},
                 {"name", p.name},
                 {"airframe", airframeToJson(p.airframe)}};
    if (p.analysis) root["analysis"] = analysisToJson(*p.analysis);
    if (p.simulation) root["simulation"] = sim::simulationSetupToJson(*p.simulation);
    if (p.mission) root["mission"] = planning::missionToJson(*p.mission);
    if (p.planner) root["planner"] = planning::plannerToJson(*p.planner);
    if (p.campaignWind) root["campaign"]["wind"] = campaign::windSettingsToJson(*p.campaignWind);
    if (p.design) root["results"]["design"] = planning::storedDesignToJson(*p.design);
    if (p.campaign) root["results"]["campaign"] = campaign::storedCampaignToJson(*p.campaign);
    if (p.contingency) root["results"]["contingency"] = storedContingencyToJson(*p.contingency);
    return root.dump(2) + "\n";
}

json designInputsJson(const Project& p) {
    json j = {{"airframe", airframeToJson(p.airframe)}};
    j["mission"] = p.mission ? planning::missionToJson(*p.mission) : json(nullptr);
    j["planner"] = p.planner ? planning::plannerToJson(*p.planner) : json(nullptr);
    return j;
}

bool designIsCurrent(const Project& p) { return p.design && p.design->inputs == designInputsJson(p); }

planning::MissionBlock projectMission(const Project& p) {
    if (p.mission) return *p.mission;
    planning::MissionBlock block;
    block.generator = planning::VivianiMissionSettings{};
    block.mission = planning::makeVivianiMission(*block.generator);
    return block;
}

planning::DesignSettings projectDesignSettings(const Project& p) {
    planning::DesignSettings design;
    const int rotors = p.airframe.rotorCount();
    const planning::PlannerBlock block = p.planner.value_or(planning::PlannerBlock{});
    if (!block.modes.empty()) {
        design.modes = planning::plannerModes(block, rotors);
    } else {
        design.modes = faultCasesOfOrder(rotors, 1);
    }
    design.rotorFailureProbability = block.rotorFailureProbability;
    design.minimumModeProbability = block.minimumModeProbability;
    design.rspStarMaxRounds = block.rspStarMaxRounds;
    return design;
}

planning::StoredDesign runProjectDesign(const Project& p, const planning::DesignSettings& design,
                                        ProgressSink* progress) {
    planning::StoredDesign stored;
    const planning::Mission mission = projectMission(p).mission;
    const planning::PlannerSettings settings = p.planner ? p.planner->settings : planning::PlannerSettings{};
    stored.result = planning::runDesignProcedure(p.airframe, mission, settings, design, progress);
    // The modes the procedure kept (improbable ones are dropped), in the result's order.
    for (const planning::ModeInfo& m : stored.result.modes)
        for (const FaultCase& f : design.modes)
            if (f.name() == m.name) {
                stored.modes.push_back(f);
                break;
            }
    stored.inputs = designInputsJson(p);
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    stored.createdAt = stamp;
    return stored;
}

Project loadProject(const std::filesystem::path& path) {
    return projectFromJsonText(readInputFile(path, "a project file"), path.string());
}

void saveProject(const Project& project, const std::filesystem::path& path) {
    validateAirframe(project.airframe);
    writeFileAtomically(path, projectToJsonText(project));
}

Project projectFromPreset(const Preset& preset) {
    Project p;
    p.airframe = makeSymmetricAirframe(preset.spec);
    p.name = p.airframe.name;
    return p;
}

}  // namespace mavrisk
