#include "core/project/campaign_result.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/base/errors.h"

namespace mavrisk::campaign {

const char* samplingName(Sampling s) { return s == Sampling::Grid ? "grid" : "monte-carlo"; }

const char* outcomeName(Outcome o) {
    switch (o) {
        case Outcome::Survived:
            return "survived";
        case Outcome::Degraded:
            return "degraded";
        case Outcome::Crashed:
            return "crashed";
        case Outcome::Stopped:
            return "stopped";
    }
    return "unknown";
}

const char* turbulenceLevelName(const std::optional<sim::TurbulenceIntensity>& level) {
    return level ? sim::turbulenceIntensityName(*level) : "none";
}

std::optional<sim::TurbulenceIntensity> parseTurbulenceLevel(const std::string& name, const std::string& field) {
    if (name == "none") return std::nullopt;
    if (name != "light" && name != "moderate" && name != "severe")
        throw ValidationError(field, "must be none, light, moderate or severe, got \"" + name.substr(0, 40) + "\"");
    return sim::parseTurbulenceIntensity(name, field);
}

std::vector<WindClass> windClasses(const WindSweep& w, Sampling sampling) {
    std::vector<WindClass> classes;
    const auto add = [&](double low, double high) {
        for (const auto& level : w.turbulence) classes.push_back({low, high, level});
    };
    if (sampling == Sampling::Grid) {
        for (double v : w.speeds_mps) add(v, v);
    } else {
        const int bins = std::max(1, w.speedBins);
        const double width = (w.speedHigh_mps - w.speedLow_mps) / bins;
        for (int b = 0; b < bins; ++b)
            add(w.speedLow_mps + b * width, b + 1 == bins ? w.speedHigh_mps : w.speedLow_mps + (b + 1) * width);
    }
    return classes;
}

int windClassOf(const WindSweep& w, Sampling sampling, double speed, const std::optional<sim::TurbulenceIntensity>& t) {
    const auto level = std::find(w.turbulence.begin(), w.turbulence.end(), t);
    if (level == w.turbulence.end()) return -1;
    const int levels = static_cast<int>(w.turbulence.size()), l = static_cast<int>(level - w.turbulence.begin());
    if (sampling == Sampling::Grid) {
        const auto at = std::find(w.speeds_mps.begin(), w.speeds_mps.end(), speed);
        return at == w.speeds_mps.end() ? -1 : static_cast<int>(at - w.speeds_mps.begin()) * levels + l;
    }
    if (!(speed >= w.speedLow_mps && speed <= w.speedHigh_mps)) return -1;
    const int bins = std::max(1, w.speedBins);
    const double span = w.speedHigh_mps - w.speedLow_mps;
    const int b = span > 0 ? std::min(bins - 1, static_cast<int>((speed - w.speedLow_mps) / span * bins)) : 0;
    return b * levels + l;
}

sim::AerodynamicsSettings withFlightWind(sim::AerodynamicsSettings air, const FlightWind& w) {
    constexpr double kDegree = 3.14159265358979323846 / 180;
    air.enabled = true;
    air.wind_mps = {w.speed_mps * std::cos(w.direction_deg * kDegree),
                    w.speed_mps * std::sin(w.direction_deg * kDegree), 0.0};
    air.turbulence = {};
    if (w.turbulence) air.turbulence = {.enabled = true, .intensity = *w.turbulence, .seed = w.turbulenceSeed};
    return air;
}

Proportion wilson(int successes, int trials) {
    Proportion p;
    p.successes = successes;
    p.trials = trials;
    if (trials <= 0) return p;
    constexpr double z = 1.959963984540054;  // 97.5 % quantile of the standard normal
    const double n = trials, f = successes / n, z2 = z * z;
    const double centre = (f + z2 / (2 * n)) / (1 + z2 / n);
    const double half = z / (1 + z2 / n) * std::sqrt(f * (1 - f) / n + z2 / (4 * n * n));
    p.fraction = f;
    p.low = std::max(0.0, centre - half);
    p.high = std::min(1.0, centre + half);
    return p;
}

namespace {

std::string windNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

void validateWindSweep(const WindSweep& w, Sampling sampling) {
    const auto inRange = [](const std::string& field, double v, double low, double high, bool closedTop,
                            const char* unit) {
        if (!(std::isfinite(v) && v >= low && (closedTop ? v <= high : v < high)))
            throw ValidationError(field, "must be in [" + windNumber(low) + ", " + windNumber(high) +
                                             (closedTop ? "] " : ") ") + unit + ", got " + windNumber(v));
    };
    const auto list = [&](const std::vector<double>& values, const std::string& name, double high, bool closedTop,
                          const char* unit) {
        if (values.empty()) throw ValidationError("wind." + name, "needs at least one value");
        if (values.size() > static_cast<std::size_t>(kMaxWindValues))
            throw ValidationError("wind." + name, "holds " + std::to_string(values.size()) + " values, at most " +
                                                      std::to_string(kMaxWindValues));
        for (std::size_t i = 0; i < values.size(); ++i) {
            const std::string field = "wind." + name + "[" + std::to_string(i) + "]";
            inRange(field, values[i], 0, high, closedTop, unit);
            if (std::find(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values[i]) !=
                values.begin() + static_cast<std::ptrdiff_t>(i))
                throw ValidationError(field, "repeats " + windNumber(values[i]) + " (values must be distinct)");
        }
    };
    if (sampling == Sampling::Grid) {
        list(w.speeds_mps, "speeds", sim::kMaxWindSpeed_mps, true, "m/s");
        list(w.directions_deg, "directions", 360, false, "deg");
    } else {
        inRange("wind.speed_range[0]", w.speedLow_mps, 0, sim::kMaxWindSpeed_mps, true, "m/s");
        inRange("wind.speed_range[1]", w.speedHigh_mps, 0, sim::kMaxWindSpeed_mps, true, "m/s");
        if (w.speedLow_mps > w.speedHigh_mps)
            throw ValidationError("wind.speed_range", "needs low <= high, got [" + windNumber(w.speedLow_mps) + ", " +
                                                          windNumber(w.speedHigh_mps) + "]");
        inRange("wind.direction_range[0]", w.directionLow_deg, 0, 360, true, "deg");
        inRange("wind.direction_range[1]", w.directionHigh_deg, 0, 360, true, "deg");
        if (w.directionLow_deg > w.directionHigh_deg)
            throw ValidationError("wind.direction_range", "needs low <= high, got [" + windNumber(w.directionLow_deg) +
                                                              ", " + windNumber(w.directionHigh_deg) + "]");
        if (w.speedBins < 1 || w.speedBins > kMaxWindValues)
            throw ValidationError("wind.speed_bins", "must be 1.." + std::to_string(kMaxWindValues) + ", got " +
                                                         std::to_string(w.speedBins));
    }
    if (w.turbulence.empty()) throw ValidationError("wind.turbulence", "needs at least one level (none for calm air)");
    for (std::size_t i = 0; i < w.turbulence.size(); ++i)
        if (std::find(w.turbulence.begin(), w.turbulence.begin() + static_cast<std::ptrdiff_t>(i), w.turbulence[i]) !=
            w.turbulence.begin() + static_cast<std::ptrdiff_t>(i))
            throw ValidationError("wind.turbulence[" + std::to_string(i) + "]",
                                  std::string("repeats ") + turbulenceLevelName(w.turbulence[i]));
}

void validateCampaignSettings(const CampaignSettings& s, int rotorCount) {
    validateContingencyFlightSettings(s.contingency, "contingency");
    if (!(s.contingency.treeStep_s >= 1e-3) || !std::isfinite(s.contingency.treeStep_s))
        throw ValidationError("contingency.tree_step", "must be at least 0.001 s");
    if (s.sampling == Sampling::Grid && s.times < 1)
        throw ValidationError("times", "must be at least 1 fault time per mode, got " + std::to_string(s.times));
    if (s.sampling == Sampling::MonteCarlo && s.samples < 1)
        throw ValidationError("samples", "must be at least 1 flight per plan, got " + std::to_string(s.samples));
    if (s.shardCount < 1 || s.shardIndex < 0 || s.shardIndex >= s.shardCount)
        throw ValidationError("shard", "must be i/N with 0 <= i < N, got " + std::to_string(s.shardIndex) + "/" +
                                           std::to_string(s.shardCount));
    if (s.threads < 0) throw ValidationError("threads", "must not be negative, got " + std::to_string(s.threads));
    if (!(s.degradedThreshold_m > 0) || !std::isfinite(s.degradedThreshold_m))
        throw ValidationError("degraded_threshold", "must be a positive number of metres");
    for (std::size_t i = 0; i < s.modes.size(); ++i) {
        const std::string field = "modes[" + std::to_string(i) + "]";
        if (s.modes[i].faults.empty()) throw ValidationError(field, "names no faulted rotor");
        for (const RotorFault& f : s.modes[i].faults) {
            if (f.rotor < 0 || f.rotor >= rotorCount)
                throw ValidationError(field, "rotor " + std::to_string(f.rotor + 1) +
                                                 " does not exist (the airframe has " + std::to_string(rotorCount) +
                                                 " rotors, numbered from 1)");
            if (!(f.capacity >= 0 && f.capacity < 1))
                throw ValidationError(field, "a capacity must be in [0, 1), got " + std::to_string(f.capacity));
        }
    }
    if (!s.rotorFailureProbability.empty()) {
        if (static_cast<int>(s.rotorFailureProbability.size()) != rotorCount)
            throw ValidationError("rotor_failure_probability",
                                  "needs one probability per rotor (" + std::to_string(rotorCount) + ")");
        for (double p : s.rotorFailureProbability)
            if (!(p >= 0 && p <= 1)) throw ValidationError("rotor_failure_probability", "entries must be in [0, 1]");
    }
    const CapacityDistribution& c = s.capacity;
    if (c.kind == CapacityDistribution::Kind::Uniform && !(c.low >= 0 && c.low <= c.high && c.high <= 1))
        throw ValidationError("capacity", "a uniform range needs 0 <= low <= high <= 1, got [" + std::to_string(c.low) +
                                              ", " + std::to_string(c.high) + "]");
    if (s.wind) validateWindSweep(*s.wind, s.sampling);
}

void resetSummaries(CampaignResult& r) {
    for (PlanSummary& p : r.plans) {
        p.perMode.assign(r.modes.size(), OutcomeCounts{});
        p.perWind.assign(r.winds.size(), OutcomeCounts{});
        p.overall = {};
        p.confusion = {};
        p.branchConfusion = {};
    }
}

void countFlight(CampaignResult& r, const FlightOutcome& f) {
    const auto count = [](OutcomeCounts& c, Outcome o) {
        ++c.flights;
        c.survived += o == Outcome::Survived;
        c.degraded += o == Outcome::Degraded;
        c.crashed += o == Outcome::Crashed;
        c.stopped += o == Outcome::Stopped;
    };
    PlanSummary& p = r.plans.at(static_cast<std::size_t>(f.plan));
    count(p.perMode.at(static_cast<std::size_t>(f.mode)), f.outcome);
    if (!r.winds.empty()) count(p.perWind.at(static_cast<std::size_t>(f.windClass)), f.outcome);
    count(p.overall, f.outcome);
    const bool ready = f.margin >= 0, survived = f.outcome == Outcome::Survived || f.outcome == Outcome::Stopped;
    (ready ? (survived ? p.confusion.truePositive : p.confusion.falsePositive)
           : (survived ? p.confusion.falseNegative : p.confusion.trueNegative))++;
    if (f.branch)
        (*f.branch ? (survived ? p.branchConfusion.truePositive : p.branchConfusion.falsePositive)
                   : (survived ? p.branchConfusion.falseNegative : p.branchConfusion.trueNegative))++;
}

void finishSummaries(CampaignResult& r) {
    for (PlanSummary& p : r.plans) {
        for (OutcomeCounts& c : p.perMode) c.survival = wilson(c.survived + c.stopped, c.flights);
        for (OutcomeCounts& c : p.perWind) c.survival = wilson(c.survived + c.stopped, c.flights);
        p.overall.survival = wilson(p.overall.survived + p.overall.stopped, p.overall.flights);
    }
}

void summarise(CampaignResult& r) {
    resetSummaries(r);
    for (const FlightOutcome& f : r.flights) countFlight(r, f);
    finishSummaries(r);
}

}  // namespace mavrisk::campaign
