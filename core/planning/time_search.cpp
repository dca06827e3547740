// The minimum-time search over the mission time T.
#include "core/planning/planner.h"

#include <cstdio>

#include <algorithm>
#include <cmath>

namespace mavrisk::planning {

bool acceptable(const Plan& plan) { return plan.feasible() && plan.passesWaypoints; }

TimeSearchResult minimumTime(const PlanningContext& ctx, const ConstraintSet& cs, double lowerBound,
                             ProgressSink* progress) {
    const TimeSearchSettings& ts = ctx.settings.timeSearch;
    TimeSearchResult res;
    // Bisection needs about log2(range / tolerance) + a few bracketing trials.
    const double expectedTrials =
        8.0 + std::log2(std::max(2.0, (ts.max_s - ts.min_s) / std::max(ts.tolerance_s, 1e-6)));
    auto tryTime = [&](double T) {
        throwIfCancelled(progress);
        char stage[48];
        std::snprintf(stage, sizeof stage, "T = %.2f s", T);
        reportProgress(progress, std::min(0.95, static_cast<double>(res.tried.size()) / expectedTrials), stage);
        Plan p = solvePlan(ctx, cs, T);
        const bool ok = acceptable(p);
        res.tried.emplace_back(T, ok);
        return std::make_pair(ok, std::move(p));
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
    // Bisection: bracket [lo, hi] with hi acceptable (found by growing from lo0 by 1.25x).
    auto [okLo, pLo] = tryTime(lo0);
    if (okLo) {
        res.tMin_s = lo0;
        res.plan = std::move(pLo);
        return res;
    }
    double lo = lo0, hi = lo0;
    Plan best;
    bool found = false;
    while (hi < ts.max_s) {
        hi = std::min(ts.max_s, std::max(hi * 1.25, hi + ts.tolerance_s));
        auto [ok, p] = tryTime(hi);
        if (ok) {
            best = std::move(p);
            found = true;
            break;
        }
        lo = hi;
        res.plan = std::move(p);
    }
    if (!found) return res;
    while (hi - lo > ts.tolerance_s) {
        const double mid = 0.5 * (lo + hi);
        auto [ok, p] = tryTime(mid);
        if (ok) {
            hi = mid;
            best = std::move(p);
        } else {
            lo = mid;
        }
    }
    res.tMin_s = hi;
    res.plan = std::move(best);
    return res;
}

}  // namespace mavrisk::planning
