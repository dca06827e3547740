#include "core/project/campaign_json.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/base/errors.h"
#include "core/base/json_fields.h"
#include "core/sim/simulation_json.h"

namespace mavrisk::campaign {

using nlohmann::json;
using namespace mavrisk::jsonio;

namespace {

constexpr const char* kFormat = "mavrisk-campaign";
constexpr int kVersion = 1;
constexpr const char* kFlightsFormat = "mavrisk-campaign-flights";

json modeJson(const FaultCase& f) {
    json faults = json::array();
    for (const RotorFault& r : f.faults) faults.push_back({{"rotor", r.rotor + 1}, {"capacity", r.capacity}});
    return {{"name", f.name()}, {"faults", faults}};
}

json proportionJson(const Proportion& p) { return {{"fraction", p.fraction}, {"low", p.low}, {"high", p.high}}; }

// `stopped` only with contingency (campaigns without it write what they always wrote).
json countsJson(const OutcomeCounts& c, bool contingency) {
    json j = {{"flights", c.flights},
              {"survived", c.survived},
              {"degraded", c.degraded},
              {"crashed", c.crashed},
              {"survival", proportionJson(c.survival)}};
    if (contingency) j["stopped"] = c.stopped;
    return j;
}

json confusionJson(const Confusion& c) {
    return {{"true_positive", c.truePositive},
            {"false_positive", c.falsePositive},
            {"false_negative", c.falseNegative},
            {"true_negative", c.trueNegative}};
}

bool withContingency(const CampaignResult& r) { return r.settings.contingency.mode != ContingencyMode::Off; }

json windSweepJson(const WindSweep& w, Sampling sampling) {
    json levels = json::array();
    for (const auto& level : w.turbulence) levels.push_back(turbulenceLevelName(level));
    if (sampling == Sampling::Grid)
        return {{"speeds", w.speeds_mps}, {"directions", w.directions_deg}, {"turbulence", levels}};
    return {{"speed_range", {w.speedLow_mps, w.speedHigh_mps}},
            {"direction_range", {w.directionLow_deg, w.directionHigh_deg}},
            {"speed_bins", w.speedBins},
            {"turbulence", levels}};
}

std::vector<double> numberList(const json& obj, const std::string& key, const std::string& path) {
    std::vector<double> values;
    const json& list = requireArray(obj, key, path);
    for (std::size_t i = 0; i < list.size(); ++i) values.push_back(toNumber(list[i], index(join(path, key), i)));
    return values;
}

// validateWindSweep with its "wind." fields under `path` ("inputs.wind.speeds[1]").
void validateWindSweepAt(const WindSweep& w, Sampling sampling, const std::string& path) {
    try {
        validateWindSweep(w, sampling);
    } catch (const ValidationError& e) {
        throw ValidationError(path + e.field().substr(std::string("wind").size()),
                              std::string(e.what()).substr(e.field().size() + 2));
    }
}

WindSweep windSweepFromJson(const json& j, Sampling sampling, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    WindSweep w;
    if (sampling == Sampling::Grid) {
        rejectUnknownKeys(j, {"speeds", "directions", "turbulence"}, path);
        w.speeds_mps = numberList(j, "speeds", path);
        w.directions_deg = numberList(j, "directions", path);
    } else {
        rejectUnknownKeys(j, {"speed_range", "direction_range", "speed_bins", "turbulence"}, path);
        for (const char* key : {"speed_range", "direction_range"}) {
            const std::vector<double> range = numberList(j, key, path);
            if (range.size() != 2) throw ValidationError(join(path, key), "must be [low, high]");
            (std::string(key) == "speed_range" ? w.speedLow_mps : w.directionLow_deg) = range[0];
            (std::string(key) == "speed_range" ? w.speedHigh_mps : w.directionHigh_deg) = range[1];
        }
        w.speedBins =
            static_cast<int>(toInteger(require(j, "speed_bins", path), join(path, "speed_bins"), 1, kMaxWindValues));
    }
    w.turbulence.clear();
    const json& levels = requireArray(j, "turbulence", path);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        const std::string field = index(join(path, "turbulence"), i);
        if (!levels[i].is_string()) throw ValidationError(field, "must be none, light, moderate or severe");
        w.turbulence.push_back(parseTurbulenceLevel(levels[i].get<std::string>(), field));
    }
    validateWindSweepAt(w, sampling, path);
    return w;
}

json optionalNumberJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::string shortDump(const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

const json* at(const json& root, const std::string& path, const std::string& prefix) {
    // Follows "inputs.a.b[2].c" from root (which is the value at `prefix`).
    const json* v = &root;
    std::string rest = path.substr(std::min(path.size(), prefix.size()));
    std::size_t i = 0;
    while (i < rest.size() && v) {
        if (rest[i] == '.') {
            std::size_t j = rest.find_first_of(".[", i + 1);
            const std::string key = rest.substr(i + 1, j == std::string::npos ? std::string::npos : j - i - 1);
            v = v->is_object() && v->contains(key) ? &v->at(key) : nullptr;
            i = j == std::string::npos ? rest.size() : j;
        } else if (rest[i] == '[') {
            const std::size_t j = rest.find(']', i);
            const std::size_t k = std::stoul(rest.substr(i + 1, j - i - 1));
            v = v->is_array() && k < v->size() ? &v->at(k) : nullptr;
            i = j + 1;
        } else {
            break;
        }
    }
    return v;
}

}  // namespace

json windSettingsToJson(const WindSweep& w) {
    json j = windSweepJson(w, Sampling::Grid);
    const json ranges = windSweepJson(w, Sampling::MonteCarlo);
    for (auto it = ranges.begin(); it != ranges.end(); ++it) j[it.key()] = it.value();
    return j;
}

void validateWindSettings(const WindSweep& w, const std::string& path) {
    validateWindSweepAt(w, Sampling::Grid, path);
    validateWindSweepAt(w, Sampling::MonteCarlo, path);
}

WindSweep windSettingsFromJson(const json& j, const std::string& path) {
    if (!j.is_object()) throw ValidationError(path, "must be an object, got " + describe(j));
    rejectUnknownKeys(j, {"speeds", "directions", "speed_range", "direction_range", "speed_bins", "turbulence"}, path);
    json grid = json::object(), monteCarlo = json::object();
    for (const char* key : {"speeds", "directions", "turbulence"}) grid[key] = require(j, key, path);
    for (const char* key : {"speed_range", "direction_range", "speed_bins", "turbulence"})
        monteCarlo[key] = require(j, key, path);
    WindSweep w = windSweepFromJson(grid, Sampling::Grid, path);
    const WindSweep ranges = windSweepFromJson(monteCarlo, Sampling::MonteCarlo, path);
    w.speedLow_mps = ranges.speedLow_mps;
    w.speedHigh_mps = ranges.speedHigh_mps;
    w.directionLow_deg = ranges.directionLow_deg;
    w.directionHigh_deg = ranges.directionHigh_deg;
    w.speedBins = ranges.speedBins;
    return w;
}

std::string digest64(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string firstDifference(const json& a, const json& b, const std::string& path) {
    if (a.is_object() && b.is_object()) {
        std::vector<std::string> keys;
        for (auto it = a.begin(); it != a.end(); ++it) keys.push_back(it.key());
        for (auto it = b.begin(); it != b.end(); ++it) keys.push_back(it.key());
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
        for (const std::string& k : keys) {
            if (!a.contains(k) || !b.contains(k)) return join(path, k);
            const std::string d = firstDifference(a.at(k), b.at(k), join(path, k));
            if (!d.empty()) return d;
        }
        return {};
    }
    if (a.is_array() && b.is_array()) {
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
            const std::string d = firstDifference(a[i], b[i], index(path, i));
            if (!d.empty()) return d;
        }
        return a.size() == b.size() ? std::string() : path;
    }
    return a == b ? std::string() : path;
}

json campaignInputsJson(const Project& project, bool designStored, const CampaignResult& r) {
    const CampaignSettings& s = r.settings;
    json modes = json::array();
    for (const FaultCase& m : s.modes) modes.push_back(modeJson(m));
    sim::SimulationSetup setup;
    setup.settings = r.simulation;
    setup.attitudeReferenceGiven = setup.maxTiltGiven = setup.allocationGiven = setup.detectionGiven =
        true;  // as flown: every key
    json simulation = sim::simulationSetupToJson(setup);
    simulation.erase("reference");
    simulation.erase("faults");
    // The digest leaves out a stored campaign: flying again on the same inputs gives the same file.
    Project digested = project;
    digested.campaign.reset();
    json j = {{"project", {{"name", project.name}, {"digest", digest64(projectToJsonText(digested))}}},
              {"design", designStored ? "stored" : "computed"},
              {"planners", s.planners},
              {"modes", modes},
              {"sampling", samplingName(s.sampling)},
              {"seed", s.seed},
              {"detection", sim::detectionSpec(r.simulation.detection)},
              {"allocation", sim::allocationMethodName(r.simulation.allocation)},
              {"degraded_threshold", s.degradedThreshold_m},
              {"simulation", simulation}};
    if (s.contingency.mode != ContingencyMode::Off) {
        const ContingencyFlightSettings& c = s.contingency;
        j["contingency"] = {{"mode", contingencyModeName(c.mode)},
                            {"latency", c.latency_s},
                            {"blend", c.blend_s},
                            {"hold", c.hold_s},
                            {"tree_step", c.treeStep_s},
                            {"tree_join", treeJoinName(c.treeJoin)},
                            {"keep_ready_plan", c.keepReadyPlan},
                            {"branches", planning::branchKindsSpec(c.branch)},
                            {"stop_max_duration", c.branch.stopMaxDuration_s},
                            {"continue_max_stretch", c.branch.continueMaxStretch},
                            {"continue_pace", planning::continuePaceName(c.branch.continuePace)},
                            {"stop_stretch", c.branch.stopStretch},
                            {"max_scp_iterations", c.branch.maxScpIterations}};
    }
    if (s.wind) j["wind"] = windSweepJson(*s.wind, s.sampling);
    if (s.sampling == Sampling::Grid) {
        j["times"] = s.times;
    } else {
        j["samples"] = s.samples;
        j["rotor_failure_probability"] = s.rotorFailureProbability;
        j["capacity"] = s.capacity.kind == CapacityDistribution::Kind::Uniform
                            ? json{{"kind", "uniform"}, {"low", s.capacity.low}, {"high", s.capacity.high}}
                            : json{{"kind", "mode"}};
    }
    return j;
}

json flightJson(const CampaignResult& r, const FlightOutcome& f) {
    const bool crashed = f.outcome == Outcome::Crashed;
    json x = {{"index", f.index},
              {"planner", r.plans.at(static_cast<std::size_t>(f.plan)).planner},
              {"mode", r.modes.at(static_cast<std::size_t>(f.mode))},
              {"time", f.faultTime_s},
              {"capacity", f.capacities},
              {"noise_seed", f.noiseSeed},
              {"outcome", outcomeName(f.outcome)},
              {"crash_reason", crashed ? json(f.crashReason) : json(nullptr)},
              {"crash_time", crashed ? json(f.crashTime_s) : json(nullptr)},
              {"rms_error_after", f.rmsErrorAfter_m},
              {"max_error_after", f.maxErrorAfter_m},
              {"theta_settling", optionalNumberJson(f.thetaSettling_s)},
              {"margin", f.margin}};
    if (withContingency(r)) x["branch"] = f.branch.value_or(false);
    if (f.wind) {
        x["wind_speed"] = f.wind->speed_mps;
        x["wind_direction"] = f.wind->direction_deg;
        x["turbulence"] = turbulenceLevelName(f.wind->turbulence);
        x["turbulence_seed"] = f.wind->turbulence ? json(f.wind->turbulenceSeed) : json(nullptr);
    }
    return x;
}

json campaignToJson(const CampaignResult& r, const json& inputs, bool withFlights) {
    json plans = json::array();
    for (const PlanSummary& p : r.plans) {
        json perMode = json::array();
        for (std::size_t m = 0; m < p.perMode.size(); ++m) {
            json c = countsJson(p.perMode[m], withContingency(r));
            c["mode"] = r.modes[m];
            perMode.push_back(c);
        }
        json o = countsJson(p.overall, withContingency(r));
        o["planner"] = p.planner;
        o["duration"] = p.duration_s;
        o["modes"] = perMode;
        if (!r.winds.empty()) {
            json perWind = json::array();
            for (std::size_t w = 0; w < p.perWind.size(); ++w) {
                json c = countsJson(p.perWind[w], withContingency(r));
                c["wind_speed_low"] = r.winds[w].speedLow_mps;
                c["wind_speed_high"] = r.winds[w].speedHigh_mps;
                c["turbulence"] = turbulenceLevelName(r.winds[w].turbulence);
                perWind.push_back(c);
            }
            o["winds"] = perWind;
        }
        o["confusion"] = confusionJson(p.confusion);
        if (withContingency(r)) o["branch_confusion"] = confusionJson(p.branchConfusion);
        plans.push_back(o);
    }
    json flights = json::array();
    if (withFlights)
        for (const FlightOutcome& f : r.flights) flights.push_back(flightJson(r, f));
    json j = {{"format", kFormat},
              {"version", kVersion},
              {"inputs", inputs},
              {"total_flights", r.totalFlights},
              {"plans", plans}};
    if (withFlights) j["flights"] = std::move(flights);
    if (r.settings.shardCount > 1) j["shard"] = {{"index", r.settings.shardIndex}, {"count", r.settings.shardCount}};
    return j;
}

std::string campaignJsonText(const CampaignResult& r, const json& inputs, bool withFlights) {
    return campaignToJson(r, inputs, withFlights).dump(2) + "\n";
}

std::string campaignCsvHeader(const CampaignResult& r) {
    std::string header =
        "index,planner,mode,fault_time [s],capacity,noise_seed,outcome,crash_reason,crash_time [s],"
        "rms_error_after [m],max_error_after [m],theta_settling [s],margin [N; N m]";
    if (r.settings.wind) header += ",wind_speed [m/s],wind_direction [deg],turbulence,turbulence_seed";
    if (withContingency(r)) header += ",branch";
    return header + '\n';
}

std::string campaignCsvRow(const CampaignResult& r, const FlightOutcome& f) {
    std::ostringstream out;
    out.precision(17);
    std::string caps;
    for (std::size_t i = 0; i < f.capacities.size(); ++i) {
        std::ostringstream c;
        c.precision(17);
        c << f.capacities[i];
        if (i) caps += ';';
        caps += c.str();
    }
    const bool crashed = f.outcome == Outcome::Crashed;
    out << f.index << ',' << '"' << r.plans.at(static_cast<std::size_t>(f.plan)).planner << '"' << ','
        << r.modes.at(static_cast<std::size_t>(f.mode)) << ',' << f.faultTime_s << ',' << caps << ',' << f.noiseSeed
        << ',' << outcomeName(f.outcome) << ',' << (crashed ? f.crashReason : "") << ',';
    if (crashed) out << f.crashTime_s;
    out << ',' << f.rmsErrorAfter_m << ',' << f.maxErrorAfter_m << ',';
    if (f.thetaSettling_s) out << *f.thetaSettling_s;
    out << ',' << f.margin;
    if (r.settings.wind) {
        out << ',';
        if (f.wind) {
            out << f.wind->speed_mps << ',' << f.wind->direction_deg << ',' << turbulenceLevelName(f.wind->turbulence)
                << ',';
            if (f.wind->turbulence) out << f.wind->turbulenceSeed;
        } else {
            out << ",,";
        }
    }
    if (withContingency(r)) out << ',' << (f.branch.value_or(false) ? "true" : "false");
    out << '\n';
    return out.str();
}

std::string campaignCsv(const CampaignResult& r) {
    std::string text = campaignCsvHeader(r);
    for (const FlightOutcome& f : r.flights) text += campaignCsvRow(r, f);
    return text;
}

std::string campaignFlightsHeaderLine(const CampaignResult& r, const json& inputs) {
    json plans = json::array();
    for (const PlanSummary& p : r.plans) plans.push_back({{"planner", p.planner}, {"duration", p.duration_s}});
    json j = {{"format", kFlightsFormat},
              {"version", kVersion},
              {"inputs", inputs},
              {"total_flights", r.totalFlights},
              {"plans", plans}};
    if (r.settings.shardCount > 1) j["shard"] = {{"index", r.settings.shardIndex}, {"count", r.settings.shardCount}};
    return j.dump() + "\n";
}

std::string campaignFlightLine(const CampaignResult& r, const FlightOutcome& f) {
    return flightJson(r, f).dump() + "\n";
}

StreamedCampaignPart campaignPartFromJsonLines(const std::string& text, const std::string& source) {
    StreamedCampaignPart streamed;
    // Complete lines only: a writer killed in the middle of a line leaves it without its newline.
    const std::size_t lastNewline = text.rfind('\n');
    streamed.completeBytes = lastNewline == std::string::npos ? 0 : lastNewline + 1;
    json header;
    json flights = json::array();
    std::size_t at = 0, line = 0;
    try {
        while (at < streamed.completeBytes) {
            const std::size_t end = text.find('\n', at);
            ++line;
            json value;
            try {
                value = json::parse(text.begin() + static_cast<std::ptrdiff_t>(at),
                                    text.begin() + static_cast<std::ptrdiff_t>(end));
            } catch (const json::exception&) {
                throw ValidationError("line " + std::to_string(line), "is not one JSON value");
            }
            if (line == 1) {
                if (!value.is_object() || !value.contains("format") || value["format"] != kFlightsFormat)
                    throw ValidationError("line 1", std::string("must be the header of a \"") + kFlightsFormat +
                                                        "\" file (streamed campaign flights)");
                header = std::move(value);
            } else {
                flights.push_back(std::move(value));
            }
            at = end + 1;
        }
        if (header.is_null()) throw ValidationError("line 1", "the header is missing (an empty file)");
    } catch (const ValidationError& e) {
        throw e.inSource(source);
    }
    // Read as the part file it streams (the same fields), so every check of a part applies.
    json part = header;
    part["format"] = kFormat;
    part["flights"] = std::move(flights);
    streamed.part = campaignPartFromJson(part, source);  // "flights[k]" is line k + 2 of the file
    return streamed;
}

CampaignPart campaignPartFromJson(const json& j, const std::string& source) {
    try {
        if (!j.is_object()) throw ValidationError("", "must hold a JSON object");
        if (requireString(j, "format", "") != kFormat)
            throw ValidationError("format", "must be \"" + std::string(kFormat) + "\" (a campaign result)");
        const json& version = require(j, "version", "");
        // Compared as written (no wrap: 4294967297 is not version 1).
        if (!version.is_number_integer() || (version.is_number_unsigned() ? version.get<std::uint64_t>() != kVersion
                                                                          : version.get<long long>() != kVersion))
            throw ValidationError("version", "must be " + std::to_string(kVersion) + ", got " + describe(version));
        CampaignPart part;
        part.source = source;
        part.inputs = require(j, "inputs", "");
        if (!part.inputs.is_object()) throw ValidationError("inputs", "must be an object");
        CampaignResult& r = part.result;
        CampaignSettings& s = r.settings;
        const json& in = part.inputs;
        const json& planners = requireArray(in, "planners", "inputs");
        for (std::size_t i = 0; i < planners.size(); ++i) {
            if (!planners[i].is_string()) throw ValidationError(index("inputs.planners", i), "must be a name");
            s.planners.push_back(planners[i].get<std::string>());
        }
        const json& modes = requireArray(in, "modes", "inputs");
        for (std::size_t i = 0; i < modes.size(); ++i) {
            const std::string p = index("inputs.modes", i);
            FaultCase f;
            const json& faults = requireArray(modes[i], "faults", p);
            for (std::size_t k = 0; k < faults.size(); ++k) {
                const std::string q = index(join(p, "faults"), k);
                RotorFault rf;
                rf.rotor =
                    static_cast<int>(toInteger(require(faults[k], "rotor", q), join(q, "rotor"), 1, kMaxRotors)) - 1;
                rf.capacity = requireNumber(faults[k], "capacity", q);
                f.faults.push_back(rf);
            }
            s.modes.push_back(f);
            r.modes.push_back(requireString(modes[i], "name", p));
        }
        const std::string sampling = requireString(in, "sampling", "inputs");
        if (sampling == "grid") {
            s.sampling = Sampling::Grid;
            s.times = static_cast<int>(toInteger(require(in, "times", "inputs"), "inputs.times", 1, kMaxCampaignCount));
        } else if (sampling == "monte-carlo") {
            s.sampling = Sampling::MonteCarlo;
            s.samples =
                static_cast<int>(toInteger(require(in, "samples", "inputs"), "inputs.samples", 1, kMaxCampaignCount));
            if (in.contains("rotor_failure_probability")) {
                const json& probabilities = requireArray(in, "rotor_failure_probability", "inputs");
                for (std::size_t i = 0; i < probabilities.size(); ++i)
                    s.rotorFailureProbability.push_back(
                        toNumber(probabilities[i], index("inputs.rotor_failure_probability", i)));
            }
            if (in.contains("capacity")) {
                const json& c = in.at("capacity");
                const std::string kind = requireString(c, "kind", "inputs.capacity");
                if (kind == "uniform") {
                    s.capacity.kind = CapacityDistribution::Kind::Uniform;
                    s.capacity.low = requireNumber(c, "low", "inputs.capacity");
                    s.capacity.high = requireNumber(c, "high", "inputs.capacity");
                } else if (kind != "mode") {
                    throw ValidationError("inputs.capacity.kind",
                                          "must be \"mode\" or \"uniform\", got \"" + kind + "\"");
                }
            }
        } else {
            throw ValidationError("inputs.sampling", "must be \"grid\" or \"monte-carlo\", got \"" + sampling + "\"");
        }
        const json& seed = require(in, "seed", "inputs");
        if (!seed.is_number_unsigned()) throw ValidationError("inputs.seed", "must be a count, got " + describe(seed));
        s.seed = seed.get<std::uint64_t>();
        if (in.contains("detection"))
            s.detection = sim::parseDetection(requireString(in, "detection", "inputs"), "inputs.detection");
        else if (optionalBool(in, "ideal_detection", "inputs", false))  // files written before `detection`
            s.detection = sim::DetectionSettings{.mode = sim::DetectionMode::Ideal};
        if (in.contains("allocation"))
            s.allocation = sim::parseAllocationMethod(requireString(in, "allocation", "inputs"), "inputs.allocation");
        if (in.contains("contingency")) {
            const json& c = require(in, "contingency", "inputs");
            const std::string cp = "inputs.contingency";
            ContingencyFlightSettings& cs = s.contingency;
            cs.mode = parseContingencyMode(requireString(c, "mode", cp), join(cp, "mode"));
            cs.latency_s = requireNumber(c, "latency", cp);
            cs.blend_s = requireNumber(c, "blend", cp);
            cs.hold_s = requireNumber(c, "hold", cp);
            cs.treeStep_s = requireNumber(c, "tree_step", cp);
            cs.treeJoin = parseTreeJoin(requireString(c, "tree_join", cp), join(cp, "tree_join"));
            cs.keepReadyPlan = optionalBool(c, "keep_ready_plan", cp, false);
            planning::parseBranchKinds(requireString(c, "branches", cp), join(cp, "branches"), cs.branch);
            cs.branch.stopMaxDuration_s = requireNumber(c, "stop_max_duration", cp);
            cs.branch.continueMaxStretch = requireNumber(c, "continue_max_stretch", cp);
            cs.branch.stopStretch = optionalNumber(c, "stop_stretch", cp, 1.0);
            if (c.contains("continue_pace"))
                cs.branch.continuePace =
                    planning::continuePaceFromName(requireString(c, "continue_pace", cp), join(cp, "continue_pace"));
            cs.branch.maxScpIterations = static_cast<int>(
                toInteger(require(c, "max_scp_iterations", cp), join(cp, "max_scp_iterations"), 1, 1000));
            validateContingencyFlightSettings(cs, cp);
        }
        // The air the flights had (the plan-flight settings record it when it is not the vacuum).
        if (in.contains("simulation") && in.at("simulation").is_object() &&
            in.at("simulation").contains("aerodynamics")) {
            s.air = sim::aerodynamicsSettingsFromJson(in.at("simulation"), "inputs.simulation");
            sim::validateAerodynamicsSettings(*s.air, "inputs.simulation");
        }
        if (in.contains("wind")) {
            s.wind = windSweepFromJson(in.at("wind"), s.sampling, "inputs.wind");
            r.winds = windClasses(*s.wind, s.sampling);
        }
        s.degradedThreshold_m = requireNumber(in, "degraded_threshold", "inputs");
        const json& total = require(j, "total_flights", "");
        if (!total.is_number_unsigned())
            throw ValidationError("total_flights", "must be a count, got " + describe(total));
        r.totalFlights = total.get<std::size_t>();
        if (j.contains("shard")) {
            part.isShard = true;
            const json& sh = j.at("shard");
            rejectUnknownKeys(sh, {"index", "count"}, "shard");
            s.shardCount = static_cast<int>(toInteger(require(sh, "count", "shard"), "shard.count", 1, kMaxShards));
            s.shardIndex =
                static_cast<int>(toInteger(require(sh, "index", "shard"), "shard.index", 0, s.shardCount - 1));
        }
        std::map<std::string, int> planIndex, modeIndex;
        const json& plans = requireArray(j, "plans", "");
        for (std::size_t i = 0; i < plans.size(); ++i) {
            const std::string p = index("plans", i);
            PlanSummary ps;
            ps.planner = requireString(plans[i], "planner", p);
            ps.duration_s = requireNumber(plans[i], "duration", p);
            planIndex[ps.planner] = static_cast<int>(i);
            r.plans.push_back(ps);
        }
        for (std::size_t m = 0; m < r.modes.size(); ++m) modeIndex[r.modes[m]] = static_cast<int>(m);
        const json& flights = requireArray(j, "flights", "");
        for (std::size_t i = 0; i < flights.size(); ++i) {
            const std::string p = index("flights", i);
            const json& x = flights[i];
            FlightOutcome f;
            const json& idx = require(x, "index", p);
            if (!idx.is_number_unsigned()) throw ValidationError(join(p, "index"), "must be a count");
            f.index = idx.get<std::size_t>();
            if (f.index >= r.totalFlights)
                throw ValidationError(join(p, "index"), std::to_string(f.index) + " is beyond total_flights (" +
                                                            std::to_string(r.totalFlights) + ")");
            if (f.index % static_cast<std::size_t>(s.shardCount) != static_cast<std::size_t>(s.shardIndex))
                throw ValidationError(join(p, "index"), std::to_string(f.index) + " does not belong to shard " +
                                                            std::to_string(s.shardIndex) + "/" +
                                                            std::to_string(s.shardCount));
            const std::string planner = requireString(x, "planner", p), mode = requireString(x, "mode", p);
            if (!planIndex.count(planner))
                throw ValidationError(join(p, "planner"), "\"" + planner + "\" is not one of the plans");
            if (!modeIndex.count(mode))
                throw ValidationError(join(p, "mode"), "\"" + mode + "\" is not one of the modes");
            f.plan = planIndex[planner];
            f.mode = modeIndex[mode];
            f.faultTime_s = requireNumber(x, "time", p);
            for (const json& c : requireArray(x, "capacity", p))
                f.capacities.push_back(toNumber(c, join(p, "capacity")));
            const json& seed = require(x, "noise_seed", p);
            if (!seed.is_number_unsigned()) throw ValidationError(join(p, "noise_seed"), "must be an unsigned integer");
            f.noiseSeed = seed.get<std::uint64_t>();
            const std::string outcome = requireString(x, "outcome", p);
            if (outcome == "survived")
                f.outcome = Outcome::Survived;
            else if (outcome == "degraded")
                f.outcome = Outcome::Degraded;
            else if (outcome == "crashed")
                f.outcome = Outcome::Crashed;
            else if (outcome == "stopped" && s.contingency.mode != ContingencyMode::Off)
                f.outcome = Outcome::Stopped;
            else
                throw ValidationError(
                    join(p, "outcome"),
                    "must be survived, degraded or crashed (stopped with contingency), got \"" + outcome + "\"");
            if (f.outcome == Outcome::Crashed) {
                f.crashReason = requireString(x, "crash_reason", p);
                f.crashTime_s = requireNumber(x, "crash_time", p);
            }
            f.rmsErrorAfter_m = requireNumber(x, "rms_error_after", p);
            f.maxErrorAfter_m = requireNumber(x, "max_error_after", p);
            const json& settling = require(x, "theta_settling", p);
            if (!settling.is_null()) f.thetaSettling_s = toNumber(settling, join(p, "theta_settling"));
            f.margin = requireNumber(x, "margin", p);
            if (s.contingency.mode != ContingencyMode::Off) f.branch = optionalBool(x, "branch", p, false);
            if (s.wind) {
                FlightWind w;
                w.speed_mps = requireNumber(x, "wind_speed", p);
                w.direction_deg = requireNumber(x, "wind_direction", p);
                w.turbulence = parseTurbulenceLevel(requireString(x, "turbulence", p), join(p, "turbulence"));
                const json& seed = require(x, "turbulence_seed", p);
                if (w.turbulence) {
                    if (!seed.is_number_unsigned())
                        throw ValidationError(join(p, "turbulence_seed"), "must be a count, got " + describe(seed));
                    w.turbulenceSeed = seed.get<std::uint64_t>();
                } else if (!seed.is_null()) {
                    throw ValidationError(join(p, "turbulence_seed"), "must be null in calm air");
                }
                f.windClass = windClassOf(*s.wind, s.sampling, w.speed_mps, w.turbulence);
                if (f.windClass < 0)
                    throw ValidationError(join(p, "wind_speed"), "this wind is not one of the campaign's conditions");
                f.wind = w;
            }
            r.flights.push_back(std::move(f));
        }
        return part;
    } catch (const ValidationError& e) {
        throw e.inSource(source);
    }
}

json campaignProjectInputsJson(const Project& project) {
    json j = designInputsJson(project);
    j["simulation"] = project.simulation ? sim::simulationSetupToJson(*project.simulation) : json(nullptr);
    j["design"] = project.design ? json(digest64(planning::storedDesignToJson(*project.design).dump())) : json(nullptr);
    return j;
}

StoredCampaign makeStoredCampaign(const Project& project, CampaignResult result) {
    if (result.settings.shardCount != 1)
        throw ValidationError("shard", "a project stores a whole campaign, not shard " +
                                           std::to_string(result.settings.shardIndex) + "/" +
                                           std::to_string(result.settings.shardCount));
    StoredCampaign s;
    s.computedFrom = campaignProjectInputsJson(project);
    s.inputs = campaignInputsJson(project, true, result);
    s.result = std::move(result);
    return s;
}

json storedCampaignToJson(const StoredCampaign& s) {
    return {{"computed_from", s.computedFrom}, {"result", campaignToJson(s.result, s.inputs)}};
}

StoredCampaign storedCampaignFromJson(const json& j, int rotorCount, const std::string& path) {
    rejectUnknownKeys(j, {"computed_from", "result"}, path);
    StoredCampaign s;
    s.computedFrom = require(j, "computed_from", path);
    const std::string from = join(path, "computed_from");
    rejectUnknownKeys(s.computedFrom, {"airframe", "mission", "planner", "simulation", "design"}, from);
    for (const char* key : {"airframe", "mission", "planner", "simulation", "design"})
        (void)require(s.computedFrom, key, from);
    const std::string at = join(path, "result");
    const json& result = require(j, "result", path);
    rejectUnknownKeys(result, {"format", "version", "inputs", "total_flights", "shard", "plans", "flights"}, at);
    CampaignPart part = campaignPartFromJson(result, at);  // messages "results.campaign.result: flights[3]...: ..."
    if (part.isShard) throw ValidationError(join(at, "shard"), "a project stores a whole campaign, not a shard");
    if (part.result.flights.size() != part.result.totalFlights)
        throw ValidationError(join(at, "flights"), "holds " + std::to_string(part.result.flights.size()) +
                                                       " flights of total_flights " +
                                                       std::to_string(part.result.totalFlights));
    for (std::size_t k = 0; k < part.result.flights.size(); ++k)
        if (part.result.flights[k].index != k)
            throw ValidationError(index(join(at, "flights"), k) + ".index",
                                  "must be " + std::to_string(k) + " (flights in order, each once)");
    const json& in = part.inputs;
    const json& seed = require(in, "seed", join(at, "inputs"));
    if (!seed.is_number_unsigned())
        throw ValidationError(join(at, "inputs.seed"), "must be an unsigned integer, got " + describe(seed));
    part.result.settings.seed = seed.get<std::uint64_t>();
    try {
        validateCampaignSettings(part.result.settings, rotorCount);
    } catch (const ValidationError& e) {
        throw e.inSource(join(at, "inputs"));
    }
    summarise(part.result);
    s.inputs = std::move(part.inputs);
    s.result = std::move(part.result);
    return s;
}

bool campaignIsCurrent(const Project& project) {
    return project.campaign && project.campaign->computedFrom == campaignProjectInputsJson(project);
}

MergedCampaign mergeCampaignParts(const std::vector<CampaignPart>& parts) {
    if (parts.empty()) throw ValidationError("parts", "no campaign part given");
    const CampaignPart& first = parts.front();
    for (const CampaignPart& p : parts) {
        const std::string d = firstDifference(first.inputs, p.inputs, "inputs");
        if (!d.empty()) {
            const json* a = at(first.inputs, d, "inputs");
            const json* b = at(p.inputs, d, "inputs");
            throw ValidationError(
                d, p.source + " differs from " + first.source + ": " + (b ? shortDump(*b) : std::string("(absent)")) +
                       " vs " + (a ? shortDump(*a) : std::string("(absent)")) + " (parts of different campaigns)");
        }
        if (p.result.totalFlights != first.result.totalFlights)
            throw ValidationError("total_flights", p.source + " has " + std::to_string(p.result.totalFlights) + ", " +
                                                       first.source + " " + std::to_string(first.result.totalFlights));
    }
    const int count = first.result.settings.shardCount;
    std::map<int, std::string> given;
    for (const CampaignPart& p : parts) {
        if (!p.isShard && parts.size() > 1)
            throw ValidationError("shard", p.source + " is a whole campaign, not a shard");
        if (p.result.settings.shardCount != count)
            throw ValidationError("shard.count",
                                  p.source + " is shard " + std::to_string(p.result.settings.shardIndex) + "/" +
                                      std::to_string(p.result.settings.shardCount) + ", " + first.source + " shard " +
                                      std::to_string(first.result.settings.shardIndex) + "/" + std::to_string(count) +
                                      " (parts of different shardings)");
        const int i = p.result.settings.shardIndex;
        if (given.count(i))
            throw ValidationError("shard", "shard " + std::to_string(i) + "/" + std::to_string(count) +
                                               " is given twice (" + given[i] + " and " + p.source + ")");
        given[i] = p.source;
    }
    std::string missing;
    int missingCount = 0;
    for (int i = 0; i < count; ++i)
        if (!given.count(i)) {
            missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(count);
            ++missingCount;
        }
    if (missingCount)
        throw ValidationError("shard", (missingCount == 1 ? "shard " : "shards ") + missing +
                                           (missingCount == 1 ? " is" : " are") + " missing");

    MergedCampaign merged;
    merged.inputs = first.inputs;
    merged.result = first.result;
    merged.result.flights.clear();
    for (const CampaignPart& p : parts)
        merged.result.flights.insert(merged.result.flights.end(), p.result.flights.begin(), p.result.flights.end());
    std::sort(merged.result.flights.begin(), merged.result.flights.end(),
              [](const FlightOutcome& a, const FlightOutcome& b) { return a.index < b.index; });
    for (std::size_t k = 0; k < merged.result.flights.size(); ++k)
        if (merged.result.flights[k].index != k)
            throw ValidationError("flights", "flight " + std::to_string(k) + " is missing or given twice in the parts");
    if (merged.result.flights.size() != merged.result.totalFlights)
        throw ValidationError("flights", "the parts hold " + std::to_string(merged.result.flights.size()) +
                                             " flights of " + std::to_string(merged.result.totalFlights));
    merged.result.settings.shardIndex = 0;
    merged.result.settings.shardCount = 1;
    summarise(merged.result);
    return merged;
}

}  // namespace mavrisk::campaign
