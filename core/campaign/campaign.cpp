#include "core/campaign/campaign.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "core/analysis/admissible_set.h"
#include "core/base/errors.h"
#include "core/base/parallel.h"
#include "core/planning/design_procedure.h"
#include "core/project/contingency_flight.h"
#include "core/project/flight.h"

namespace mavrisk::campaign {

namespace {

// SplitMix64: a small, portable generator (the same stream on every platform and library).
std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
double unit(std::uint64_t& state) { return double(splitmix(state) >> 11) * 0x1.0p-53; }  // [0, 1)
std::uint64_t streamState(std::uint64_t seed, std::uint64_t stream, std::uint64_t purpose) {
    std::uint64_t s = seed;
    const std::uint64_t a = splitmix(s);
    s = a ^ (stream * 0xd1b54a32d192ed03ULL) ^ (purpose * 0x8cb92ba72f3d8dd7ULL);
    splitmix(s);
    return s;
}

// One flight to fly.
struct FlightCase {
    std::size_t index = 0;
    int plan = 0, mode = 0;
    double time_s = 0;
    std::vector<double> capacities;
    std::uint64_t noiseSeed = 0;
    int windClass = 0;
    std::optional<FlightWind> wind;
};

// Readiness margin at time t: the signed distance of the planned wrench to the set, linear
// between the plan's two neighbouring samples (exact at sample times).
double marginAt(const planning::Plan& plan, const AdmissibleSet& set, double t) {
    const auto& s = plan.samples;
    if (s.size() == 1) return set.signedDistance(s.front().wrench);
    auto hi = std::upper_bound(s.begin(), s.end(), t, [](double v, const planning::PlanSample& x) { return v < x.t; });
    if (hi == s.begin()) return set.signedDistance(s.front().wrench);
    if (hi == s.end()) return set.signedDistance(s.back().wrench);
    const auto lo = hi - 1;
    const double d0 = set.signedDistance(lo->wrench), d1 = set.signedDistance(hi->wrench);
    const double w = (t - lo->t) / (hi->t - lo->t);
    return d0 + w * (d1 - d0);
}

}  // namespace

sim::SimulationSettings campaignBaseSettings(const Project& project, const CampaignSettings& settings) {
    sim::SimulationSettings base = planFlightSettings(project);
    if (settings.detection) base.detection = *settings.detection;
    if (settings.allocation) base.allocation = *settings.allocation;
    if (settings.air) base.air = *settings.air;
    return base;
}

PlanFlight campaignCaseFlight(const PlanFlight& plan, const FaultCase& mode, const std::vector<double>& capacities,
                              double faultTime_s, std::uint64_t noiseSeed, const std::optional<FlightWind>& wind) {
    if (capacities.size() != mode.faults.size())
        throw ValidationError("capacity", "needs one capacity per faulted rotor of " + mode.name() + " (" +
                                              std::to_string(mode.faults.size()) + "), got " +
                                              std::to_string(capacities.size()));
    PlanFlight flight = plan;
    for (std::size_t i = 0; i < mode.faults.size(); ++i)
        flight.settings.faults.push_back(
            {.time_s = faultTime_s, .rotor = mode.faults[i].rotor, .capacity = capacities[i]});
    flight.settings.noise.seed = noiseSeed;
    if (wind) flight.settings.air = withFlightWind(flight.settings.air, *wind);
    return flight;
}

PlanFlight campaignCaseFlight(const Project& project, const planning::StoredDesign& design,
                              const CampaignResult& result, const FlightOutcome& f) {
    if (f.plan < 0 || f.plan >= static_cast<int>(result.plans.size()) || f.mode < 0 ||
        f.mode >= static_cast<int>(result.settings.modes.size()))
        throw ValidationError("flight", "flight " + std::to_string(f.index) + " names no plan or mode of the campaign");
    const std::string& name = result.plans[static_cast<std::size_t>(f.plan)].planner;
    const planning::PlannerRun* run = planning::findComparisonRun(design.result, name);
    if (!run || !run->plan.trajectory)
        throw ValidationError("planners", "no planner \"" + name + "\" with a plan in the stored design");
    const PlanFlight plan = planFlight(project, *run, {}, campaignBaseSettings(project, result.settings));
    return campaignCaseFlight(plan, result.settings.modes[static_cast<std::size_t>(f.mode)], f.capacities,
                              f.faultTime_s, f.noiseSeed, f.wind);
}

void judgeFlight(const sim::SimulationResult& r, double threshold, FlightOutcome& o) {
    double sum = 0;
    int n = 0;
    o.maxErrorAfter_m = 0;
    for (const sim::SimulationSample& x : r.samples)
        if (x.t_s >= o.faultTime_s - 1e-9) {
            const double e = x.positionError_m.norm();
            sum += e * e;
            ++n;
            o.maxErrorAfter_m = std::max(o.maxErrorAfter_m, e);
        }
    o.rmsErrorAfter_m = n ? std::sqrt(sum / n) : 0.0;
    o.crashReason.clear();
    o.crashTime_s = 0;
    if (r.crashed) {
        o.outcome = Outcome::Crashed;
        o.crashReason = sim::crashReasonName(r.crashReason);
        o.crashTime_s = r.crashTime_s;
    } else if (!r.switches.empty() && r.switches.back().holdPoint_m && !r.samples.empty()) {
        // A stop branch: stopped when its hold was reached and held at the end.
        const sim::SimulationSample& last = r.samples.back();
        const bool held = (last.position_m - *r.switches.back().holdPoint_m).norm() <= kStoppedDistance_m &&
                          last.worldVelocity_mps.norm() < kStoppedSpeed_mps;
        o.outcome = held ? Outcome::Stopped : Outcome::Degraded;
    } else {
        o.outcome = o.maxErrorAfter_m > threshold ? Outcome::Degraded : Outcome::Survived;
    }
    o.thetaSettling_s.reset();
    for (const sim::FaultSettling& f : r.metrics.settling)
        if (std::abs(f.eventTime_s - o.faultTime_s) < 1e-12 && f.faultedSettled)
            o.thetaSettling_s = f.faultedSettlingTime_s;
}

std::vector<std::vector<double>> planMargins(const Airframe& airframe, const planning::Plan& plan,
                                             const std::vector<FaultCase>& modes) {
    std::vector<AdmissibleSet> sets;
    for (const FaultCase& m : modes) sets.push_back(computeAdmissibleSet(airframe, m.capacity(airframe.capacities())));
    std::vector<std::vector<double>> margins;
    for (const planning::PlanSample& s : plan.samples) {
        std::vector<double> row;
        for (const AdmissibleSet& set : sets) row.push_back(set.signedDistance(s.wrench));
        margins.push_back(std::move(row));
    }
    return margins;
}

void checkInputs(const Project& project, const CampaignSettings& settings) {
    if (!project.mission)
        throw ValidationError("mission",
                              "the project has no mission block: a campaign flies the plans of the "
                              "project's own mission (add one, e.g. in the studio's Mission dock)");
    validateCampaignSettings(settings, project.airframe.rotorCount());
}

CampaignResult runCampaign(const Project& project, const planning::StoredDesign& design,
                           const CampaignSettings& settingsIn, ProgressSink* progress, CampaignStream* stream) {
    const Airframe& airframe = project.airframe;
    const int rotors = airframe.rotorCount();
    checkInputs(project, settingsIn);
    CampaignResult result;
    result.settings = settingsIn;
    CampaignSettings& st = result.settings;
    if (st.modes.empty()) st.modes = design.modes;
    if (st.modes.empty()) throw ValidationError("modes", "none given and the design has no modes of interest");
    validateCampaignSettings(st, rotors);

    // Plans.
    std::vector<const planning::PlannerRun*> runs;
    const auto available = [&] {
        std::string names;
        for (const planning::PlannerRun& r : design.result.atComparison)
            if (r.plan.trajectory) names += (names.empty() ? "" : ", ") + r.name;
        return names.empty() ? std::string("none") : names;
    };
    if (st.planners.empty()) {
        for (const planning::PlannerRun& r : design.result.atComparison)
            if (r.plan.trajectory) {
                runs.push_back(&r);
                st.planners.push_back(r.name);
            }
        if (runs.empty()) throw ValidationError("planners", "the design holds no plan to fly");
    } else {
        for (std::size_t i = 0; i < st.planners.size(); ++i) {
            const planning::PlannerRun* r = planning::findComparisonRun(design.result, st.planners[i]);
            if (!r || !r->plan.trajectory)
                throw ValidationError(
                    "planners[" + std::to_string(i) + "]",
                    "no planner \"" + st.planners[i] + "\" with a plan in the design (planners: " + available() + ")");
            runs.push_back(r);
        }
    }
    for (const planning::PlannerRun* r : runs)
        if (r->plan.samples.empty())
            throw ValidationError("planners", "the plan of " + r->name + " has no samples to take margins from");

    for (const FaultCase& m : st.modes) result.modes.push_back(m.name());
    if (st.wind) result.winds = windClasses(*st.wind, st.sampling);
    for (const planning::PlannerRun* r : runs) {
        PlanSummary p;
        p.planner = r->name;
        p.duration_s = r->plan.duration_s;
        result.plans.push_back(std::move(p));
    }
    // Every flight starts from the plan-flight settings (core/project/flight.h).
    const sim::SimulationSettings base = campaignBaseSettings(project, st);
    result.simulation = base;
    std::vector<PlanFlight> flights;
    for (const planning::PlannerRun* r : runs) flights.push_back(planFlight(project, *r, {}, base));
    // Contingency: a supervisor per plan; the tree mode plans each plan's tree over the modes first.
    const bool trees = st.contingency.mode == ContingencyMode::Tree;
    SubProgress treePart(progress, 0.0, trees ? 0.5 : 0.0, "contingency trees: ");
    SubProgress flightPart(progress, trees ? 0.5 : 0.0, 1.0);
    if (st.contingency.mode != ContingencyMode::Off) {
        if (base.detection.mode == sim::DetectionMode::Estimate)
            throw ValidationError("detection",
                                  "contingency needs a detector that declares faults (rls, ideal or "
                                  "delay:D), got estimate");
        if (st.sampling == Sampling::MonteCarlo && trees)
            throw ValidationError("contingency", "tree needs a grid campaign (the tree's modes are the campaign's)");
        for (std::size_t p = 0; p < runs.size(); ++p) {
            std::shared_ptr<const planning::ContingencyTree> tree =
                trees ? storedTreeFor(project, runs[p]->name, st.modes, st.contingency.treeStep_s,
                                      st.contingency.branch, base.detection)
                      : nullptr;
            if (trees && !tree) {
                ContingencyRequest request;
                request.planners = {runs[p]->name};
                request.modes = st.modes;
                request.detection = base.detection;
                request.tree.step_s = st.contingency.treeStep_s;
                request.tree.branch = st.contingency.branch;
                request.tree.threads = st.threads;
                const double share = 1.0 / static_cast<double>(runs.size());
                SubProgress part(&treePart, share * static_cast<double>(p), share * static_cast<double>(p + 1),
                                 runs[p]->name + ": ");
                tree = std::make_shared<const planning::ContingencyTree>(
                    planContingency(project, design, request, &part).trees.front());
            }
            flights[p].options.supervisor =
                makeContingencySupervisor(project, design, *runs[p], st.contingency, std::move(tree));
        }
    }

    // Enumerate every flight of the campaign; keep this shard's.
    const std::size_t P = runs.size(), M = st.modes.size();
    std::vector<double> weights(M, 1.0);
    if (!st.rotorFailureProbability.empty())
        for (std::size_t m = 0; m < M; ++m)
            weights[m] = planning::modeProbability(st.modes[m], st.rotorFailureProbability);
    double weightSum = 0;
    for (double w : weights) weightSum += w;
    if (st.sampling == Sampling::MonteCarlo && !(weightSum > 0))
        throw ValidationError("rotor_failure_probability", "gives every mode probability 0");

    // Grid wind conditions: every speed x direction x turbulence (one without a sweep).
    struct GridWind {
        double speed_mps = 0, direction_deg = 0;
        std::optional<sim::TurbulenceIntensity> turbulence;
    };
    std::vector<GridWind> gridWinds;
    if (st.wind && st.sampling == Sampling::Grid)
        for (double v : st.wind->speeds_mps)
            for (double d : st.wind->directions_deg)
                for (const auto& level : st.wind->turbulence) gridWinds.push_back({v, d, level});
    const std::size_t perWind = M * static_cast<std::size_t>(st.times);
    const std::size_t perPlan = st.sampling == Sampling::Grid ? perWind * std::max<std::size_t>(1, gridWinds.size())
                                                              : static_cast<std::size_t>(st.samples);
    result.totalFlights = P * perPlan;
    const auto shard = static_cast<std::size_t>(st.shardIndex), shards = static_cast<std::size_t>(st.shardCount);
    // This shard's flights are the indices shard, shard + N, ...: the k-th is made when it is flown,
    // so nothing per flight is held before it flies.
    const std::size_t shardFlights = result.totalFlights > shard ? (result.totalFlights - 1 - shard) / shards + 1 : 0;
    const auto makeCase = [&](std::size_t index) {
        const std::size_t p = index / perPlan, c = index % perPlan;
        const double T = runs[p]->plan.duration_s;
        FlightCase fc;
        fc.index = index;
        fc.plan = static_cast<int>(p);
        // The draws depend on c only: every plan meets the same fault events (common numbers).
        if (st.sampling == Sampling::Grid) {
            const std::size_t m = c % perWind / static_cast<std::size_t>(st.times),
                              j = c % static_cast<std::size_t>(st.times);
            if (!gridWinds.empty()) {
                const GridWind& w = gridWinds[c / perWind];
                fc.wind =
                    FlightWind{.speed_mps = w.speed_mps, .direction_deg = w.direction_deg, .turbulence = w.turbulence};
            }
            fc.mode = static_cast<int>(m);
            fc.time_s = T * (double(j) + 0.5) / st.times;
            for (const RotorFault& f : st.modes[m].faults) fc.capacities.push_back(f.capacity);
        } else {
            std::uint64_t rng = streamState(st.seed, c, 1);
            const double pick = unit(rng) * weightSum;
            std::size_t m = M;
            double acc = 0;
            for (std::size_t i = 0; i < M && m == M; ++i)
                if (pick < (acc += weights[i])) m = i;
            while (m == M || weights[m] <= 0) --m;  // rounding at the top end: the last probable mode
            fc.mode = static_cast<int>(m);
            fc.time_s = T * unit(rng);
            for (const RotorFault& f : st.modes[m].faults)
                fc.capacities.push_back(st.capacity.kind == CapacityDistribution::Kind::Uniform
                                            ? st.capacity.low + (st.capacity.high - st.capacity.low) * unit(rng)
                                            : f.capacity);
        }
        std::uint64_t noise = streamState(st.seed, c, 2);
        fc.noiseSeed = splitmix(noise);
        if (st.wind && st.sampling == Sampling::MonteCarlo) {
            const WindSweep& w = *st.wind;
            std::uint64_t rng = streamState(st.seed, c, 3);
            FlightWind drawn;
            drawn.speed_mps = w.speedLow_mps + (w.speedHigh_mps - w.speedLow_mps) * unit(rng);
            drawn.direction_deg = w.directionLow_deg + (w.directionHigh_deg - w.directionLow_deg) * unit(rng);
            drawn.turbulence = w.turbulence[std::min(w.turbulence.size() - 1,
                                                     static_cast<std::size_t>(unit(rng) * w.turbulence.size()))];
            fc.wind = drawn;
        }
        if (fc.wind) {
            if (fc.wind->turbulence) {
                std::uint64_t turbulence = streamState(st.seed, c, 4);
                fc.wind->turbulenceSeed = splitmix(turbulence);
            }
            fc.windClass = windClassOf(*st.wind, st.sampling, fc.wind->speed_mps, fc.wind->turbulence);
        }
        return fc;
    };

    // Admissible sets of the modes at their own capacities (Monte Carlo draws compute their own).
    std::vector<AdmissibleSet> modeSets;
    for (const FaultCase& m : st.modes)
        modeSets.push_back(computeAdmissibleSet(airframe, m.capacity(airframe.capacities())));

    const auto fly = [&](const FlightCase& fc, ProgressSink* sink) {
        const FaultCase& mode = st.modes[static_cast<std::size_t>(fc.mode)];
        FaultCase drawn = mode;
        for (std::size_t i = 0; i < mode.faults.size(); ++i) drawn.faults[i].capacity = fc.capacities[i];
        const PlanFlight flight = campaignCaseFlight(flights[static_cast<std::size_t>(fc.plan)], mode, fc.capacities,
                                                     fc.time_s, fc.noiseSeed, fc.wind);
        const sim::SimulationResult r = flyPlan(airframe, flight, sink);

        FlightOutcome o;
        o.index = fc.index;
        o.plan = fc.plan;
        o.mode = fc.mode;
        o.faultTime_s = fc.time_s;
        o.capacities = fc.capacities;
        o.noiseSeed = fc.noiseSeed;
        o.windClass = fc.windClass;
        o.wind = fc.wind;
        judgeFlight(r, st.degradedThreshold_m, o);
        if (st.contingency.mode != ContingencyMode::Off) o.branch = !r.switches.empty();
        bool ownCapacities = true;
        for (std::size_t i = 0; i < mode.faults.size(); ++i)
            ownCapacities = ownCapacities && fc.capacities[i] == mode.faults[i].capacity;
        o.margin = ownCapacities
                       ? marginAt(runs[static_cast<std::size_t>(fc.plan)]->plan,
                                  modeSets[static_cast<std::size_t>(fc.mode)], fc.time_s)
                       : marginAt(runs[static_cast<std::size_t>(fc.plan)]->plan,
                                  computeAdmissibleSet(airframe, drawn.capacity(airframe.capacities())), fc.time_s);
        return o;
    };

    throwIfCancelled(progress);
    // Flights flown before (a resumed run): the first of this shard's, in order.
    std::vector<FlightOutcome> earlier =
        stream && stream->onStart ? stream->onStart(result) : std::vector<FlightOutcome>{};
    if (earlier.size() > shardFlights)
        throw ValidationError("flights", std::to_string(earlier.size()) +
                                             " flights given as flown, but the shard has " +
                                             std::to_string(shardFlights));
    for (std::size_t k = 0; k < earlier.size(); ++k)
        if (earlier[k].index != shard + k * shards)
            throw ValidationError("flights[" + std::to_string(k) + "].index",
                                  "is " + std::to_string(earlier[k].index) + ", the shard's flight " +
                                      std::to_string(k) + " is " + std::to_string(shard + k * shards) +
                                      " (flights in order, each once)");
    const bool keep = !stream || stream->keepFlights;
    resetSummaries(result);
    for (const FlightOutcome& f : earlier) countFlight(result, f);
    if (keep) result.flights = std::move(earlier);
    const std::size_t first = keep ? result.flights.size() : earlier.size(), left = shardFlights - first;

    // Flights on a pool. Each is counted, kept and handed to the stream in index order: a flight that
    // ends before an earlier one waits in `finished` (at most the flights that end while the oldest
    // one still flies), so the result and the streamed files do not depend on the threads.
    std::mutex order;
    std::map<std::size_t, FlightOutcome> finished;
    std::size_t next = 0;  // the position (from `first`) to hand over next
    ParallelSettings pool;
    pool.threads = st.threads;
    pool.itemName = "flight";
    parallelFor(left, pool, &flightPart, [&](std::size_t i, ProgressSink* sink) {
        FlightOutcome o = fly(makeCase(shard + (first + i) * shards), sink);
        std::lock_guard lock(order);
        finished.emplace(i, std::move(o));
        for (auto it = finished.find(next); it != finished.end(); it = finished.find(++next)) {
            countFlight(result, it->second);
            if (stream && stream->onFlight) stream->onFlight(result, it->second);
            if (keep) result.flights.push_back(std::move(it->second));
            finished.erase(it);
        }
    });
    finishSummaries(result);
    reportProgress(progress, 1.0, "done");
    return result;
}

}  // namespace mavrisk::campaign
