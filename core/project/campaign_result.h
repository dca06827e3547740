#pragma once
// What a fault campaign is and what it found: its settings, the outcome of each flight, and the
// aggregates per plan and mode with Wilson 95 % intervals. The project stores a campaign's result
// (core/project/campaign_json.h); core/campaign runs one.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/faults.h"
#include "core/project/contingency_settings.h"
#include "core/sim/simulation.h"

namespace mavrisk::campaign {

enum class Sampling {
    Grid,        // every mode x K fault times t_j = (j + 1/2) T / K over the plan's duration T
    MonteCarlo,  // N draws: mode by the FMEA probabilities, time uniform over [0, T), capacities
};
const char* samplingName(Sampling s);  // "grid" | "monte-carlo"

// Remaining capacity of each faulted rotor in a Monte Carlo draw.
struct CapacityDistribution {
    enum class Kind {
        Mode,     // the mode's own capacities (0: failed)
        Uniform,  // uniform in [low, high] per faulted rotor
    };
    Kind kind = Kind::Mode;
    double low = 0, high = 0;
};

// Bounds of a campaign's counts (the CLI's options and the files' fields alike; docs/cli.md).
constexpr int kMaxCampaignCount = 100000000;  // fault times per mode (--times), flights per plan (--samples)
constexpr int kMaxShards = 999999999;         // N of --shard i/N
constexpr int kMaxCampaignThreads = 1024;     // --jobs
constexpr int kMaxWindValues = 100;           // entries of a wind dimension's list, speed bins

// Wind as campaign dimensions. Every flight's steady wind is horizontal, of a speed towards a
// direction (degrees counter-clockwise from {g}'s +x: 0 blows towards +x (east), 90 towards +y
// (north)), with turbulence of one intensity or none; the flight's aerodynamics are on. Grid: every
// combination of the lists, each with every mode and fault time. Monte Carlo: each draw takes a
// speed and a direction uniform in their ranges and a turbulence uniform over the list, from the
// campaign's seed (its own stream: the fault draws are those of the same campaign without wind).
// A turbulent flight's turbulence seed comes from the campaign's seed and the flight's number.
struct WindSweep {
    std::vector<double> speeds_mps;                        // grid: the speeds [m/s], each in [0, 50], distinct
    std::vector<double> directions_deg{0.0};               // grid: the directions [deg], each in [0, 360), distinct
    double speedLow_mps = 0, speedHigh_mps = 0;            // Monte Carlo: speed range [m/s]
    double directionLow_deg = 0, directionHigh_deg = 360;  // Monte Carlo: direction range [deg]
    int speedBins = 1;  // Monte Carlo: rows of the per-wind tables, equal parts of the speed range
    // Both: turbulence intensities, none for calm air; distinct.
    std::vector<std::optional<sim::TurbulenceIntensity>> turbulence{std::nullopt};
    bool operator==(const WindSweep&) const = default;
};
const char* turbulenceLevelName(const std::optional<sim::TurbulenceIntensity>& level);  // "none" | "light" ...
std::optional<sim::TurbulenceIntensity> parseTurbulenceLevel(const std::string& name, const std::string& field);

// One row of the per-wind tables: a speed (grid: low == high) or a bin of the Monte Carlo range
// [low, high) (the last bin closed), with one turbulence level; directions pooled.
struct WindClass {
    double speedLow_mps = 0, speedHigh_mps = 0;
    std::optional<sim::TurbulenceIntensity> turbulence;
};
// Speed-major, turbulence-minor, in the sweep's order (grid) or the bins' (Monte Carlo).
std::vector<WindClass> windClasses(const WindSweep& sweep, Sampling sampling);
// The class of a flight's wind; -1 when no class holds it.
int windClassOf(const WindSweep& sweep, Sampling sampling, double speed_mps,
                const std::optional<sim::TurbulenceIntensity>& turbulence);

// The wind one flight met.
struct FlightWind {
    double speed_mps = 0, direction_deg = 0;
    std::optional<sim::TurbulenceIntensity> turbulence;
    std::uint64_t turbulenceSeed = 0;  // meaningful when turbulent
    bool operator==(const FlightWind&) const = default;
};
// `air` with the flight's wind: aerodynamics on, the steady wind replaced by the horizontal one,
// turbulence of the flight's level (seeded) or none; gusts and density kept.
sim::AerodynamicsSettings withFlightWind(sim::AerodynamicsSettings air, const FlightWind& wind);

struct CampaignSettings {
    std::vector<std::string> planners;  // comparison runs to fly ("RIP", "RCP M1", ...); empty: all with a plan
    std::vector<FaultCase> modes;       // modes tried; empty: the design's modes of interest
    Sampling sampling = Sampling::Grid;
    int times = 50;   // grid: fault times per mode (K >= 1)
    int samples = 0;  // Monte Carlo: flights per plan (N >= 1)
    // Monte Carlo mode weights, one per rotor (the planner block's FMEA probabilities): P(F) =
    // prod_{i in F} p_i prod_{j not in F} (1 - p_j), normalised over `modes`; empty: uniform.
    std::vector<double> rotorFailureProbability;
    CapacityDistribution capacity;
    std::uint64_t seed = 1;  // Monte Carlo draws and the sensor-noise seed of every flight
    // Fault detection of every flight (sim/fault_detection.h); none: the plan-flight default (rls
    // when the simulation block estimates). "ideal" tells the controller the true capacities at the
    // fault time (estimation bypassed).
    std::optional<sim::DetectionSettings> detection;
    std::optional<sim::AllocationMethod> allocation;  // none: the plan-flight default (prioritised)
    std::optional<sim::AerodynamicsSettings> air;     // none: the simulation block's
    std::optional<WindSweep> wind;                    // none: every flight in the air of `air`
    double degradedThreshold_m = 1.0;                 // max tracking error after the fault above this: degraded
    // At each detection switch to a recovery branch (core/project/contingency_flight.h); off: fly on.
    ContingencyFlightSettings contingency;
    int threads = 0;  // 0: every core
    int shardIndex = 0, shardCount = 1;
};

// Survived: flew to the end within the degraded threshold of its reference (with contingency: the
// mission completed on the plan or a continue branch); Stopped (contingency): a stop branch's hold
// reached and held, within kStoppedDistance_m of its point at under kStoppedSpeed_mps at the end.
enum class Outcome { Survived, Degraded, Crashed, Stopped };
const char* outcomeName(Outcome o);  // "survived" | "degraded" | "crashed" | "stopped"
constexpr double kStoppedDistance_m = 1.0, kStoppedSpeed_mps = 0.5;

struct FlightOutcome {
    std::size_t index = 0;           // in the whole campaign's enumeration
    int plan = 0;                    // into CampaignResult::plans
    int mode = 0;                    // into CampaignResult::modes
    int windClass = 0;               // into CampaignResult::winds (0 without a wind sweep)
    std::optional<FlightWind> wind;  // with a wind sweep
    double faultTime_s = 0;
    std::vector<double> capacities;  // remaining capacity of each faulted rotor (the mode's order)
    std::uint64_t noiseSeed = 0;
    Outcome outcome = Outcome::Survived;
    std::string crashReason;     // crashReasonName(); empty unless crashed
    double crashTime_s = 0;      // valid when crashed
    double rmsErrorAfter_m = 0;  // position error over the output samples from the fault time on
    double maxErrorAfter_m = 0;
    std::optional<double> thetaSettling_s;  // faulted rotors' theta_hat within 5 % (none: never or no RLS)
    double margin = 0;  // readiness margin of that fault at the fault time (interpolated between samples)
    // Contingency on: the flight switched to a recovery branch (the supervisor had one at the detection).
    std::optional<bool> branch;
};

// Successes out of trials with the Wilson score interval at 95 % (z = 1.959964).
struct Proportion {
    int successes = 0, trials = 0;
    double fraction = 0, low = 0, high = 0;
};
Proportion wilson(int successes, int trials);

struct OutcomeCounts {
    int flights = 0, survived = 0, degraded = 0, crashed = 0, stopped = 0;
    Proportion survival;  // (survived + stopped) / flights
};

// "Readiness margin >= 0" (predicted survivable) against "survived".
struct Confusion {
    int truePositive = 0;   // margin >= 0, survived
    int falsePositive = 0;  // margin >= 0, not survived
    int falseNegative = 0;  // margin < 0, survived
    int trueNegative = 0;   // margin < 0, not survived
};

struct PlanSummary {
    std::string planner;
    double duration_s = 0;
    std::vector<OutcomeCounts> perMode;  // CampaignResult::modes order
    std::vector<OutcomeCounts> perWind;  // CampaignResult::winds order (empty without a wind sweep)
    OutcomeCounts overall;
    Confusion confusion;
    Confusion branchConfusion;  // contingency on: "a branch existed" (as margin >= 0 above) against survived
};

struct CampaignResult {
    CampaignSettings settings;           // as run (modes and planners resolved)
    std::vector<std::string> modes;      // names of settings.modes
    std::vector<WindClass> winds;        // windClasses of settings.wind (empty without one)
    std::vector<PlanSummary> plans;      // aggregates over `flights`
    std::size_t totalFlights = 0;        // of the whole campaign (every shard)
    std::vector<FlightOutcome> flights;  // this shard's, by index
    sim::SimulationSettings simulation;  // the plan-flight settings every flight starts from
};

// Throws ValidationError naming the field under "wind" ("wind.speeds[1]", "wind.speed_range").
void validateWindSweep(const WindSweep& sweep, Sampling sampling);

// Throws ValidationError naming the field ("times", "shard", "planners", "modes[2]", "mission",
// "wind.speeds[1]").
void validateCampaignSettings(const CampaignSettings& settings, int rotorCount);

// The aggregates of result.plans recomputed from result.flights (after a merge).
void summarise(CampaignResult& result);
// The same one flight at a time: reset, count each flight, then finish (the Wilson intervals).
void resetSummaries(CampaignResult& result);
void countFlight(CampaignResult& result, const FlightOutcome& flight);
void finishSummaries(CampaignResult& result);

}  // namespace mavrisk::campaign
