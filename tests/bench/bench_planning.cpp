// Planner speed. Targets on a 2-core machine: a RIP solve under 20 ms, the whole
// Case 3 procedure under 2 s, cost about linear in N. Results are recorded in docs/benchmarks.md.
#include <benchmark/benchmark.h>
#include <nlopt.h>

#include "core/analysis/airframe.h"
#include "core/planning/design_procedure.h"
#include "tests/bench/nlopt_qp.h"

using namespace mavrisk;
using namespace mavrisk::planning;

namespace {

Airframe octo() { return makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec); }

std::vector<FaultCase> singles(int count) {
    std::vector<FaultCase> m;
    for (int i = 1; i <= count; ++i) m.push_back(parseFaultSpec("M" + std::to_string(i), 8));
    return m;
}

// 16.5 s: just above the RIP minimum time, so healthy constraints are active (the hard case).
constexpr double kTightTime = 16.5;

void BM_RipSolve(benchmark::State& state) {
    PlannerSettings s;
    s.samples = static_cast<int>(state.range(0));
    const PlanningContext ctx = makePlanningContext(octo(), makeVivianiMission(), s, {});
    const ConstraintSet cs = ripConstraints(ctx);
    int iterations = 0;
    for (auto _ : state) {
        const Plan p = solvePlan(ctx, cs, kTightTime);
        iterations = p.iterations;
        benchmark::DoNotOptimize(p.objective);
    }
    state.counters["ipm_iterations"] = iterations;
    state.counters["rows"] = static_cast<double>(s.samples) * static_cast<double>(cs.facets.size());
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_RipSolve)->Arg(100)->Arg(210)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond)->Complexity();

void BM_RcpM1Solve(benchmark::State& state) {
    const PlanningContext ctx = makePlanningContext(octo(), makeVivianiMission(), PlannerSettings{}, singles(1));
    const ConstraintSet cs = rcpConstraints(ctx, {0});
    for (auto _ : state) benchmark::DoNotOptimize(solvePlan(ctx, cs, 17.0).objective);
}
BENCHMARK(BM_RcpM1Solve)->Unit(benchmark::kMillisecond);

// RCP over the intersection of the first k single-fault sets: growth with the number of modes.
void BM_RcpModes(benchmark::State& state) {
    const int k = static_cast<int>(state.range(0));
    const PlanningContext ctx = makePlanningContext(octo(), makeVivianiMission(), PlannerSettings{}, singles(k));
    std::vector<int> all;
    for (int i = 0; i < k; ++i) all.push_back(i);
    const ConstraintSet cs = rcpConstraints(ctx, all);
    for (auto _ : state) benchmark::DoNotOptimize(solvePlan(ctx, cs, 17.0).objective);
    state.counters["inequalities_per_sample"] = static_cast<double>(cs.facets.size());
}
BENCHMARK(BM_RcpModes)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_Case3Procedure(benchmark::State& state) {
    DesignSettings ds;
    ds.modes = singles(8);
    for (auto _ : state) {
        const DesignResult r = runDesignProcedure(octo(), makeVivianiMission(), PlannerSettings{}, ds);
        benchmark::DoNotOptimize(r.comparisonTime_s);
    }
}
BENCHMARK(BM_Case3Procedure)->Unit(benchmark::kMillisecond)->Iterations(3);

