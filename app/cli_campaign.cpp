// mavrisk campaign: many closed-loop flights of the project's plans with rotor faults injected
// (every fault at every moment, or Monte Carlo), survival per plan and mode, the readiness
// prediction checked; sharded runs and their merge.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <tuple>

#include "app/cli.h"
#include "app/cli_air.h"
#include "app/cli_progress.h"
#include "core/base/errors.h"
#include "core/base/input_files.h"
#include "core/base/json_fields.h"
#include "core/campaign/campaign.h"
#include "core/planning/design_store.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_flight.h"
#include "core/project/design_requests.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/simulation_json.h"

namespace mavrisk::cli {

namespace {

const char* kCampaignHelp =
    "Usage: mavrisk campaign PROJECT [--planners all|RIP,RSP,...] [--modes LIST|--all-single|--all-double]\n"
    "                        [--times K | --samples N] [--seed S] [--detection D] [--allocation M]\n"
    "                        [--jobs J] [--shard i/N] [--capacity uniform:LOW:HIGH] [--degraded-threshold M]\n"
    "                        [--contingency off|tree|online] [--contingency-latency S] [--contingency-step S]\n"
    "                        [--contingency-join next|earlier] [--branches continue,stop|continue|stop]\n"
    "                        [--continue-pace minimum|schedule] [--stop-stretch F] [--keep-ready-plan]\n"
    "                        [--aerodynamics on|off] [--wind VX,VY,VZ]\n"
    "                        [--turbulence light|moderate|severe --turbulence-seed N]\n"
    "                        [--wind-speeds LIST|LOW:HIGH] [--wind-directions LIST|LOW:HIGH]\n"
    "                        [--turbulence-levels LIST] [--wind-speed-bins B]\n"
    "                        [--json FILE|-] [--flights all|summary] [--csv FILE|-] [--jsonl FILE|- [--resume]]\n"
    "       mavrisk campaign merge PART.json|PART.jsonl... -o FILE.json [--csv FILE|-]\n"
    "\n"
    "Flies the project's plans (its stored design's planners at the comparison time, or the design\n"
    "procedure run first with the project's planner block, as `mavrisk plan`) in the closed-loop\n"
    "6-DOF simulation with one fault per flight, and counts per plan and mode how often the vehicle\n"
    "survived, degraded (tracking error after the fault above the threshold) or crashed, with Wilson\n"
    "95 % intervals, and how well the readiness margin (>= 0: predicted survivable) predicted it.\n"
    "Flights use the plan-flight settings of `mavrisk simulate --plan` (the simulation block; exact\n"
    "attitude reference and 89 deg tilt limit unless it names others; RLS as the block says).\n"
    "  --planners LIST   comma-separated planner names (RIP, \"RCP M1\", RSP, RSP*; default all)\n"
    "  --modes LIST      fault modes, comma-separated names (M1,M16,M3@40%; default: the design's modes)\n"
    "  --all-single      every single rotor fault;  --all-double  every double rotor fault\n"
    "  --times K         grid (default K = 50): every mode at K times t_j = (j + 1/2) T / K\n"
    "  --samples N       Monte Carlo: N flights per plan, the mode drawn by the planner block's\n"
    "                    rotor failure probabilities (uniform without them), the time uniform over\n"
    "                    [0, T), the capacities as --capacity says, a sensor-noise seed per flight\n"
    "  --capacity uniform:LOW:HIGH  Monte Carlo: each faulted rotor keeps a capacity uniform in\n"
    "                    [LOW, HIGH] (default: the mode's own, 0 = failed)\n"
    "  --seed S          seed of the draws and of the noise seeds (default 1)\n"
    "  --detection D     fault detection of every flight: rls (default when the simulation block\n"
    "                    estimates: a rotor whose RLS estimate stays below the threshold is declared\n"
    "                    failed), estimate (the raw RLS estimate, the paper's scheme), ideal (the\n"
    "                    controller is told the true capacities at the fault time, no RLS) or\n"
    "                    delay:D (told D seconds after the fault); threshold and hold from the block\n"
    "  --ideal-detection the same as --detection ideal\n"
    "  --allocation M    prioritised (default for plans), pinv or bvls: see `mavrisk simulate --help`\n"
    "  --degraded-threshold M  metres of tracking error after the fault above which a flight that\n"
    "                    did not crash counts as degraded (default 1)\n"
    "  --contingency C   at the fault's detection switch to a recovery branch (docs/contingency.md):\n"
    "                    tree (each plan's tree over the campaign's modes planned first, grid\n"
    "                    --contingency-step, default 0.25 s) or online (planned from the flown state,\n"
    "                    in effect --contingency-latency later, default 0.05 s); off (default). Adds\n"
    "                    the outcome stopped (a stop branch's hold reached: within 1 m at under\n"
    "                    0.5 m/s at the end), survival = survived + stopped, each flight's `branch`\n"
    "                    and the confusion table of \"a branch existed\" against survived\n"
    "  --contingency-join J  tree: at a detection between grid times take the next cell's branch, the\n"
    "                    plan flown until it starts (next, default), or the earlier cell's, joined\n"
    "                    from the reference over 0.5 s (earlier)\n"
    "  --branches K      the branches tried (default continue,stop)\n"
    "  --stop-stretch F  a stop branch lasts F times its minimum time (1 .. 100, default 1; at most\n"
    "                    the longest stop), when that longer brake is acceptable too\n"
    "  --continue-pace P  a continue branch's time: minimum (default; down to 0.8 of the plan's\n"
    "                    schedule) or schedule (the plan's own, stretched only when the set needs it)\n"
    "  --keep-ready-plan at a detection keep flying the plan when what is left of it stays in the\n"
    "                    detected mode's set (exact wrench, the planner's violation tolerance); branch\n"
    "                    only where it does not (a kept plan counts as the flight's `branch`)\n"
    "  --jsonl FILE      stream the flights as JSON lines (a header line, then one line per flight in\n"
    "                    index order) as they finish; --csv is then streamed too. Memory does not grow\n"
    "                    with the flights unless --json needs them (--flights all)\n"
    "  --resume          with --jsonl: go on from what a killed run of the same campaign wrote there\n"
    "                    (its complete lines; a different campaign's file is refused); no file: start\n"
    "  --flights all|summary  --json with every flight (default) or the aggregates only\n"
    "%s"
    "Wind as campaign dimensions (each flight's aerodynamics on, its steady wind horizontal):\n"
    "  --wind-speeds LIST  grid: the wind speeds flown, comma-separated [m/s] (e.g. 0,5,10), each in\n"
    "                    [0, 50]; every speed x direction x turbulence level meets every mode and time.\n"
    "                    Monte Carlo: LOW:HIGH, a speed uniform in the range per draw\n"
    "  --wind-directions LIST  where the wind blows to [deg], counter-clockwise from {g}'s +x (0 east,\n"
    "                    90 north), each in [0, 360) (default 0); Monte Carlo: LOW:HIGH in [0, 360]\n"
    "                    (default 0:360)\n"
    "  --turbulence-levels LIST  none, light, moderate, severe, comma-separated (default none); grid:\n"
    "                    each is flown, Monte Carlo: one drawn per flight; a flight's turbulence\n"
    "                    seed comes from --seed and the flight's number\n"
    "  --wind-speed-bins B  Monte Carlo: the per-wind tables split the speed range into B equal\n"
    "                    bins (1..100, default 1)\n"
    "  --jobs J          threads, 1..1024 (default: every core); the result does not depend on J\n"
    "  --shard i/N       fly only the flights whose index k has k mod N = i (0 <= i < N); the parts\n"
    "                    of all N shards merge into the one-process result, byte for byte\n"
    "  --json FILE       the result (fields in docs/cli.md); - for standard output\n"
    "  --csv FILE        one row per flight; - for standard output\n"
    "merge: reads the parts of one sharded campaign, refuses parts of different inputs (naming the\n"
    "field), of different shardings, missing or duplicated shards, and writes the whole result.\n"
    "Without --json/--csv - a summary table is printed.\n"
    "Exit codes: 0 done, 1 bad input (project, planner, mode, part), 2 usage.\n";

// "0,5,10" (grid) or "0:10" (Monte Carlo range) of a wind option.
std::vector<double> parseWindValues(const std::string& text, const std::string& option, bool range) {
    const char separator = range ? ':' : ',';
    const ValidationError bad(
        option, range ? "needs LOW:HIGH with Monte Carlo (e.g. 0:10), got '" + printableText(text.substr(0, 60)) + "'"
                      : "needs a comma-separated list of numbers (e.g. 0,5,10), got '" +
                            printableText(text.substr(0, 60)) + "'");
    std::vector<double> values;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, separator);) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(v)) throw bad;
        values.push_back(v);
    }
    if (text.empty() || text.back() == separator || (range && values.size() != 2)) throw bad;
    return values;
}

