// Contingency-ready minimum times (design_procedure.h: ContingencyRequirement).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/base/errors.h"
#include "core/planning/design_procedure.h"

namespace mavrisk::planning {

const char* contingencySearchStatusName(ContingencySearch::Status status) {
    switch (status) {
        case ContingencySearch::Status::Ready:
            return "ready";
        case ContingencySearch::Status::NoCompleteTree:
            return "no_complete_tree";
        case ContingencySearch::Status::NoPlan:
            break;
    }
    return "no_plan";
}

ContingencySearch::Status contingencySearchStatusFromName(const std::string& name, const std::string& field) {
    for (ContingencySearch::Status s : {ContingencySearch::Status::Ready, ContingencySearch::Status::NoCompleteTree,
                                        ContingencySearch::Status::NoPlan})
        if (name == contingencySearchStatusName(s)) return s;
    throw ValidationError(field, "must be ready, no_complete_tree or no_plan, got \"" + name + "\"");
}

void validateContingencyRequirement(const ContingencyRequirement& r, const std::string& path) {
    const std::string prefix = path.empty() ? "" : path + ".";
    if (!(r.tolerance_s >= 0) || !std::isfinite(r.tolerance_s) || r.tolerance_s > 100)
        throw ValidationError(prefix + "tolerance", "must be between 0 (the time search's) and 100 s");
    if (r.tolerance_s > 0 && r.tolerance_s < 1e-3)
        throw ValidationError(prefix + "tolerance", "must be at least 0.001 s (or 0: the time search's)");
    validateContingencySettings(r.tree, path);
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ContingencySearch searchContingencyTime(const PlanningContext& ctx, const std::string& planner, const ConstraintSet& cs,
                                        const TimeSearchResult& plain, const ContingencyRequirement& req, Plan& plan,
                                        ProgressSink* progress) {
    validateContingencyRequirement(req, "require_contingency");
    const auto clockStart = std::chrono::steady_clock::now();
    const TimeSearchSettings& ts = ctx.settings.timeSearch;
    ContingencySearch out;
    out.plainTMin_s = plain.tMin_s;
    out.step_s = req.tree.step_s;
    out.tolerance_s = req.tolerance_s > 0 ? req.tolerance_s : ts.tolerance_s;
    out.detection = req.tree.detection;
    if (!plain.tMin_s || !plain.plan.trajectory) {
        out.status = ContingencySearch::Status::NoPlan;
        return out;
    }
    ContingencySettings treeSettings = req.tree;
    if (req.detectionDelay) {
        SubProgress part(progress, 0, 0.05, "detection delay: ");
        const ExpectedDetectionDelay d = req.detectionDelay(planner, plain.plan, progress ? &part : nullptr);
        treeSettings.detectionDelay_s = d.delay_s;
        out.delaySource = d.how;
    } else {
        char text[64];
        std::snprintf(text, sizeof text, "given: %g s", req.tree.detectionDelay_s);
        out.delaySource = text;
    }
    validateContingencySettings(treeSettings, "require_contingency");
    out.detectionDelay_s = treeSettings.detectionDelay_s;

    // The number of trees is not known ahead: each one advances the bar by a share of what is left.
    double fraction = 0.05;
    struct Trial {
        bool complete = false;
        Plan plan;
        std::shared_ptr<const ContingencyTree> tree;
    };
    auto check = [&](double T, const Plan* known) {
        throwIfCancelled(progress);
        char stage[64];
        std::snprintf(stage, sizeof stage, "tree at T = %.2f s", T);
        const double next = fraction + 0.25 * (0.95 - fraction);
        SubProgress part(progress, fraction, next, stage + std::string(": "));
        Trial t;
        t.plan = known ? *known : solvePlan(ctx, cs, T);
        if (acceptable(t.plan) && t.plan.trajectory) {
            // A rejected tree needs only its first cell without a branch; an accepted one is full.
            auto tree = std::make_shared<ContingencyTree>(planContingencyTree(
                ctx, planner, t.plan, ctx.modes, treeSettings, progress ? &part : nullptr, TreeScope::UntilMissing));
            ++out.trees;
            int missing = 0;
            for (const ContingencyCell& c : tree->cells)
                if (!c.branch.exists()) ++missing;
            out.cellsPlanned += static_cast<int>(tree->cells.size()) - tree->skipped;
            if (known) {
                out.cellsAtPlain = static_cast<int>(tree->cells.size());
                out.missingAtPlain = missing - tree->skipped;
            }
            t.complete = tree->ready();
            t.tree = std::move(tree);
        }
        out.tried.emplace_back(T, t.complete);
        fraction = next;
        reportProgress(progress, fraction, stage);
        return t;
    };

    const double tol = out.tolerance_s;
    Trial best = check(*plain.tMin_s, &plain.plan);
    double lo = *plain.tMin_s, hi = lo;
    if (!best.complete) {
        // Grow as the time search brackets (1.25x, at least the tolerance) up to its limit.
        bool found = false;
        while (hi < ts.max_s - 1e-9) {
            lo = hi;
            hi = std::min(ts.max_s, std::max(hi * 1.25, hi + tol));
            Trial t = check(hi, nullptr);
            if (t.complete) {
                best = std::move(t);
                found = true;
                break;
            }
        }
        if (!found) {
            out.status = ContingencySearch::Status::NoCompleteTree;
            out.wallTime_s = secondsSince(clockStart);
            return out;
        }
        while (hi - lo > tol) {
            const double mid = 0.5 * (lo + hi);
            Trial t = check(mid, nullptr);
            if (t.complete) {
                hi = mid;
                best = std::move(t);
            } else {
                lo = mid;
            }
        }
    }
    out.status = ContingencySearch::Status::Ready;
    out.tMin_s = hi;
    out.readyContinue = best.tree->count(BranchKind::Continue);
    out.readyStop = best.tree->count(BranchKind::Stop);
    out.tree = std::move(best.tree);
    plan = std::move(best.plan);
    out.wallTime_s = secondsSince(clockStart);
    reportProgress(progress, 1.0, "contingency-ready");
    return out;
}

}  // namespace mavrisk::planning
