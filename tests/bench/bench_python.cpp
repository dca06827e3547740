// The C++ side of the Python module's overhead (tests/bench/bench_python.py, docs/benchmarks.md): the
// engine calls `mavrisk.margins` and `mavrisk.simulate` make, without Python.
// - MarginsHexa64: the fault table of all 64 capacity masks (every subset of failed rotors) of the
//   paper's hexacopter PNPNPN, what mavrisk.margins(airframe, masks) computes.
// - Simulate20s: the default octocopter's simulation block (Viviani curve, RLS on) for 20 s with rotor 3
//   failing at 5 s, what mavrisk.simulate(project, faults=["3@5"], duration=20) flies.
// Run: build/release/tests/bench/bench_python --benchmark_repetitions=10
#include <benchmark/benchmark.h>

#include "core/analysis/controllability.h"
#include "core/analysis/faults.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"

using namespace mavrisk;

namespace {

void MarginsHexa64(benchmark::State& state) {
    const Project project = loadProject(MAVRISK_SOURCE_DIR "/projects/hexa-pnpnpn.json");
    std::vector<FaultCase> cases(64);
    for (unsigned mask = 0; mask < 64; ++mask)
        for (int rotor = 0; rotor < 6; ++rotor)
            if (mask & (1u << rotor)) cases[mask].faults.push_back({rotor, 0.0});
    const ControllabilitySettings settings;
    for (auto _ : state) {
        const FaultTable table = analyzeFaultTable(project.airframe, cases, settings);
        benchmark::DoNotOptimize(table.cases.back().margin);
    }
}
BENCHMARK(MarginsHexa64)->Unit(benchmark::kMillisecond);

void Simulate20s(benchmark::State& state) {
    const Project project = loadProject(MAVRISK_SOURCE_DIR "/projects/octo-ppnnppnn.json");
    const sim::SimulationSetup setup = project.simulation.value_or(sim::SimulationSetup{});
    sim::SimulationSettings settings = setup.settings;
    settings.faults = {sim::FaultEvent{5.0, 2, 0.0}};
    settings.duration_s = 20;
    const auto reference = sim::makeReference(setup.reference);
    sim::SimulationOptions options;
    options.errorSampleTimes_s = sim::referenceErrorSampleTimes(setup.reference);
    for (auto _ : state) {
        const sim::SimulationResult r = sim::runSimulation(project.airframe, *reference, settings, options);
        benchmark::DoNotOptimize(r.samples.size());
    }
}
BENCHMARK(Simulate20s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