int parseCount(const std::string& text, const std::string& flag) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < 1 || v > 100000000)
        throw UsageError{flag + " needs a whole number >= 1, got '" + text + "'"};
    return static_cast<int>(v);
}

double parseReal(const std::string& text, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError{what + " needs a number, got '" + text + "'"};
    return v;
}

std::pair<int, int> parseShard(const std::string& text) {
    const auto slash = text.find('/');
    const auto whole = [](const std::string& s, long& v) {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9) return false;
        v = std::strtol(s.c_str(), nullptr, 10);
        return true;
    };
    long i = 0, n = 0;
    if (slash == std::string::npos || !whole(text.substr(0, slash), i) || !whole(text.substr(slash + 1), n) || n < 1 ||
        i >= n)
        throw UsageError{"--shard needs i/N with whole numbers 0 <= i < N (e.g. 0/4), got '" + text + "'"};
    return {static_cast<int>(i), static_cast<int>(n)};
}

std::vector<std::string> splitList(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

std::string pad(std::string s, std::size_t w) {
    s.append(s.size() < w ? w - s.size() : 1, ' ');
    return s;
}

// The flights counted in the result (its flights may have been streamed instead of kept).
std::size_t shardFlights(const campaign::CampaignResult& r) {
    std::size_t n = 0;
    for (const campaign::PlanSummary& p : r.plans) n += static_cast<std::size_t>(p.overall.flights);
    return n;
}

// A file the flights are written into as they finish: "-" is standard output, anything else is
// opened (created) and written straight through, so what a killed run wrote stays readable.
class StreamedFile {
public:
    StreamedFile() = default;
    StreamedFile(const StreamedFile&) = delete;
    StreamedFile& operator=(const StreamedFile&) = delete;
    ~StreamedFile() {
        if (fd_ > STDERR_FILENO) ::close(fd_);
    }
    // Opens `path` for writing from `keepBytes` on (0: emptied; more: a resumed file keeps its
    // complete lines and loses a partial last one).
    void open(const std::string& path, const std::string& option, std::size_t keepBytes) {
        path_ = path;
        if (path == "-") {
            fd_ = STDOUT_FILENO;
            return;
        }
        const bool stream = isStreamTarget(path);
        fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (stream || keepBytes ? 0 : O_TRUNC), 0666);
        if (fd_ < 0) throw ValidationError(option, "'" + path + "' cannot be written (" + std::strerror(errno) + ")");
        if (!stream && (::ftruncate(fd_, static_cast<off_t>(keepBytes)) != 0 ||
                        ::lseek(fd_, 0, SEEK_END) != static_cast<off_t>(keepBytes)))
            throw ValidationError(option,
                                  "'" + path + "' cannot be cut to its complete lines (" + std::strerror(errno) + ")");
    }
    bool isOpen() const { return fd_ >= 0; }
    void write(const std::string& text) {
        const char* p = text.data();
        for (std::size_t left = text.size(); left > 0;) {
            const ssize_t n = ::write(fd_, p, left);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw FileError(path_ + ": writing failed (" + std::strerror(errno) + ")");
            p += n;
            left -= static_cast<std::size_t>(n);
        }
    }

private:
    std::string path_;
    int fd_ = -1;
};

