// Geometry optimiser (docs/benchmarks.md): one objective evaluation (hexacopter, every single fault,
// 6-D wrench), target well under 1 ms; a 6-variable optimisation from 16 starts, target < 10 s on
// 2 cores (argument: threads, 1 or 0 = every core).
#include <benchmark/benchmark.h>

#include "core/analysis/airframe.h"
#include "core/optimise/geometry_optimiser.h"

using namespace mavrisk;
using namespace mavrisk::optimise;

namespace {

Airframe paperHexacopter() { return makeSymmetricAirframe(findPreset("hexa-pnpnpn")->spec); }

// The hexacopter with cants of +/-20 deg and radial tilts of 10 deg: a 6-D wrench space, so every
// single fault is a 6-D analysis (five generators, facets, bounded least squares).
void BM_EvaluateHexacopterSingleFaults6d(benchmark::State& state) {
    const Airframe hexa = paperHexacopter();
    std::vector<RotorGeometry> g = rotorGeometries(hexa);
    for (std::size_t k = 0; k < g.size(); ++k) {
        g[k].cant_deg = k % 2 ? -20 : 20;
        g[k].dihedral_deg = 10;
    }
    const Airframe tilted = withRotorGeometries(hexa, g);
    OptimiseSettings s;
    s.vary = {VariableKind::Cant};
    s.controllability.wrench = WrenchModel::Full6D;
    s.fullActuation = true;
    for (auto _ : state) benchmark::DoNotOptimize(evaluateLayout(tilted, s));
    state.SetLabel("6 single faults, 6-D");
}
BENCHMARK(BM_EvaluateHexacopterSingleFaults6d)->Unit(benchmark::kMicrosecond);

// Six variables: the radial tilt of each rotor of the paper's hexacopter, worst single-fault margin
// (4-D), 16 starts of at most 300 evaluations.
void BM_OptimiseHexacopterSixTilts(benchmark::State& state) {
    const Airframe hexa = paperHexacopter();
    OptimiseSettings s;
    s.vary = {VariableKind::Dihedral};
    s.symmetry = Symmetry::None;
    s.starts = 16;
    s.threads = static_cast<int>(state.range(0));
    int evaluations = 0;
    for (auto _ : state) {
        const OptimiseResult r = runGeometryOptimisation(hexa, s);
        evaluations = r.evaluations;
        benchmark::DoNotOptimize(r);
    }
    state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_OptimiseHexacopterSixTilts)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Six variables of the 6-D model: the cant of each rotor, worst single-fault margin.
void BM_OptimiseHexacopterSixCants6d(benchmark::State& state) {
    const Airframe hexa = paperHexacopter();
    OptimiseSettings s;
    s.vary = {VariableKind::Cant};
    s.symmetry = Symmetry::None;
    s.starts = 16;
    s.controllability.wrench = WrenchModel::Full6D;
    s.threads = static_cast<int>(state.range(0));
    int evaluations = 0;
    for (auto _ : state) {
        const OptimiseResult r = runGeometryOptimisation(hexa, s);
        evaluations = r.evaluations;
        benchmark::DoNotOptimize(r);
    }
    state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_OptimiseHexacopterSixCants6d)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
