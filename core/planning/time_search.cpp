// The minimum-time search over the mission time T.
#include "core/base/parallel.h"
#include "core/planning/planner.h"
#include "core/planning/scp_trial.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

namespace mavrisk::planning {

bool acceptable(const Plan& plan) { return plan.feasible() && plan.passesWaypoints; }

namespace {

// Evaluates trial times at once on threads (each writes only its own slot; the first exception in
// slot order is rethrown after all have stopped).
std::vector<std::pair<bool, Plan>> evaluateAll(const PlanningContext& ctx, const ConstraintSet& cs,
                                               const std::vector<double>& times, ProgressSink* progress,
                                               bool untilAcceptable) {
    std::vector<std::pair<bool, Plan>> out(times.size());
    std::vector<std::exception_ptr> errors(times.size());
    auto one = [&](std::size_t i) {
        try {
            throwIfCancelled(progress);
            Plan p = untilAcceptable ? solveExactPlanUntilAcceptable(ctx, buildPlanModel(ctx, times[i]), cs)
                                     : solvePlan(ctx, cs, times[i]);
            const bool ok = acceptable(p);
            out[i] = {ok, std::move(p)};
        } catch (...) {
            errors[i] = std::current_exception();
        }
    };
    JoiningThreads pool;  // joined on every path; a time without a thread is tried here
    for (std::size_t i = 1; i < times.size(); ++i)
        if (!pool.start([&one, i] { one(i); })) one(i);
    if (!times.empty()) one(0);
    pool.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    return out;
}

TimeSearchResult search(const PlanningContext& ctx, const ConstraintSet& cs, double lowerBound, ProgressSink* progress,
                        int threads, bool untilAcceptable, std::optional<double> seed = std::nullopt);

}  // namespace

// On the exact wrench model a trial only decides whether T is acceptable: its SCP stops at the first
// acceptable iterate (solveExactPlanUntilAcceptable; a trial it rejects, the full SCP rejects too),
// and the plan at the minimum time found is then solved in full. Should that full plan not be
// acceptable (an iterate was, the converged plan is not), the search is repeated with full trials,
// as on the linearised model.
namespace {

TimeSearchResult searchExactOrNot(const PlanningContext& ctx, const ConstraintSet& cs, double lowerBound,
                                  ProgressSink* progress, int threads, std::optional<double> seed) {
    if (ctx.settings.wrenchModel != WrenchModel::Exact)
        return search(ctx, cs, lowerBound, progress, threads, false, seed);
    TimeSearchResult r = search(ctx, cs, lowerBound, progress, threads, true, seed);
    if (!r.tMin_s) return r;
    throwIfCancelled(progress);
    Plan full = solvePlan(ctx, cs, *r.tMin_s);
    if (acceptable(full)) {
        r.plan = std::move(full);
        return r;
    }
    return search(ctx, cs, lowerBound, progress, threads, false, seed);
}

}  // namespace

TimeSearchResult minimumTime(const PlanningContext& ctx, const ConstraintSet& cs, double lowerBound,
                             ProgressSink* progress, int threads) {
    return searchExactOrNot(ctx, cs, lowerBound, progress, threads, std::nullopt);
}

TimeSearchResult minimumTimeNear(const PlanningContext& ctx, const ConstraintSet& cs, double seed_s,
                                 ProgressSink* progress) {
    return searchExactOrNot(ctx, cs, 0, progress, 1, seed_s);
}

namespace {

TimeSearchResult search(const PlanningContext& ctx, const ConstraintSet& cs, double lowerBound, ProgressSink* progress,
                        int threads, bool untilAcceptable, std::optional<double> seed) {
    const TimeSearchSettings& ts = ctx.settings.timeSearch;
    TimeSearchResult res;
    threads = std::max(1, threads);
    // Bisection needs about log2(range / tolerance) + a few bracketing trials.
    const double expectedTrials =
        8.0 + std::log2(std::max(2.0, (ts.max_s - ts.min_s) / std::max(ts.tolerance_s, 1e-6)));
    auto record = [&](double T, bool ok) {
        char stage[48];
        std::snprintf(stage, sizeof stage, "T = %.2f s", T);
        reportProgress(progress, std::min(0.95, static_cast<double>(res.tried.size()) / expectedTrials), stage);
        res.tried.emplace_back(T, ok);
    };
    auto tryTime = [&](double T) {
        throwIfCancelled(progress);
        auto r = std::move(evaluateAll(ctx, cs, {T}, progress, untilAcceptable).front());
        record(T, r.first);
        return r;
    };
    const double lo0 = std::max(ts.min_s, lowerBound);
    if (ts.method == TimeSearchSettings::Method::Grid) {
        // T = lo0, lo0 + step, ...: the first acceptable one.
        for (double T = lo0; T <= ts.max_s + 1e-9; T += ts.step_s) {
            auto [ok, p] = tryTime(T);
            if (ok) {
                res.tMin_s = T;
                res.plan = std::move(p);
                return res;
            }
            res.plan = std::move(p);
        }
        return res;
    }
    // Bisection: bracket [lo, hi] with hi acceptable, found by trying lo0 and then growing by 1.25x.
    // With several threads the trials are evaluated ahead (the next times of the growth sequence; the
    // two halves the bisection may go to next) and only those the sequential search would try are
    // used, in its order: the same trials, decisions and result whatever the thread count.
    auto grow = [&](double T) { return std::min(ts.max_s, std::max(T * 1.25, T + ts.tolerance_s)); };
    double lo = lo0, hi = lo0;
    Plan best;
    bool found = false;
    bool first = true;
    if (seed && *seed > lo0 + ts.tolerance_s) {
        // From a guess: its bracket, grown by 1.25x upwards when the guess is not acceptable, shrunk
        // by 1.25x downwards (to min) when it is. Sequential.
        hi = std::min(ts.max_s, *seed);
        auto [ok, p] = tryTime(hi);
        if (ok) {
            best = std::move(p);
            found = true;
            for (;;) {
                lo = std::max(lo0, std::min(hi / 1.25, hi - ts.tolerance_s));
                auto [okLo, pLo] = tryTime(lo);
                if (!okLo) {
                    res.plan = std::move(pLo);
                    break;
                }
                hi = lo;
                best = std::move(pLo);
                if (lo <= lo0) {
                    res.tMin_s = lo0;
                    res.plan = std::move(best);
                    return res;
                }
            }
        } else {
            res.plan = std::move(p);
            lo = hi;
        }
        first = false;
    }
    while (!found && (first || hi < ts.max_s)) {
        std::vector<double> batch;
        double T = hi;
        for (int i = 0; i < threads; ++i) {
            if (!(first && i == 0)) {
                if (T >= ts.max_s) break;
                T = grow(T);
            }
            batch.push_back(T);
        }
        auto results = evaluateAll(ctx, cs, batch, progress, untilAcceptable);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            record(batch[i], results[i].first);
            if (first && i == 0 && results[i].first) {
                res.tMin_s = lo0;
                res.plan = std::move(results[i].second);
                return res;
            }
            hi = batch[i];
            if (results[i].first) {
                best = std::move(results[i].second);
                found = true;
                break;
            }
            lo = hi;
            if (!(first && i == 0)) res.plan = std::move(results[i].second);
        }
        first = false;
    }
    if (!found) return res;
    while (hi - lo > ts.tolerance_s) {
        const double mid = 0.5 * (lo + hi);
        std::vector<double> batch{mid};
        // Ahead: the lower half's midpoint (taken when mid is acceptable), then the upper half's.
        if (0.5 * (hi - lo) > ts.tolerance_s) {
            if (threads >= 2) batch.push_back(0.5 * (lo + mid));
            if (threads >= 3) batch.push_back(0.5 * (mid + hi));
        }
        auto results = evaluateAll(ctx, cs, batch, progress, untilAcceptable);
        auto take = [&](std::size_t i) {
            record(batch[i], results[i].first);
            if (results[i].first) {
                hi = batch[i];
                best = std::move(results[i].second);
            } else {
                lo = batch[i];
            }
        };
        take(0);
        const std::size_t next = results[0].first ? 1 : 2;
        if (next < batch.size() && hi - lo > ts.tolerance_s) take(next);
    }
    res.tMin_s = hi;
    res.plan = std::move(best);
    return res;
}

}  // namespace

}  // namespace mavrisk::planning