void printSummary(const campaign::CampaignResult& r, const std::string& source, std::ostream& out) {
    const campaign::CampaignSettings& s = r.settings;
    out << "Campaign: " << r.totalFlights << " flights"
        << (s.shardCount > 1 ? " (this shard " + std::to_string(s.shardIndex) + "/" + std::to_string(s.shardCount) +
                                   ": " + std::to_string(shardFlights(r)) + ")"
                             : std::string())
        << ", " << r.plans.size() << " plans x "
        << (s.sampling == campaign::Sampling::Grid
                ? std::to_string(r.modes.size()) + " modes x " + std::to_string(s.times) + " fault times" +
                      (s.wind ? " x " +
                                    std::to_string(s.wind->speeds_mps.size() * s.wind->directions_deg.size() *
                                                   s.wind->turbulence.size()) +
                                    " winds"
                              : std::string())
                : std::to_string(s.samples) + " Monte Carlo draws" + (s.wind ? " (wind drawn)" : ""))
        << ", "
        << "allocation " << sim::allocationMethodName(r.simulation.allocation) << ", detection "
        << sim::detectionSpec(r.simulation.detection) << (r.simulation.estimation.enabled ? "" : " (no estimation)")
        << ", degraded above " << s.degradedThreshold_m << " m; plans from " << source << "\n\n";
    out << pad("plan", 16) << pad("T [s]", 8) << pad("flights", 9) << pad("survived", 10) << pad("degraded", 10)
        << pad("crashed", 9) << pad("survival [95 % CI]", 24) << "margin>=0: surv / not   margin<0: surv / not\n";
    for (const campaign::PlanSummary& p : r.plans) {
        const campaign::OutcomeCounts& o = p.overall;
        out << pad(p.planner, 16) << pad(printfNumber("%.2f", p.duration_s), 8) << pad(std::to_string(o.flights), 9)
            << pad(std::to_string(o.survived), 10) << pad(std::to_string(o.degraded), 10)
            << pad(std::to_string(o.crashed), 9)
            << pad(printfNumber("%.1f %%", 100 * o.survival.fraction) + " [" +
                       printfNumber("%.1f", 100 * o.survival.low) + ", " + printfNumber("%.1f", 100 * o.survival.high) +
                       "]",
                   24)
            << pad(std::to_string(p.confusion.truePositive) + " / " + std::to_string(p.confusion.falsePositive), 23)
            << std::to_string(p.confusion.falseNegative) << " / " << std::to_string(p.confusion.trueNegative) << "\n";
    }
    if (s.contingency.mode != ContingencyMode::Off) {
        out << "\nContingency " << contingencyDescription(s.contingency)
            << " (survived: the mission completed; stopped: a stop branch's hold reached):\n"
            << pad("plan", 16) << pad("stopped", 9) << "branch: surv / not       no branch: surv / not\n";
        for (const campaign::PlanSummary& p : r.plans)
            out << pad(p.planner, 16) << pad(std::to_string(p.overall.stopped), 9)
                << pad(std::to_string(p.branchConfusion.truePositive) + " / " +
                           std::to_string(p.branchConfusion.falsePositive),
                       25)
                << p.branchConfusion.falseNegative << " / " << p.branchConfusion.trueNegative << "\n";
    }
    out << "\nSurvival per mode [%]:\n" << pad("plan", 16);
    for (const std::string& m : r.modes) out << pad(m, 8);
    out << "\n";
    for (const campaign::PlanSummary& p : r.plans) {
        out << pad(p.planner, 16);
        for (const campaign::OutcomeCounts& c : p.perMode)
            out << pad(c.flights ? printfNumber("%.0f", 100 * c.survival.fraction) : std::string("-"), 8);
        out << "\n";
    }
    if (r.winds.empty()) return;
    out << "\nSurvival per wind condition [%, 95 % CI] (directions pooled):\n"
        << pad("wind [m/s]", 14) << pad("turbulence", 12);
    for (const campaign::PlanSummary& p : r.plans) out << pad(p.planner, 30);
    out << "\n";
    for (std::size_t w = 0; w < r.winds.size(); ++w) {
        const campaign::WindClass& c = r.winds[w];
        out << pad(c.speedLow_mps == c.speedHigh_mps
                       ? printfNumber("%g", c.speedLow_mps)
                       : printfNumber("%g", c.speedLow_mps) + "-" + printfNumber("%g", c.speedHigh_mps),
                   14)
            << pad(campaign::turbulenceLevelName(c.turbulence), 12);
        for (const campaign::PlanSummary& p : r.plans) {
            const campaign::OutcomeCounts& o = p.perWind[w];
            out << pad(o.flights ? printfNumber("%.1f", 100 * o.survival.fraction) + " [" +
                                       printfNumber("%.1f", 100 * o.survival.low) + ", " +
                                       printfNumber("%.1f", 100 * o.survival.high) + "] n=" + std::to_string(o.flights)
                                 : std::string("-"),
                       30);
        }
        out << "\n";
    }
}

