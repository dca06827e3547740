// Simulation speed: simulated seconds per wall-clock second (counter "realtime_x") for the paper's
// octocopter on the Viviani curve at 1 kHz, rotor 3 failing at t = 5 s. Target: >= 1000 with RLS on.
// Run: build/release/tests/bench/bench_simulation --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "core/airframe.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"

using namespace mavrisk;
using namespace mavrisk::sim;

namespace {

void runFlight(benchmark::State& state, bool estimation, AllocationMethod allocation, bool noise) {
    const Airframe airframe = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
    const ReferenceSpec spec;
    const auto reference = makeReference(spec);
    SimulationSettings s;
    s.estimation.enabled = estimation;
    s.allocation = allocation;
    s.faults.push_back({5.0, 2, 0.0});
    if (noise) {
        s.noise.gyro_radps = 0.003;
        s.noise.attitude_rad = 0.002;
        s.noise.position_m = 0.002;
        s.noise.rotorSpeed_radps = 2;
        s.noise.accelerometer_mps2 = 0.05;
    }
    SimulationOptions o;
    o.errorSampleTimes_s = referenceErrorSampleTimes(spec);
    double simulated = 0;
    for (auto _ : state) {
        const SimulationResult r = runSimulation(airframe, *reference, s, o);
        benchmark::DoNotOptimize(r.metrics.rmsPositionError_m);
        simulated += r.metrics.simulatedTime_s;
    }
    state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_OctoVivianiRlsPinv(benchmark::State& s) { runFlight(s, true, AllocationMethod::PseudoInverse, false); }
void BM_OctoVivianiNoEstimation(benchmark::State& s) { runFlight(s, false, AllocationMethod::PseudoInverse, false); }
void BM_OctoVivianiRlsPinvNoise(benchmark::State& s) { runFlight(s, true, AllocationMethod::PseudoInverse, true); }
void BM_OctoVivianiRlsBvls(benchmark::State& s) { runFlight(s, true, AllocationMethod::BoundedLeastSquares, false); }

}  // namespace

BENCHMARK(BM_OctoVivianiRlsPinv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoVivianiNoEstimation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoVivianiRlsPinvNoise)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoVivianiRlsBvls)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