// Readiness map of one plan (RIP at 17 s, 8 single faults) on either wrench model: the wrench at
// every sample from the trajectory, then the signed distance to every mode's set (goal:
// exact <= 2x linearised). Arg 0: linearised, 1: exact.
void BM_ReadinessMap(benchmark::State& state) {
    const PlanningContext ctx = makePlanningContext(octo(), makeVivianiMission(), PlannerSettings{}, singles(8));
    const PlanModel model = buildPlanModel(ctx, 17.0);
    Plan plan = solvePlan(ctx, model, ripConstraints(ctx));
    const bool exact = state.range(0) == 1;
    for (auto _ : state) {
        for (std::size_t k = 0; k < plan.samples.size(); ++k) {
            PlanSample& s = plan.samples[k];
            if (exact)
                s.exactWrench = exactFlatWrench(ctx.airframe, plan.trajectory->evaluate(s.t));
            else
                s.linearisedWrench = flatWrench(ctx.airframe, plan.trajectory->evaluate(s.t), model.psiRef[k]);
        }
        const auto map = faultReadiness(plan, ctx.modes, exact ? WrenchModel::Exact : WrenchModel::Linearised);
        benchmark::DoNotOptimize(map.back().back());
    }
}
BENCHMARK(BM_ReadinessMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The design procedure with all single faults (minimum-time searches) on either wrench model
// (goal: exact <= 10x linearised). Reports the SCP iterations per exact solve.
void BM_DesignProcedureModel(benchmark::State& state) {
    DesignSettings ds;
    ds.modes = singles(8);
    PlannerSettings s;
    s.wrenchModel = state.range(0) == 1 ? WrenchModel::Exact : WrenchModel::Linearised;
    for (auto _ : state) {
        const DesignResult r = runDesignProcedure(octo(), makeVivianiMission(), s, ds);
        double iterations = 0, solves = 0;
        for (const PlannerRun& run : r.atComparison) {
            iterations += run.plan.scp.iterations;
            solves += 1;
        }
        state.counters["scp_iterations_per_comparison_solve"] = solves > 0 ? iterations / solves : 0;
        state.counters["comparison_time_s"] = r.comparisonTime_s;
    }
}
BENCHMARK(BM_DesignProcedureModel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same on the moderate mission of docs/findings.md's flight table (Viviani a = 3 m, base height 10 m,
// rest at the ends), args: wrench model (0 linearised, 1 exact), threads of the design procedure.
void BM_DesignProcedureModerate(benchmark::State& state) {
    DesignSettings ds;
    ds.modes = singles(8);
    ds.threads = static_cast<int>(state.range(1));
    PlannerSettings s;
    s.restAtEnds = true;
    s.wrenchModel = state.range(0) == 1 ? WrenchModel::Exact : WrenchModel::Linearised;
    VivianiMissionSettings vm;
    vm.curve.radius_m = 3;
    vm.curve.baseHeight_m = 10;
    const Mission mission = makeVivianiMission(vm);
    for (auto _ : state) {
        const DesignResult r = runDesignProcedure(octo(), mission, s, ds);
        double iterations = 0, solves = 0;
        for (const PlannerRun& run : r.atComparison) {
            iterations += run.plan.scp.iterations;
            solves += 1;
        }
        state.counters["scp_iterations_per_comparison_solve"] = solves > 0 ? iterations / solves : 0;
        state.counters["comparison_time_s"] = r.comparisonTime_s;
    }
}
BENCHMARK(BM_DesignProcedureModerate)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// The speed goal of flight-ready planning: exact-wrench RSP on the default project for all single faults with its
// minimum-time search (steps (a), (b), (d) with T_d = T_min(RIP), (e), (f); no RCP searches, no
// RSP*) against the linearised design procedure (BM_Case3Procedure). Arg: threads (the look-ahead
// bisection of the searches).
void BM_ExactRspMinimumTime(benchmark::State& state) {
    DesignSettings ds;
    ds.modes = singles(8);
    ds.runRcp = false;
    ds.runRcpIntersection = false;
    ds.runRspStar = false;
    ds.threads = static_cast<int>(state.range(0));
    PlannerSettings s;
    s.wrenchModel = WrenchModel::Exact;
    for (auto _ : state) {
        const DesignResult r = runDesignProcedure(octo(), makeVivianiMission(), s, ds);
        if (!r.rsp || !r.rsp->tMin_s) {
            state.SkipWithError("exact RSP found no minimum time");
            break;
        }
        state.counters["rsp_t_min_s"] = *r.rsp->tMin_s;
        state.counters["rip_t_min_s"] = r.rip.tMin_s.value_or(0);
        state.counters["rsp_scp_iterations"] = r.rsp->plan.scp.iterations;
        state.counters["rsp_qp_solves"] = r.rsp->plan.scp.qpSolves;
    }
}
BENCHMARK(BM_ExactRspMinimumTime)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// The same RIP QP through NLopt's dense SLSQP (10 s cap): the measurement behind the solver choice.
void BM_RipSolveNloptSlsqp(benchmark::State& state) {
    PlannerSettings s;
    s.samples = static_cast<int>(state.range(0));
    const PlanningContext ctx = makePlanningContext(octo(), makeVivianiMission(), s, {});
    const PlanModel model = buildPlanModel(ctx, kTightTime);
    StructuredQp qp = model.qp;
    const ConstraintSet cs = ripConstraints(ctx);
    qp.normals.resize(static_cast<Eigen::Index>(cs.facets.size()), 4);
    qp.offsets.resize(static_cast<Eigen::Index>(cs.facets.size()));
    for (std::size_t f = 0; f < cs.facets.size(); ++f) {
        qp.normals.row(static_cast<Eigen::Index>(f)) = cs.facets[f].normal.transpose();
        qp.offsets[static_cast<Eigen::Index>(f)] = cs.facets[f].offset;
    }
    const QpResult ipm = solveStructuredQp(qp);
    double gap = 0;
    for (auto _ : state) {
        const QpResult r = mavrisk::testing::solveStructuredQpWithNlopt(qp, NLOPT_LD_SLSQP, 10.0);
        gap = (r.objective - ipm.objective) / std::abs(ipm.objective);  // objectives include the constant
        state.counters["primal_violation"] = r.kkt.primal;
    }
    state.counters["relative_objective_gap_vs_ipm"] = gap;
}
BENCHMARK(BM_RipSolveNloptSlsqp)->Arg(50)->Arg(210)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