campaign::WindSweep windSweepOptions(const std::string& speeds, const std::string& directions,
                                     const std::string& levels, const std::string& bins, campaign::Sampling sampling,
                                     const AirOptions& air) {
    const bool monteCarlo = sampling == campaign::Sampling::MonteCarlo;
    if (speeds.empty()) throw ValidationError("--wind-speeds", "is needed with the other wind dimensions");
    if (air.aerodynamics && !*air.aerodynamics)
        throw ValidationError("--aerodynamics", "off is the vacuum: it excludes --wind-speeds");
    if (air.wind_mps)
        throw ValidationError("--wind", "excludes --wind-speeds (each flight's wind comes from the sweep)");
    if (!levels.empty() && (air.turbulence || air.turbulenceSeed))
        throw ValidationError(air.turbulence ? "--turbulence" : "--turbulence-seed",
                              "excludes --turbulence-levels (each flight's turbulence comes from the sweep)");
    if (!bins.empty() && !monteCarlo) throw UsageError{"--wind-speed-bins needs --samples (Monte Carlo)"};
    campaign::WindSweep w;
    const std::vector<double> v = parseWindValues(speeds, "--wind-speeds", monteCarlo);
    const std::vector<double> d = directions.empty() ? std::vector<double>{0.0, monteCarlo ? 360.0 : 0.0}
                                                     : parseWindValues(directions, "--wind-directions", monteCarlo);
    if (monteCarlo) {
        w.speedLow_mps = v[0];
        w.speedHigh_mps = v[1];
        w.directionLow_deg = d[0];
        w.directionHigh_deg = d[1];
        if (!bins.empty()) {
            char* end = nullptr;
            const long b = std::strtol(bins.c_str(), &end, 10);
            if (*end != '\0' || b < 1 || b > campaign::kMaxWindValues)
                throw ValidationError("--wind-speed-bins", "must be a whole number 1.." +
                                                               std::to_string(campaign::kMaxWindValues) + ", got '" +
                                                               printableText(bins.substr(0, 40)) + "'");
            w.speedBins = static_cast<int>(b);
        }
    } else {
        w.speeds_mps = v;
        w.directions_deg = directions.empty() ? std::vector<double>{0.0} : d;
    }
    if (!levels.empty()) {
        w.turbulence.clear();
        std::stringstream ss(levels);
        for (std::string item; std::getline(ss, item, ',');)
            w.turbulence.push_back(campaign::parseTurbulenceLevel(item, "--turbulence-levels"));
        if (levels.back() == ',')
            throw ValidationError("--turbulence-levels",
                                  "must be a comma-separated list of none, light, moderate, severe");
    }
    // The core's ranges, named by the option.
    try {
        campaign::validateWindSweep(w, sampling);
    } catch (const ValidationError& e) {
        const std::string field = e.field();
        const std::string option = field.rfind("wind.speed_bins", 0) == 0  ? "--wind-speed-bins"
                                   : field.rfind("wind.speed", 0) == 0     ? "--wind-speeds"
                                   : field.rfind("wind.direction", 0) == 0 ? "--wind-directions"
                                                                           : "--turbulence-levels";
        throw ValidationError(option, std::string(e.what()).substr(field.size() + 2));
    }
    return w;
}

