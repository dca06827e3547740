// Layout search (docs/benchmarks.md): every distinct spin string of an octocopter (18 classes of the
// 256 strings) scored with faults up to order 2 (37 cases each), target < 1 s. Argument: threads
// (1, or 0 = every core).
#include <benchmark/benchmark.h>

#include "core/search/layout_search.h"

using namespace mavrisk;

namespace {

void BM_SearchOctocopterAllSpins(benchmark::State& state) {
    search::SearchSettings s;
    s.rotorCount = 8;
    s.physics = search::defaultPhysicalParameters(8);
    s.maxFaultOrder = 2;
    s.threads = static_cast<int>(state.range(0));
    std::size_t layouts = 0;
    for (auto _ : state) {
        const search::SearchResult r = search::runLayoutSearch(s);
        layouts = r.candidates.size();
        benchmark::DoNotOptimize(r);
    }
    state.counters["layouts"] = static_cast<double>(layouts);
    state.SetLabel("octocopter, 18 spin classes x 37 fault cases");
}
BENCHMARK(BM_SearchOctocopterAllSpins)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// A grid: 12 rotors, 4 cants x 3 dihedrals (12 geometries, 192 classes each on tilted frames, 122
// on planar ones), faults up to order 2.
void BM_SearchDodecaGrid(benchmark::State& state) {
    search::SearchSettings s;
    s.rotorCount = 12;
    s.physics = search::defaultPhysicalParameters(12);
    s.cants_deg = {0, 5, 10, 15};
    s.dihedrals_deg = {0, 3, 6};
    s.threads = static_cast<int>(state.range(0));
    std::size_t layouts = 0;
    for (auto _ : state) {
        const search::SearchResult r = search::runLayoutSearch(s);
        layouts = r.candidates.size();
        benchmark::DoNotOptimize(r);
    }
    state.counters["layouts"] = static_cast<double>(layouts);
}
BENCHMARK(BM_SearchDodecaGrid)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
