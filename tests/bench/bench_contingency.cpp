// Contingency (docs/benchmarks.md#contingency): one stop branch and one continue branch of the
// default project's plan (median and largest over the single faults at fault times 1 s apart; the
// budget of an on-board replan is a median of 20 ms, at most 100 ms, for a stop branch), the whole
// tree of the plan (8 single faults x 0.25 s grid, target 30 s on 2 cores), and campaign flights
// per minute with online contingency. The plan: the RSP of the project in MAVRISK_BENCH_PROJECT
// (a project file with a stored exact-wrench design, e.g. from `mavrisk plan
// projects/octo-ppnnppnn.json --wrench-model exact --save-results F`), else the default project's
// exact-wrench RIP at 21.64 s (the exact design's comparison time).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>

#include "core/campaign/campaign.h"
#include "core/planning/contingency.h"
#include "core/project/contingency_flight.h"
#include "core/project/project.h"

using namespace mavrisk;

namespace {

struct Fixture {
    Project project;
    planning::StoredDesign design;
    const planning::PlannerRun* run = nullptr;
    planning::PlanningContext context;
};

const Fixture& fixture() {
    static const Fixture f = [] {
        Fixture x;
        const char* path = std::getenv("MAVRISK_BENCH_PROJECT");
        if (path && *path) {
            x.project = loadProject(path);
            x.design = *x.project.design;
            x.run = planning::findComparisonRun(x.design.result, "RSP");
        } else {
            x.project = loadProject(MAVRISK_SOURCE_DIR "/projects/octo-ppnnppnn.json");
            x.design.result.wrenchModel = planning::WrenchModel::Exact;
            const planning::PlanningContext c = designPlanningContext(x.project, x.design);
            planning::PlannerRun run;
            run.name = "RIP";
            run.plan = planning::solvePlan(c, planning::ripConstraints(c), 21.64);
            x.design.result.atComparison = {run};
            x.design.modes = faultCasesOfOrder(8, 1);
        }
        if (!x.run) x.run = &x.design.result.atComparison.front();
        x.project.design = std::make_shared<const planning::StoredDesign>(x.design);
        x.context = designPlanningContext(x.project, x.design);
        return x;
    }();
    return f;
}

// Every single fault at 0.5, 1.5, 2.5, ... s: median and largest wall time of one branch.
void branchTimes(benchmark::State& state, planning::BranchKind kind) {
    const Fixture& f = fixture();
    std::vector<double> ms;
    int found = 0, trials = 0;
    for (auto _ : state) {
        ms.clear();
        found = 0;
        trials = 0;
        for (const FaultCase& m : faultCasesOfOrder(f.project.airframe.rotorCount(), 1)) {
            const planning::ModeSet set = planning::makeModeSet(f.project.airframe, m);
            for (double t = 0.5; t < f.run->plan.duration_s; t += 1.0) {
                const auto start = std::chrono::steady_clock::now();
                const planning::Branch b =
                    planning::planBranch(f.context, f.run->plan, set, t, f.run->plan.trajectory->evaluate(t), kind, {});
                ms.push_back(
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
                found += b.exists();
                trials += b.trials;
            }
        }
    }
    std::sort(ms.begin(), ms.end());
    state.counters["branches"] = static_cast<double>(ms.size());
    state.counters["found"] = found;
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["max_ms"] = ms.back();
    state.counters["trials_mean"] = static_cast<double>(trials) / static_cast<double>(ms.size());
}

void BM_StopBranch(benchmark::State& state) { branchTimes(state, planning::BranchKind::Stop); }
BENCHMARK(BM_StopBranch)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_ContinueBranch(benchmark::State& state) { branchTimes(state, planning::BranchKind::Continue); }
BENCHMARK(BM_ContinueBranch)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The whole tree: every single fault on the 0.25 s grid, ideal detection (argument: threads).
void BM_Tree(benchmark::State& state) {
    const Fixture& f = fixture();
    std::vector<planning::ModeSet> modes;
    for (const FaultCase& m : faultCasesOfOrder(f.project.airframe.rotorCount(), 1))
        modes.push_back(planning::makeModeSet(f.project.airframe, m));
    planning::ContingencySettings s;
    s.threads = static_cast<int>(state.range(0));
    planning::ContingencyTree tree;
    for (auto _ : state) tree = planning::planContingencyTree(f.context, f.run->name, f.run->plan, modes, s);
    state.counters["cells"] = static_cast<double>(tree.cells.size());
    state.counters["continue"] = tree.count(planning::BranchKind::Continue);
    state.counters["stop"] = tree.count(planning::BranchKind::Stop);
    state.counters["none"] = tree.count(planning::BranchKind::None);
}
BENCHMARK(BM_Tree)->Arg(0)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// Campaign flights with online contingency, ideal detection, every single fault at 5 times, on every
// core: flights per minute.
void BM_CampaignOnline(benchmark::State& state) {
    const Fixture& f = fixture();
    campaign::CampaignSettings s;
    s.planners = {f.run->name};
    s.modes = faultCasesOfOrder(f.project.airframe.rotorCount(), 1);
    s.times = 5;
    s.detection = sim::DetectionSettings{.mode = sim::DetectionMode::Ideal};
    s.contingency.mode = ContingencyMode::Online;
    Project p = f.project;
    p.mission = projectMission(p);
    std::size_t flights = 0;
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) flights += campaign::runCampaign(p, f.design, s).flights.size();
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60;
    state.counters["flights_per_min"] = static_cast<double>(flights) / minutes;
}
BENCHMARK(BM_CampaignOnline)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