// A campaign's streamed flights (--jsonl) rather than a part file: its first line is the header.
bool isStreamedFlights(const std::string& text) {
    const std::size_t end = text.find('\n');
    if (end == std::string::npos) return false;
    const nlohmann::json header = nlohmann::json::parse(text.substr(0, end), nullptr, false);
    return header.is_object() && header.contains("format") && header["format"] == "mavrisk-campaign-flights";
}

int runMerge(const Args& args, std::ostream& out) {
    std::vector<std::string> inputs;
    std::string output, csvTarget, value;
    for (std::size_t i = 1; i < args.size(); ++i) {
        if (takeValue(args, i, "-o", value) || takeValue(args, i, "--output", value))
            output = value;
        else if (takeValue(args, i, "--csv", value))
            csvTarget = value;
        else if (!args[i].empty() && args[i][0] == '-')
            throw UsageError{"unknown option '" + args[i] + "'"};
        else
            inputs.push_back(args[i]);
    }
    if (inputs.empty()) throw UsageError{"merge needs the part files (PART.json or PART.jsonl...)"};
    if (output.empty()) throw UsageError{"merge needs -o FILE.json"};
    if (output == "-" && csvTarget == "-") throw UsageError{"only one of -o and --csv can go to standard output"};
    // Before anything is read: an output naming a part (in any spelling, or through a link) would
    // replace an input of the merge.
    checkOutputTargets(inputs, {{"-o", output}, {"--csv", csvTarget}});
    std::vector<campaign::CampaignPart> parts;
    for (const std::string& path : inputs) {
        const std::string text = readInputFile(path, "a campaign part");
        if (isStreamedFlights(text)) {
            parts.push_back(campaign::campaignPartFromJsonLines(text, path).part);
            continue;
        }
        // Bounded, nesting checked, line and column of a syntax error (as a project file).
        const nlohmann::json j = jsonio::parseJsonText(text, path);
        parts.push_back(campaign::campaignPartFromJson(j, path));
    }
    const campaign::MergedCampaign merged = campaign::mergeCampaignParts(parts);
    Outputs outputs(out);
    outputs.add(output, campaign::campaignJsonText(merged.result, merged.inputs));
    if (!csvTarget.empty()) outputs.add(csvTarget, campaign::campaignCsv(merged.result));
    outputs.commit();
    if (output != "-" && csvTarget != "-")
        out << "merged " << parts.size() << " parts (" << merged.result.flights.size() << " flights) into " << output
            << "\n";
    return kExitOk;
}

}  // namespace

