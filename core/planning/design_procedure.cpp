#include "core/planning/design_procedure.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/analysis/actuation.h"
#include "core/base/errors.h"
#include "core/base/parallel.h"

namespace mavrisk::planning {

namespace {

std::string fmt(double v, int digits = 2) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string timeText(const std::optional<double>& t) { return t ? fmt(*t) + " s" : std::string("none"); }

// Fills violations and readiness of a run against every mode of interest.
void evaluate(const PlanningContext& ctx, PlannerRun& run) {
    run.violations.clear();
    for (const ModeSet& m : ctx.modes)
        run.violations.push_back(countViolations(run.plan, m, ctx.settings.violationTolerance));
    run.readiness = faultReadiness(run.plan, ctx.modes);
    for (WrenchModel model : {WrenchModel::Linearised, WrenchModel::Exact}) {
        const auto map = model == run.plan.wrenchModel ? run.readiness : faultReadiness(run.plan, ctx.modes, model);
        double worst = std::numeric_limits<double>::infinity();
        for (const auto& row : map)
            for (double v : row) worst = std::min(worst, v);
        (model == WrenchModel::Exact ? run.worstMarginExact : run.worstMarginLinearised) = worst;
    }
}

// Progress of tasks running at once on several threads: the outer sink sees the mean of the
// tasks' fractions mapped into [from, to] (monotone, as each task's is), one report at a time.
class ParallelProgress {
public:
    ParallelProgress(ProgressSink* outer, double from, double to, int tasks)
        : outer_(outer), from_(from), to_(to), fractions_(static_cast<std::size_t>(tasks), 0.0) {}
    void report(int task, double fraction, std::string_view stage) {
        if (!outer_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        double& f = fractions_[static_cast<std::size_t>(task)];
        f = std::max(f, fraction);
        double sum = 0;
        for (double v : fractions_) sum += v;
        const double overall = from_ + (to_ - from_) * sum / static_cast<double>(fractions_.size());
        if (overall < reported_) return;
        reported_ = overall;
        outer_->report(overall, stage);
    }
    bool isCancelled() const {
        if (!outer_) return false;
        std::lock_guard<std::mutex> lock(mutex_);
        return outer_->isCancelled();
    }

private:
    ProgressSink* outer_;
    double from_, to_;
    std::vector<double> fractions_;
    double reported_ = 0;
    mutable std::mutex mutex_;
};

class TaskProgress : public ProgressSink {
public:
    TaskProgress(ParallelProgress& shared, int task) : shared_(shared), task_(task) {}
    void report(double fraction, std::string_view stage) override { shared_.report(task_, fraction, stage); }
    bool isCancelled() const override { return shared_.isCancelled(); }

private:
    ParallelProgress& shared_;
    int task_;
};

// Runs task(i, progress) for i in [0, count) on up to `threads` threads. Each task writes only its
// own result, so the results do not depend on the thread count or the schedule; the exception of
// the first failed task (in task order) is rethrown after all have stopped.
template <class Task>
void runTasks(int count, int threads, ProgressSink* progress, double from, double to, Task&& task) {
    ParallelProgress shared(progress, from, to, count);
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
    std::atomic<int> next{0};
    auto worker = [&] {
        for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
            try {
                TaskProgress sink(shared, i);
                task(i, progress ? &sink : nullptr);
            } catch (...) {
                errors[static_cast<std::size_t>(i)] = std::current_exception();
            }
        }
    };
    JoiningThreads pool;  // joined on every path; fewer threads when the system has no more
    for (int t = 1; t < std::min(threads, count); ++t)
        if (!pool.start(worker)) break;
    worker();
    pool.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

PlannerRun searchedRun(const PlanningContext& ctx, const std::string& name, const ConstraintSet& cs, double lower,
                       ProgressSink* progress, const std::string& label, double from, double to, int threads = 1,
                       const ContingencyRequirement* requirement = nullptr) {
    PlannerRun run;
    run.name = name;
    run.searched = true;
    run.facetsPerSample = static_cast<int>(cs.facets.size());
    // With the requirement the plain search takes a small share of the step: trees cost far more.
    const double plainTo = requirement ? from + 0.1 * (to - from) : to;
    SubProgress stepProgress(progress, from, plainTo, label + ": ");
    const auto clockStart = std::chrono::steady_clock::now();
    TimeSearchResult r = minimumTime(ctx, cs, lower, progress ? &stepProgress : nullptr, threads);
    const double plainWall = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
    run.tMin_s = r.tMin_s;
    run.plan = std::move(r.plan);
    if (requirement) {
        SubProgress treeProgress(progress, plainTo, to, label + " contingency: ");
        r.plan = run.plan;
        ContingencySearch c =
            searchContingencyTime(ctx, name, cs, r, *requirement, run.plan, progress ? &treeProgress : nullptr);
        c.plainWallTime_s = plainWall;
        if (c.status == ContingencySearch::Status::Ready) run.tMin_s = c.tMin_s;
        run.contingency = std::move(c);
    }
    evaluate(ctx, run);
    return run;
}

std::string contingencySummary(const PlannerRun& r) {
    const ContingencySearch& c = *r.contingency;
    std::ostringstream os;
    os << r.name << " contingency-ready (every mode of interest x fault times every " << fmt(c.step_s)
       << " s, detection " << c.detection << ", delay " << fmt(c.detectionDelay_s, 3) << " s: " << c.delaySource
       << "): ";
    switch (c.status) {
        case ContingencySearch::Status::Ready:
            os << "T_min = " << timeText(c.tMin_s) << " against " << timeText(c.plainTMin_s) << " without (+"
               << fmt(c.cost_s()) << " s)";
            break;
        case ContingencySearch::Status::NoCompleteTree:
            os << "no time up to the search limit has a complete tree (T_min without: " << timeText(c.plainTMin_s)
               << "; the plan stays there)";
            break;
        case ContingencySearch::Status::NoPlan:
            os << "no plan to branch from";
            break;
    }
    os << "; " << c.trees << " tree(s), " << c.cellsPlanned << " branch(es) planned, " << fmt(c.wallTime_s, 1) << " s";
    return os.str();
}

PlannerRun fixedRun(const PlanningContext& ctx, const PlanModel& model, const std::string& name,
                    const ConstraintSet& cs) {
    PlannerRun run;
    run.name = name;
    run.facetsPerSample = static_cast<int>(cs.facets.size());
    run.plan = solvePlan(ctx, model, cs);
    evaluate(ctx, run);
    return run;
}

ConstraintSet rspConstraints(const PlanningContext& ctx, const std::vector<std::vector<int>>& selected) {
    ConstraintSet cs = ripConstraints(ctx);
    for (std::size_t m = 0; m < ctx.modes.size(); ++m) cs.add(ctx.modes[m], static_cast<int>(m), selected[m]);
    return cs;
}

std::string rcpName(const PlanningContext& ctx, const std::vector<int>& modes) {
    std::string s = "RCP ";
    for (std::size_t i = 0; i < modes.size(); ++i)
        s += (i ? "+" : "") + ctx.modes[static_cast<std::size_t>(modes[i])].name;
    return s;
}

std::string runSummary(const PlannerRun& r) {
    std::ostringstream os;
    os << r.name << ": ";
    if (r.searched) os << "T_min = " << timeText(r.tMin_s) << ", ";
    os << "at T = " << fmt(r.plan.duration_s) << " s " << (r.plan.feasible() ? "feasible" : qpStatusName(r.plan.status))
       << ", e_R = " << fmt(r.plan.eR_m, 4) << " m, max deviation " << fmt(r.plan.maxPositionDeviation_m, 4) << " m";
    if (r.plan.wrenchModel == WrenchModel::Exact)
        os << ", SCP " << r.plan.scp.iterations << " iteration(s), " << r.plan.scp.stopReason
           << ", largest exact violation " << fmt(r.plan.scp.maxExactViolation, 7);
    if (!r.plan.feasible() && !r.plan.message.empty()) os << " (" << r.plan.message << ")";
    return os.str();
}

}  // namespace

double modeProbability(const FaultCase& mode, const std::vector<double>& p) {
    double prob = 1;
    for (std::size_t r = 0; r < p.size(); ++r) {
        bool failed = false;
        for (const RotorFault& rf : mode.faults) failed = failed || rf.rotor == static_cast<int>(r);
        prob *= failed ? p[r] : 1.0 - p[r];
    }
    return prob;
}

DesignResult runDesignProcedure(const Airframe& airframe, const Mission& mission, const PlannerSettings& settings,
                                const DesignSettings& design, ProgressSink* progress) {
    DesignResult out;
    if (design.rspStarMaxRounds < 1) throw ValidationError("planner.rsp_star_max_rounds", "must be at least 1");
    if (design.fixedTime_s && !(*design.fixedTime_s > 0))
        throw ValidationError("time", "the mission time must be positive, got " + std::to_string(*design.fixedTime_s));
    if (design.fixedTime_s) requireMissionTime(*design.fixedTime_s, "time");
    const ContingencyRequirement* requirement =
        design.requireContingency.enabled ? &design.requireContingency : nullptr;
    if (requirement) validateContingencyRequirement(*requirement, "planner.require_contingency");

    // (a) Modes of interest, optionally filtered by their probability.
    std::vector<FaultCase> modes;
    std::vector<double> probabilities;
    const auto& p = design.rotorFailureProbability;
    if (!p.empty() && static_cast<int>(p.size()) != airframe.rotorCount())
        throw ValidationError("planner.rotor_failure_probability",
                              "needs one probability per rotor (" + std::to_string(airframe.rotorCount()) + ")");
    for (double pi : p)
        if (!(pi >= 0 && pi <= 1))
            throw ValidationError("planner.rotor_failure_probability", "entries must be in [0, 1]");
    for (const FaultCase& f : design.modes) {
        const double prob = modeProbability(f, p);
        if (prob < design.minimumModeProbability) {
            out.droppedModes.push_back(f.name());
            continue;
        }
        modes.push_back(f);
        probabilities.push_back(prob);
    }
    const PlanningContext ctx = makePlanningContext(airframe, mission, settings, modes);
    out.wrenchModel = settings.wrenchModel;
    out.aerodynamics = settings.aerodynamics;
    out.healthyFacets = static_cast<int>(ctx.healthy.set.facets.size());
    for (std::size_t i = 0; i < ctx.modes.size(); ++i)
        out.modes.push_back({ctx.modes[i].name, probabilities[i], static_cast<int>(ctx.modes[i].set.facets.size()),
                             ctx.modes[i].set.dimension, ctx.modes[i].set.signedDistance(hoverWrench(airframe))});
    {
        std::ostringstream os;
        os << "(a) " << ctx.modes.size() << " fault mode(s) of interest, wrench model "
           << wrenchModelName(settings.wrenchModel);
        if (settings.aerodynamics.enabled) {
            os << " with drag (air density " << settings.aerodynamics.airDensity_kgpm3 << " kg/m^3, ";
            if (settings.aerodynamics.designWinds_mps.empty()) os << "calm air";
            for (std::size_t i = 0; i < settings.aerodynamics.designWinds_mps.size(); ++i) {
                const Eigen::Vector3d& w = settings.aerodynamics.designWinds_mps[i];
                os << (i == 0 ? "design wind(s) " : ", ") << "[" << w[0] << ", " << w[1] << ", " << w[2] << "]";
            }
            if (!settings.aerodynamics.designWinds_mps.empty()) os << " m/s";
            os << ")";
            if (settings.wrenchModel == WrenchModel::Linearised)
                os << " -- the linearised model does not see the drag: its inequalities, violations and readiness "
                      "are the vacuum's (only the exact wrench of each sample is in the air)";
        }
        os << ":";
        for (const ModeInfo& m : out.modes) os << " " << m.name << " (" << m.facets << " facets)";
        if (!out.droppedModes.empty()) os << "; dropped as improbable: " << out.droppedModes.size();
        for (const ModeInfo& m : out.modes)
            if (m.hoverMargin < 0)
                os << "; " << m.name << " cannot hold hover (margin " << fmt(m.hoverMargin, 4)
                   << "): no mission starting and ending at rest stays inside its set";
        out.steps.push_back(os.str());
    }
    const int M = static_cast<int>(ctx.modes.size());
    if (design.threads < 0)
        throw ValidationError("threads",
                              "must be 0 (all hardware threads) or positive, got " + std::to_string(design.threads));
    const int threads =
        design.threads > 0 ? design.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const double units = 4.0 + (design.runRcp ? M + 1 : 0);
    double done = 0;
    double stepFrom = 0, stepTo = 0;  // the current step's share of the job
    auto step = [&](const std::string& stage) {
        throwIfCancelled(progress);
        stepFrom = std::min(1.0, done / units);
        stepTo = std::min(1.0, (done + 1) / units);
        reportProgress(progress, stepFrom, stage);
        done += 1;
    };

    const ConstraintSet rip = ripConstraints(ctx);
    if (!design.fixedTime_s) {
        // (b) RIP minimum time.
        step("(b) RIP minimum time");
        out.rip = searchedRun(ctx, "RIP", rip, 0, progress, "(b) RIP", stepFrom, stepTo, threads, requirement);
        out.steps.push_back("(b) " + runSummary(out.rip));
        if (out.rip.contingency) out.steps.push_back("(b) " + contingencySummary(out.rip));
        if (!out.rip.tMin_s)
            // The project's settings leave no feasible mission time: an error of the input (exit 1
            // in the CLI), named by the field to change.
            throw ValidationError("planner.time_search.max",
                                  "step (b): the RIP planner finds no plan passing the waypoints up to " +
                                      fmt(settings.timeSearch.max_s) +
                                      " s; raise planner.time_search.max or the tolerance");
        // The plain RIP time bounds the other searches from below (their constraint sets contain
        // RIP's); the mission time starts from RIP's minimum time, contingency-ready when required.
        const double tRip = out.rip.contingency ? *out.rip.contingency->plainTMin_s : *out.rip.tMin_s;
        // (c) RCP minimum time per mode (their constraint sets contain RIP's: search from T_RIP).
        out.missionTime_s = *out.rip.tMin_s;
        if (design.runRcp) {
            // The per-mode searches and the one over all modes at once are independent: run together.
            const bool intersection = design.runRcpIntersection && M > 1;
            const int tasks = M + (intersection ? 1 : 0);
            std::vector<int> all(static_cast<std::size_t>(M));
            for (int m = 0; m < M; ++m) all[static_cast<std::size_t>(m)] = m;
            std::vector<PlannerRun> runs(static_cast<std::size_t>(tasks));
            throwIfCancelled(progress);
            const double from = std::min(1.0, done / units), to = std::min(1.0, (done + tasks) / units);
            reportProgress(progress, from, "(c) RCP minimum times");
            runTasks(tasks, threads, progress, from, to, [&](int i, ProgressSink* sink) {
                const std::vector<int> set = i < M ? std::vector<int>{i} : all;
                const std::string name = rcpName(ctx, set);
                const std::string label = i < M ? "(c) " + name : std::string("(c) RCP over all modes");
                runs[static_cast<std::size_t>(i)] =
                    searchedRun(ctx, name, rcpConstraints(ctx, set), tRip, sink, label, 0, 1);
            });
            done += tasks;
            for (int m = 0; m < M; ++m) {
                out.rcp.push_back(std::move(runs[static_cast<std::size_t>(m)]));
                out.steps.push_back("(c) " + runSummary(out.rcp.back()));
                if (out.rcp.back().tMin_s) out.missionTime_s = std::max(out.missionTime_s, *out.rcp.back().tMin_s);
            }
            if (intersection) {
                out.rcpIntersection = std::move(runs.back());
                out.steps.push_back("(c) intersection of all mode sets: " + runSummary(*out.rcpIntersection) +
                                    (out.rcpIntersection->tMin_s ? " (so not infeasible for every T)" : ""));
            }
        }
        // (d) The mission time: the largest minimum time found.
        out.steps.push_back("(d) mission time T_d = " + fmt(out.missionTime_s) + " s");
    } else {
        out.missionTime_s = *design.fixedTime_s;
        out.steps.push_back("(b)-(d) skipped: fixed mission time " + fmt(out.missionTime_s) + " s" +
                            (requirement ? " (contingency readiness is required of minimum-time searches only)" : ""));
    }

    // (e) Inequalities of each mode violated by the RIP plan at T_d.
    step("(e) RIP violations at T_d");
    const PlanModel modelD = buildPlanModel(ctx, out.missionTime_s);
    const PlannerRun ripD = fixedRun(ctx, modelD, "RIP", rip);
    // A fixed time has no step (b): RIP is the plan at that time (not searched, no minimum time), so
    // the result holds a real plan there and stores in a form that loads.
    if (design.fixedTime_s) out.rip = ripD;
    out.selected.clear();
    int selectedTotal = 0;
    {
        std::ostringstream os;
        os << "(e) RIP at T_d violates:";
        for (int m = 0; m < M; ++m) {
            const ViolationCount& v = ripD.violations[static_cast<std::size_t>(m)];
            out.selected.push_back(v.facets);
            out.ripAtMissionTime.push_back(v);
            selectedTotal += static_cast<int>(v.facets.size());
            os << " " << ctx.modes[static_cast<std::size_t>(m)].name << ": " << v.facets.size() << " inequalities in "
               << v.pairs << " (sample, inequality) pairs at " << v.samples << " samples;";
        }
        out.steps.push_back(os.str());
    }

    // (f) RSP: healthy set plus the selected inequalities; its minimum time.
    const ConstraintSet rsp = rspConstraints(ctx, out.selected);
    out.comparisonTime_s = out.missionTime_s;
    if (design.runRsp) {
        step("(f) RSP minimum time");
        if (!design.fixedTime_s) {
            const double lower =
                out.rip.contingency ? out.rip.contingency->plainTMin_s.value_or(0) : out.rip.tMin_s.value_or(0);
            out.rsp = searchedRun(ctx, "RSP", rsp, lower, progress, "(f) RSP", stepFrom, stepTo, threads, requirement);
            out.steps.push_back("(f) " + runSummary(*out.rsp) + " with " + std::to_string(selectedTotal) +
                                " selected inequalities");
            if (out.rsp->contingency) out.steps.push_back("(f) " + contingencySummary(*out.rsp));
            if (out.rsp->tMin_s) out.comparisonTime_s = std::max(out.comparisonTime_s, *out.rsp->tMin_s);
        }
    }

    // Comparison of all planners at one time (Tables 9, 11, 13).
    step("comparison at T = " + fmt(out.comparisonTime_s) + " s");
    const PlanModel modelC =
        out.comparisonTime_s == out.missionTime_s ? modelD : buildPlanModel(ctx, out.comparisonTime_s);
    {
        // The planners at the comparison time are independent: run together, kept in this order.
        struct Fixed {
            std::string name;
            ConstraintSet cs;
        };
        std::vector<Fixed> fixed;
        if (out.comparisonTime_s != out.missionTime_s) fixed.push_back({"RIP", rip});
        if (design.runRcp) {
            for (int m = 0; m < M; ++m) fixed.push_back({rcpName(ctx, {m}), rcpConstraints(ctx, {m})});
            if (design.runRcpIntersection && M > 1) {
                std::vector<int> all(static_cast<std::size_t>(M));
                for (int m = 0; m < M; ++m) all[static_cast<std::size_t>(m)] = m;
                fixed.push_back({rcpName(ctx, all), rcpConstraints(ctx, all)});
            }
        }
        if (design.runRsp) fixed.push_back({"RSP", rsp});
        std::vector<PlannerRun> runs(fixed.size());
        runTasks(static_cast<int>(fixed.size()), threads, progress, stepFrom, stepTo, [&](int i, ProgressSink* sink) {
            throwIfCancelled(sink);
            const Fixed& f = fixed[static_cast<std::size_t>(i)];
            runs[static_cast<std::size_t>(i)] = fixedRun(ctx, modelC, f.name, f.cs);
        });
        if (out.comparisonTime_s == out.missionTime_s) out.atComparison.push_back(ripD);
        for (PlannerRun& r : runs) out.atComparison.push_back(std::move(r));
    }

    // RSP*: add what the current plan still violates, re-solve, until clean or out of rounds.
    if (design.runRspStar) {
        std::vector<std::vector<int>> sel = out.selected;
        PlannerRun star = design.runRsp ? out.atComparison.back() : fixedRun(ctx, modelC, "RSP", rsp);
        star.name = "RSP*";
        int total = selectedTotal;
        for (int round = 1; round <= design.rspStarMaxRounds; ++round) {
            step("RSP* round " + std::to_string(round));
            done -= 1;  // rounds share one progress unit
            int added = 0;
            for (int m = 0; m < M; ++m) {
                auto& s = sel[static_cast<std::size_t>(m)];
                for (int f : star.violations[static_cast<std::size_t>(m)].facets)
                    if (std::find(s.begin(), s.end(), f) == s.end()) {
                        s.push_back(f);
                        ++added;
                    }
            }
            int pairs = 0;
            for (const ViolationCount& v : star.violations) pairs += v.pairs;
            if (pairs == 0) {
                out.rspStarClean = star.plan.feasible();
                break;
            }
            if (added == 0) break;  // violations of already imposed inequalities: only tolerance-level
            total += added;
            star = fixedRun(ctx, modelC, "RSP*", rspConstraints(ctx, sel));
            int left = 0;
            for (const ViolationCount& v : star.violations) left += v.pairs;
            out.rspStarRounds.push_back({round, added, total, left, star.plan.feasible()});
            if (!star.plan.feasible()) break;
            if (left == 0) {
                out.rspStarClean = true;
                break;
            }
        }
        std::ostringstream os;
        os << "RSP*: " << out.rspStarRounds.size() << " round(s), " << total << " selected inequalities, "
           << (out.rspStarClean ? "no selected-mode inequality violated" : "residual violations remain (see the table)")
           << "; e_R = " << fmt(star.plan.eR_m, 4) << " m";
        out.steps.push_back(os.str());
        out.atComparison.push_back(std::move(star));
    }
    reportProgress(progress, 1.0, "done");
    return out;
}

std::vector<std::string> comparisonRunNames(const std::vector<std::string>& modeNames) {
    std::vector<std::string> names = {"RIP"};
    std::string all = "RCP ";
    for (std::size_t i = 0; i < modeNames.size(); ++i) {
        names.push_back("RCP " + modeNames[i]);
        all += (i ? "+" : "") + modeNames[i];
    }
    if (modeNames.size() > 1) names.push_back(all);
    names.push_back("RSP");
    names.push_back("RSP*");
    return names;
}

std::optional<Planner> plannerOfRun(const std::string& runName) {
    if (runName.rfind("RCP", 0) == 0) return Planner::Rcp;
    if (runName == "RSP") return Planner::Rsp;
    if (runName == "RSP*") return Planner::RspStar;
    return std::nullopt;
}

std::vector<const PlannerRun*> searchedRuns(const DesignResult& r) {
    std::vector<const PlannerRun*> out;
    if (r.rip.searched) out.push_back(&r.rip);
    for (const PlannerRun& p : r.rcp) out.push_back(&p);
    if (r.rcpIntersection) out.push_back(&*r.rcpIntersection);
    if (r.rsp && r.rsp->searched) out.push_back(&*r.rsp);
    return out;
}

}  // namespace mavrisk::planning
