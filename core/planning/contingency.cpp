// Recovery branches and contingency trees (contingency.h).
#include "core/planning/contingency.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/base/errors.h"
#include "core/base/parallel.h"
#include "core/planning/scp_trial.h"

namespace mavrisk::planning {

const char* branchKindName(BranchKind kind) {
    switch (kind) {
        case BranchKind::Continue:
            return "continue";
        case BranchKind::Stop:
            return "stop";
        case BranchKind::None:
            break;
    }
    return "none";
}

BranchKind branchKindFromName(const std::string& name, const std::string& field) {
    for (BranchKind k : {BranchKind::Continue, BranchKind::Stop, BranchKind::None})
        if (name == branchKindName(k)) return k;
    throw ValidationError(field, "must be continue, stop or none, got \"" + name + "\"");
}

const char* continuePaceName(ContinuePace pace) { return pace == ContinuePace::Schedule ? "schedule" : "minimum"; }

ContinuePace continuePaceFromName(const std::string& name, const std::string& field) {
    for (ContinuePace p : {ContinuePace::Minimum, ContinuePace::Schedule})
        if (name == continuePaceName(p)) return p;
    throw ValidationError(field, "must be minimum or schedule, got \"" + name + "\"");
}

std::string branchKindsSpec(const BranchSettings& s) {
    return s.tryContinue && s.tryStop ? "continue,stop" : (s.tryContinue ? "continue" : "stop");
}

void parseBranchKinds(const std::string& spec, const std::string& field, BranchSettings& s) {
    if (spec != "continue,stop" && spec != "continue" && spec != "stop")
        throw ValidationError(field, "must be continue,stop, continue or stop, got \"" + spec + "\"");
    s.tryContinue = spec != "stop";
    s.tryStop = spec != "continue";
}

namespace {

void requirePositiveFinite(double v, const std::string& field, const char* what = "must be positive and finite") {
    if (!(v > 0) || !std::isfinite(v)) throw ValidationError(field, what);
}

std::string join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

}  // namespace

void validateBranchSettings(const BranchSettings& s, const std::string& path) {
    if (!s.tryContinue && !s.tryStop) throw ValidationError(join(path, "branches"), "must allow continue or stop");
    requirePositiveFinite(s.stopMaxDuration_s, join(path, "stop_max_duration"));
    if (s.stopMaxDuration_s < 0.2 || s.stopMaxDuration_s > kMaxMissionTime_s)
        throw ValidationError(join(path, "stop_max_duration"), "must be between 0.2 and 100000 s");
    requirePositiveFinite(s.stopStretch, join(path, "stop_stretch"));
    if (s.stopStretch < 1 || s.stopStretch > 100)
        throw ValidationError(join(path, "stop_stretch"), "must be between 1 and 100");
    requirePositiveFinite(s.continueMaxStretch, join(path, "continue_max_stretch"));
    if (s.continueMaxStretch < 1 || s.continueMaxStretch > 100)
        throw ValidationError(join(path, "continue_max_stretch"), "must be between 1 and 100");
    requirePositiveFinite(s.timeTolerance_s, join(path, "time_tolerance"));
    if (s.timeTolerance_s < 1e-4 || s.timeTolerance_s > 10)
        throw ValidationError(join(path, "time_tolerance"), "must be between 0.0001 and 10 s");
    if (s.maxScpIterations < 1 || s.maxScpIterations > 1000)
        throw ValidationError(join(path, "max_scp_iterations"),
                              "must be in [1, 1000], got " + std::to_string(s.maxScpIterations));
    if (!(s.samplesPerSecond >= 0) || !std::isfinite(s.samplesPerSecond) || s.samplesPerSecond > 1000)
        throw ValidationError(join(path, "samples_per_second"), "must be between 0 (the plan's density) and 1000");
}

void validateContingencySettings(const ContingencySettings& s, const std::string& path) {
    if (!(s.step_s > 0) || !std::isfinite(s.step_s))
        throw ValidationError(join(path, "step"), "must be positive and finite, got " + std::to_string(s.step_s));
    if (s.step_s < 1e-3) throw ValidationError(join(path, "step"), "must be at least 0.001 s");
    if (!(s.detectionDelay_s >= 0) || !std::isfinite(s.detectionDelay_s) || s.detectionDelay_s > kMaxMissionTime_s)
        throw ValidationError(join(path, "detection_delay"), "must be non-negative and finite");
    if (s.threads < 0) throw ValidationError(join(path, "threads"), "must be 0 (every core) or positive");
    validateBranchSettings(s.branch, path);
}

namespace {

// The branch's problem: the plan's airframe and settings on the fault mode's set alone, exact wrench.
PlanningContext branchContext(const PlanningContext& nominal, const Plan& plan, const ModeSet& mode,
                              const FlatOutputSample& start, bool restAtEnd, const BranchSettings& bs) {
    PlanningContext c;
    c.airframe = nominal.airframe;
    c.settings = nominal.settings;
    c.settings.wrenchModel = WrenchModel::Exact;
    c.settings.timeSearch.method = TimeSearchSettings::Method::Bisection;
    c.settings.timeSearch.tolerance_s = bs.timeTolerance_s;
    c.settings.scp.maxIterations = bs.maxScpIterations;
    c.healthy = mode;
    c.modes = {mode};
    PlanBoundary b;
    b.start = start;
    b.start.t = 0;
    b.restAtEnd = restAtEnd;
    const double density = bs.samplesPerSecond > 0 ? bs.samplesPerSecond
                                                   : (nominal.settings.samples - 1) / std::max(plan.duration_s, 1e-3);
    b.samplesPerSecond = density;
    c.boundary = b;
    c.mission.bounds = nominal.mission.bounds;
    return c;
}

Waypoint startWaypoint(const FlatOutputSample& start) {
    Waypoint w;
    w.q = start.q;
    w.weight = 0;  // the start is fixed by the boundary; its waypoint only anchors the yaw reference
    w.time_s = 0;
    return w;
}

double minimumMargin(const Plan& plan, const ModeSet& mode) {
    double m = std::numeric_limits<double>::infinity();
    for (const std::vector<double>& row : faultReadiness(plan, {mode}, WrenchModel::Exact))
        for (double v : row) m = std::min(m, v);
    return m;
}

// The continue branch's time. It starts in motion, so stretching the time of the waypoints ahead
// makes it brake as surely as shrinking it makes it hurry: acceptability is not monotone in T. The
// plan's own schedule (T = time left) is tried first; when acceptable it is kept at the schedule
// pace, and at the minimum pace shorter times are bisected down to 0.8 of it (hurrying only gets
// harder there) to 2 % of the time left or the tolerance; when not, the schedule is stretched by the
// factors below and the first acceptable stretch is taken.
// Trials stop at their first acceptable iterate when `untilAcceptable` (as the minimum-time search's).
TimeSearchResult continueSearch(const PlanningContext& c, double left, const BranchSettings& bs, ProgressSink* progress,
                                bool untilAcceptable) {
    TimeSearchResult r;
    const ConstraintSet cs = ripConstraints(c);
    auto trial = [&](double T) {
        throwIfCancelled(progress);
        Plan p = untilAcceptable ? solveExactPlanUntilAcceptable(c, buildPlanModel(c, T), cs) : solvePlan(c, cs, T);
        const bool ok = acceptable(p);
        r.tried.emplace_back(T, ok);
        return std::make_pair(ok, std::move(p));
    };
    auto [ok, plan] = trial(left);
    if (ok) {
        double lo = 0.8 * left, hi = left;
        const double tolerance = std::max(bs.timeTolerance_s, 0.02 * left);
        r.tMin_s = left;
        r.plan = std::move(plan);
        if (bs.continuePace == ContinuePace::Schedule) return r;
        auto [okLo, planLo] = trial(lo);
        if (okLo) {
            r.tMin_s = lo;
            r.plan = std::move(planLo);
            return r;
        }
        while (hi - lo > tolerance) {
            const double mid = 0.5 * (lo + hi);
            auto [okMid, planMid] = trial(mid);
            if (okMid) {
                hi = mid;
                r.tMin_s = mid;
                r.plan = std::move(planMid);
            } else {
                lo = mid;
            }
        }
        return r;
    }
    r.plan = std::move(plan);
    for (double f : {1.25, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0}) {
        if (f > bs.continueMaxStretch + 1e-12) break;
        auto [okF, planF] = trial(f * left);
        r.plan = std::move(planF);
        if (okF) {
            r.tMin_s = f * left;
            return r;
        }
    }
    return r;
}

// The continue search with trials that stop early, its answer then solved in full; should that plan
// not be acceptable, the search again with full trials (as minimumTime on the exact model). At the
// schedule pace the first acceptable trial is the answer, so full trials from the start give the
// same branch without solving its first iterates twice.
TimeSearchResult continueSearch(const PlanningContext& c, double left, const BranchSettings& bs,
                                ProgressSink* progress) {
    if (bs.continuePace == ContinuePace::Schedule) return continueSearch(c, left, bs, progress, false);
    TimeSearchResult r = continueSearch(c, left, bs, progress, true);
    if (!r.tMin_s) return r;
    throwIfCancelled(progress);
    Plan full = solvePlan(c, ripConstraints(c), *r.tMin_s);
    if (acceptable(full)) {
        r.plan = std::move(full);
        return r;
    }
    return continueSearch(c, left, bs, progress, false);
}

std::string lastTrialMessage(const TimeSearchResult& r) {
    if (!r.plan.feasible()) return r.plan.message.empty() ? qpStatusName(r.plan.status) : r.plan.message;
    if (!r.plan.passesWaypoints) return "misses a waypoint by " + std::to_string(r.plan.maxPositionDeviation_m) + " m";
    return "no acceptable plan";
}

}  // namespace

Branch planBranch(const PlanningContext& nominal, const Plan& plan, const ModeSet& mode, double startTime_s,
                  const FlatOutputSample& start, BranchKind kind, const BranchSettings& bs, ProgressSink* progress) {
    validateBranchSettings(bs, "contingency");
    if (kind == BranchKind::None) throw ValidationError("contingency.branch", "a branch is continue or stop");
    if (!plan.trajectory) throw ValidationError("plan", "the plan holds no trajectory");
    const auto clockStart = std::chrono::steady_clock::now();
    Branch b;
    b.startTime_s = startTime_s;
    const double T = plan.duration_s;
    const bool stop = kind == BranchKind::Stop;
    PlanningContext c = branchContext(nominal, plan, mode, start, stop || nominal.settings.restAtEnds, bs);
    c.mission.waypoints.push_back(startWaypoint(start));
    double lo = 0, hi = 0;
    if (stop) {
        Waypoint end = startWaypoint(start);
        end.time_s.reset();
        c.mission.waypoints.back().time_s.reset();
        c.mission.waypoints.push_back(end);
        lo = 0.3;
        hi = bs.stopMaxDuration_s;
    } else {
        const std::vector<double> times = waypointTimes(nominal.mission, T);
        const double left = T - startTime_s;
        for (std::size_t i = 0; i < times.size(); ++i)
            if (times[i] > startTime_s + 1e-9) {
                Waypoint w = nominal.mission.waypoints[i];
                w.time_s = times[i] - startTime_s;
                c.mission.waypoints.push_back(w);
            }
        if (c.mission.waypoints.size() < 2 || !(left > 1e-6)) {
            b.reason = "continue: no waypoint ahead";
            b.solveTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
            return b;
        }
        c.mission.duration_s = left;
    }
    TimeSearchResult r;
    try {
        if (stop) {
            c.settings.timeSearch.min_s = lo;
            c.settings.timeSearch.max_s = hi;
            // The linearised wrench's minimum time (one QP per trial) is the exact search's guess.
            PlanningContext linearised = c;
            linearised.settings.wrenchModel = WrenchModel::Linearised;
            const TimeSearchResult guess = minimumTime(linearised, ripConstraints(linearised), 0, progress, 1);
            r = guess.tMin_s ? minimumTimeNear(c, ripConstraints(c), *guess.tMin_s, progress)
                             : minimumTime(c, ripConstraints(c), 0, progress, 1);
            // A longer brake than the minimum when asked (kept only when acceptable too).
            if (r.tMin_s && bs.stopStretch > 1) {
                const double longer = std::min(hi, bs.stopStretch * *r.tMin_s);
                throwIfCancelled(progress);
                Plan p = solvePlan(c, ripConstraints(c), longer);
                const bool ok = acceptable(p);
                r.tried.emplace_back(longer, ok);
                if (ok) {
                    r.tMin_s = longer;
                    r.plan = std::move(p);
                }
            }
        } else {
            r = continueSearch(c, T - startTime_s, bs, progress);
            hi = bs.continueMaxStretch * (T - startTime_s);
        }
    } catch (const SolverError& e) {
        b.reason = std::string(branchKindName(kind)) + ": " + e.what();
        b.solveTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
        return b;
    }
    b.trials = static_cast<int>(r.tried.size());
    b.solveTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
    if (!r.tMin_s || !acceptable(r.plan) || !r.plan.trajectory) {
        b.reason = std::string(branchKindName(kind)) + ": none up to " + std::to_string(hi) + " s (" +
                   lastTrialMessage(r) + ")";
        return b;
    }
    b.kind = kind;
    b.plan = std::move(r.plan);
    b.duration_s = b.plan.duration_s;
    b.qpIterations = b.plan.iterations;
    b.minMargin = minimumMargin(b.plan, mode);
    b.end = b.plan.trajectory->evaluate(b.duration_s).q;
    return b;
}

Branch planBranch(const PlanningContext& nominal, const Plan& plan, const ModeSet& mode, double startTime_s,
                  const FlatOutputSample& start, const BranchSettings& bs, ProgressSink* progress) {
    validateBranchSettings(bs, "contingency");
    Branch cont, stop;
    if (bs.tryContinue) {
        cont = planBranch(nominal, plan, mode, startTime_s, start, BranchKind::Continue, bs, progress);
        if (cont.exists()) return cont;
    }
    if (bs.tryStop) {
        stop = planBranch(nominal, plan, mode, startTime_s, start, BranchKind::Stop, bs, progress);
        stop.solveTime_s += cont.solveTime_s;
        stop.trials += cont.trials;
        if (stop.exists()) return stop;
    }
    Branch none = bs.tryStop ? stop : cont;
    if (bs.tryContinue && bs.tryStop) none.reason = cont.reason + "; " + stop.reason;
    return none;
}

// --- The tree ---------------------------------------------------------------------------------

bool ContingencyTree::ready() const {
    return std::all_of(cells.begin(), cells.end(), [](const ContingencyCell& c) { return c.branch.exists(); });
}

int ContingencyTree::count(BranchKind kind) const {
    return static_cast<int>(
        std::count_if(cells.begin(), cells.end(), [kind](const ContingencyCell& c) { return c.branch.kind == kind; }));
}

const ContingencyCell* ContingencyTree::cellFor(int mode, double detectionTime_s) const {
    const ContingencyCell* found = nullptr;
    for (const ContingencyCell& c : cells) {
        if (c.mode != mode) continue;
        if (!found || c.detectionTime_s <= detectionTime_s + 1e-9) found = &c;
        if (c.detectionTime_s > detectionTime_s + 1e-9) break;
    }
    return found;
}

const ContingencyCell* ContingencyTree::nextCellFor(int mode, double detectionTime_s) const {
    for (const ContingencyCell& c : cells)
        if (c.mode == mode && c.detectionTime_s >= detectionTime_s - 1e-9) return &c;
    return nullptr;
}

std::vector<double> contingencyFaultTimes(double duration_s, double step_s) {
    std::vector<double> times;
    if (!(step_s > 0)) return times;
    for (long long i = 0;; ++i) {
        const double t = static_cast<double>(i) * step_s;
        if (t >= duration_s - 1e-9) break;
        times.push_back(t);
    }
    return times;
}

ContingencyTree planContingencyTree(const PlanningContext& context, const std::string& planner, const Plan& plan,
                                    const std::vector<ModeSet>& modes, const ContingencySettings& settings,
                                    ProgressSink* progress, TreeScope scope) {
    validateContingencySettings(settings, "contingency");
    if (!plan.trajectory) throw ValidationError("plan", "the plan " + planner + " holds no trajectory");
    const auto clockStart = std::chrono::steady_clock::now();
    ContingencyTree tree;
    tree.planner = planner;
    tree.planDuration_s = plan.duration_s;
    tree.settings = settings;
    for (const ModeSet& m : modes) {
        tree.modes.push_back(m.name);
        tree.faults.push_back(m.fault);
    }
    const std::vector<double> times = contingencyFaultTimes(plan.duration_s, settings.step_s);
    for (std::size_t m = 0; m < modes.size(); ++m)
        for (double t : times) {
            ContingencyCell c;
            c.mode = static_cast<int>(m);
            c.faultTime_s = t;
            c.detectionTime_s = std::min(t + settings.detectionDelay_s, plan.duration_s);
            tree.cells.push_back(c);
        }
    ParallelSettings ps;
    ps.threads = settings.threads;
    ps.itemName = "cell";
    std::atomic<bool> missing{false};
    std::atomic<int> skipped{0};
    parallelFor(tree.cells.size(), ps, progress, [&](std::size_t i, ProgressSink* sink) {
        ContingencyCell& c = tree.cells[i];
        if (scope == TreeScope::UntilMissing && missing.load()) {
            c.branch.startTime_s = c.detectionTime_s;
            c.branch.reason = "not planned: another cell of the tree has no branch";
            skipped.fetch_add(1);
            return;
        }
        const FlatOutputSample start = plan.trajectory->evaluate(c.detectionTime_s);
        c.branch = planBranch(context, plan, modes[static_cast<std::size_t>(c.mode)], c.detectionTime_s, start,
                              settings.branch, sink);
        if (!c.branch.exists()) missing.store(true);
    });
    tree.skipped = skipped.load();
    tree.wallTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
    return tree;
}

}  // namespace mavrisk::planning