int runCampaign(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << withAirOptionsHelp(kCampaignHelp);
        return kExitOk;
    }
    if (!args.empty() && args[0] == "merge") return runMerge(args, out);

    std::string projectPath, jsonTarget, csvTarget, jsonlTarget, value, planners, detectionSpec, allocation;
    bool resume = false, allFlights = true;
    ModeOptions modes;
    campaign::CampaignSettings settings;
    bool haveTimes = false, haveSamples = false, haveCapacity = false;
    AirOptions air;
    std::string windSpeeds, windDirections, turbulenceLevels, windSpeedBins;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeAirOption(args, i, air)) {
        } else if (takeValue(args, i, "--wind-speeds", value)) {
            windSpeeds = value;
        } else if (takeValue(args, i, "--wind-directions", value)) {
            windDirections = value;
        } else if (takeValue(args, i, "--turbulence-levels", value)) {
            turbulenceLevels = value;
        } else if (takeValue(args, i, "--wind-speed-bins", value)) {
            windSpeedBins = value;
        } else if (takeValue(args, i, "--planners", value)) {
            planners = value;
        } else if (modes.take(args, i)) {
        } else if (takeValue(args, i, "--times", value)) {
            settings.times = parseCount(value, "--times");
            haveTimes = true;
        } else if (takeValue(args, i, "--samples", value)) {
            settings.samples = parseCount(value, "--samples");
            haveSamples = true;
        } else if (takeValue(args, i, "--seed", value)) {
            if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 19)
                throw UsageError{"--seed needs a whole number >= 0, got '" + value + "'"};
            settings.seed = std::strtoull(value.c_str(), nullptr, 10);
        } else if (args[i] == "--ideal-detection") {
            detectionSpec = "ideal";
        } else if (takeValue(args, i, "--detection", value)) {
            detectionSpec = value;
        } else if (takeValue(args, i, "--allocation", value)) {
            allocation = value;
        } else if (takeValue(args, i, "--contingency", value)) {
            settings.contingency.mode = parseContingencyMode(value, "--contingency");
        } else if (takeValue(args, i, "--contingency-latency", value)) {
            settings.contingency.latency_s = parseReal(value, "--contingency-latency");
            validateContingencyFlightSettings(settings.contingency, "--contingency-latency");
        } else if (takeValue(args, i, "--contingency-step", value)) {
            settings.contingency.treeStep_s = parseReal(value, "--contingency-step");
            if (!(settings.contingency.treeStep_s >= 1e-3))
                throw ValidationError("--contingency-step", "must be at least 0.001 s, got " + value);
        } else if (takeValue(args, i, "--contingency-join", value)) {
            settings.contingency.treeJoin = parseTreeJoin(value, "--contingency-join");
        } else if (args[i] == "--keep-ready-plan") {
            settings.contingency.keepReadyPlan = true;
        } else if (takeValue(args, i, "--branches", value)) {
            planning::parseBranchKinds(value, "--branches", settings.contingency.branch);
        } else if (takeValue(args, i, "--stop-stretch", value)) {
            settings.contingency.branch.stopStretch = parseStopStretch(value);
        } else if (takeValue(args, i, "--continue-pace", value)) {
            settings.contingency.branch.continuePace = planning::continuePaceFromName(value, "--continue-pace");
        } else if (takeValue(args, i, "--jobs", value)) {
            settings.threads = parseCount(value, "--jobs");
            if (settings.threads > campaign::kMaxCampaignThreads)
                throw ValidationError(
                    "--jobs", "must be 1.." + std::to_string(campaign::kMaxCampaignThreads) + " threads, got " + value);
        } else if (takeValue(args, i, "--shard", value)) {
            std::tie(settings.shardIndex, settings.shardCount) = parseShard(value);
        } else if (takeValue(args, i, "--capacity", value)) {
            const std::vector<std::string> parts = [&] {
                std::vector<std::string> p;
                std::stringstream ss(value);
                std::string item;
                while (std::getline(ss, item, ':')) p.push_back(item);
                return p;
            }();
            if (parts.size() != 3 || parts[0] != "uniform")
                throw UsageError{"--capacity needs uniform:LOW:HIGH (e.g. uniform:0:0.5), got '" + value + "'"};
            settings.capacity.kind = campaign::CapacityDistribution::Kind::Uniform;
            settings.capacity.low = parseReal(parts[1], "--capacity LOW");
            settings.capacity.high = parseReal(parts[2], "--capacity HIGH");
            if (!(settings.capacity.low >= 0 && settings.capacity.low <= settings.capacity.high &&
                  settings.capacity.high <= 1))
                throw UsageError{"--capacity needs 0 <= LOW <= HIGH <= 1, got '" + value + "'"};
            haveCapacity = true;
        } else if (takeValue(args, i, "--degraded-threshold", value)) {
            settings.degradedThreshold_m = parseReal(value, "--degraded-threshold");
            if (!(settings.degradedThreshold_m > 0))
                throw UsageError{"--degraded-threshold needs a positive number of metres, got '" + value + "'"};
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (takeValue(args, i, "--jsonl", value)) {
            jsonlTarget = value;
        } else if (args[i] == "--resume") {
            resume = true;
        } else if (takeValue(args, i, "--flights", value)) {
            if (value != "all" && value != "summary")
                throw UsageError{"--flights must be all or summary, got '" + printableText(value.substr(0, 40)) + "'"};
            allFlights = value == "all";
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    if (resume && jsonlTarget.empty()) throw UsageError{"--resume needs --jsonl FILE (the flights it goes on from)"};
    if (resume && jsonlTarget == "-") throw UsageError{"--resume needs --jsonl naming a file, not standard output"};
    if ((jsonTarget == "-") + (csvTarget == "-") + (jsonlTarget == "-") > 1)
        throw UsageError{"only one of --json, --csv and --jsonl can go to standard output"};
    if (haveTimes && haveSamples) throw UsageError{"--times and --samples exclude each other"};
    if (haveCapacity && !haveSamples) throw UsageError{"--capacity needs --samples (Monte Carlo)"};
    if (settings.contingency.keepReadyPlan && settings.contingency.mode == ContingencyMode::Off)
        throw UsageError{"--keep-ready-plan needs --contingency tree or online"};
    modes.check();
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}, {"--csv", csvTarget}, {"--jsonl", jsonlTarget}});
    settings.sampling = haveSamples ? campaign::Sampling::MonteCarlo : campaign::Sampling::Grid;
    if (!windSpeeds.empty() || !windDirections.empty() || !turbulenceLevels.empty() || !windSpeedBins.empty())
        settings.wind =
            windSweepOptions(windSpeeds, windDirections, turbulenceLevels, windSpeedBins, settings.sampling, air);

    const Project project = loadProject(projectPath);
    const int rotors = project.airframe.rotorCount();
    settings.modes = modes.resolve(rotors);
    if (!detectionSpec.empty())
        settings.detection = sim::parseDetection(detectionSpec, "--detection", planFlightSettings(project).detection);
    if (!allocation.empty()) settings.allocation = sim::parseAllocationMethod(allocation, "--allocation");
    if (air.any()) settings.air = applyAirOptions(air, planFlightSettings(project).air);
    if (settings.sampling == campaign::Sampling::MonteCarlo && project.planner)
        settings.rotorFailureProbability = project.planner->rotorFailureProbability;

    campaign::checkInputs(project, settings);
    // The plans: the stored design, or the design procedure now (as `mavrisk plan`).
    std::unique_ptr<StderrProgress> progress = commandProgress("campaign", err);
    const bool designNeeded = !project.design;
    SubProgress designPart(progress.get(), 0.0, designNeeded ? 0.3 : 0.0, "design: ");
    SubProgress flightsPart(progress.get(), designNeeded ? 0.3 : 0.0, 1.0);
    const ProjectDesign design = namingProject(projectPath, [&] { return ensureDesign(project, &designPart); });
    if (!planners.empty() && planners != "all")
        for (const std::string& name : splitList(planners))
            settings.planners.push_back(findPlan(design, name, "--planners").name);

    // Streamed: the files are opened once the campaign is resolved (nothing is written on bad
    // input), a resumed one after its header matched this run's.
    const bool streamed = !jsonlTarget.empty();
    StreamedFile jsonl, csv;
    campaign::CampaignStream stream;
    stream.keepFlights = !streamed || (!jsonTarget.empty() && allFlights);
    stream.onStart = [&](const campaign::CampaignResult& resolved) {
        const nlohmann::json inputs = campaign::campaignInputsJson(project, design.stored, resolved);
        const std::string header = campaign::campaignFlightsHeaderLine(resolved, inputs);
        std::vector<campaign::FlightOutcome> earlier;
        std::size_t keep = 0;
        std::error_code ec;
        if (resume && std::filesystem::is_regular_file(jsonlTarget, ec)) {
            const std::string text = readInputFile(jsonlTarget, "a campaign's streamed flights");
            if (text.find('\n') != std::string::npos) {  // a file cut inside its header starts again
                const campaign::StreamedCampaignPart part = campaign::campaignPartFromJsonLines(text, jsonlTarget);
                const std::string d = campaign::firstDifference(part.part.inputs, inputs, "inputs");
                if (!d.empty() || text.compare(0, header.size(), header) != 0)
                    throw ValidationError(
                        "--resume", jsonlTarget + ": was written by another campaign" +
                                        (d.empty() ? std::string(" (its header differs)") : " (" + d + " differs)") +
                                        "; --resume goes on only with the same inputs");
                earlier = part.part.result.flights;
                keep = part.completeBytes;
            }
        }
        jsonl.open(jsonlTarget, "--jsonl", keep);
        if (keep == 0) jsonl.write(header);
        if (!csvTarget.empty()) {
            csv.open(csvTarget, "--csv", 0);
            std::string text = campaign::campaignCsvHeader(resolved);
            for (const campaign::FlightOutcome& f : earlier) text += campaign::campaignCsvRow(resolved, f);
            csv.write(text);
        }
        return earlier;
    };
    stream.onFlight = [&](const campaign::CampaignResult& r, const campaign::FlightOutcome& f) {
        jsonl.write(campaign::campaignFlightLine(r, f));
        if (csv.isOpen()) csv.write(campaign::campaignCsvRow(r, f));
    };
    const campaign::CampaignResult result =
        campaign::runCampaign(project, *design.design, settings, &flightsPart, streamed ? &stream : nullptr);
    progress.reset();  // the bar's line cleared before the summary
    const nlohmann::json inputs = campaign::campaignInputsJson(project, design.stored, result);
    Outputs outputs(out);
    if (!jsonTarget.empty()) outputs.add(jsonTarget, campaign::campaignJsonText(result, inputs, allFlights));
    if (!csvTarget.empty() && !streamed) outputs.add(csvTarget, campaign::campaignCsv(result));
    outputs.commit();
    if (jsonTarget != "-" && csvTarget != "-" && jsonlTarget != "-") printSummary(result, design.source(), out);
    return kExitOk;
}

}  // namespace mavrisk::cli
