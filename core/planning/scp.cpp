// Flight-ready planning: the admissible-set inequalities imposed on the exact flat wrench
// (flat_map.h) by sequential convex programming.
//
// The inequality n . u_exact(x) <= e is not convex in the control points x. Each iteration
// linearises u_exact around the iterate x_k (exactWrenchMap: analytic Jacobian), solves the convex
// QP of eq. (48) with those rows by the structured IPM, restricted to a trust region
// |x - x_k|_inf <= Delta on the control points, with the curvature of the exact wrench weighed by
// the multipliers of the last accepted subproblem added to the QP's objective (a Lagrangian Hessian,
// each sample's share kept to its positive part so that the QP stays convex). Two phases:
//  - while x_k violates an imposed inequality on the exact wrench (beyond violation_tolerance), a
//    step is accepted when it lowers the exact l-inf merit objective + mu max(0, largest exact
//    violation) (mu above twice the sum of the QP's multipliers, so that the penalty is exact) or
//    reaches feasibility; the linear rows are backed off by half the tolerance;
//  - once x_k holds them, only points that hold them too and do not raise the objective are
//    accepted (so whatever stops the loop, the plan is feasible); the back-off never exceeds the
//    iterate's own slack, so x_k is feasible for its subproblem.
// A rejected step gets a second-order correction (each sample's linear model shifted by the
// observed linearisation error at the trial point, re-solved, up to 3 times while it lowers the
// violation), then a backtrack (halving, to 1/64), then Delta shrinks (by 2 after a backtrack, else
// 4); a step that reached Delta doubles it. Start: the linearised plan (the paper's QP), or without
// admissible-set rows when that is infeasible. Stop: converged when feasible and the objective
// changed by less than scp.objective_tolerance on a step inside the trust region or over the last
// three accepted feasible steps; or the iteration limit, a collapsed trust region, a convexified
// problem that is infeasible even without the trust region. A plan whose exact violation is above
// the tolerance at the stop is never returned as feasible: its status is infeasible / not
// converged with the most violated constraint named.
//
// Cost (docs/benchmarks.md): each subproblem starts its QP solver with the wrench rows that can be
// active inside the trust region and are near active at the iterate (instead of all F x N rows),
// and tries the active-set polish on the rows active at the previous subproblem before any
// interior point iteration; both change the cost, not the certified optimum of the subproblem.
// A trial of the minimum-time search (solveExactPlanUntilAcceptable) stops at the first
// acceptable iterate.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "core/base/errors.h"
#include "core/planning/planner.h"
#include "core/planning/qp_warm_start.h"
#include "core/planning/scp_trial.h"

namespace mavrisk::planning {

namespace {

constexpr int kAxes = 4, kPsi = 3;  // the flat outputs x, y, z, psi (as in plan_model.cpp)

// Wrench rows farther than this (relative to 1 + |offset|) from active at the iterate start outside
// the subproblems' working set. Measured (docs/benchmarks.md): 0.05 left out rows the solution
// needed (more working-set rounds), 0.2 kept more rows than needed; both slower than 0.1.
constexpr double kWorkingSetMargin = 0.1;

struct ExactEvaluation {
    double objective = 0;
    double maxViolation = -1e300;  // over imposed facet rows, on the exact wrench
    ConstraintRef worst;
    std::vector<Eigen::Vector4d> wrench;  // per sample and design wind: wind w of sample k at w N + k
    std::string airFailure;               // set when the force balance in the air has no solution
};

ExactEvaluation evaluateExact(const PlanningContext& ctx, const PlanModel& model,
                              const std::vector<ExactFeatureBasis>& bases, const ConstraintSet& cs,
                              const Eigen::VectorXd& x) {
    ExactEvaluation e;
    e.objective = 0.5 * x.dot(model.qp.H * x) + model.qp.g.dot(x) + model.qp.constant;
    const int N = static_cast<int>(model.sampleTimes.size());
    const PlannerAerodynamics& air = ctx.settings.aerodynamics;
    const int W = air.windCount();
    e.wrench.resize(static_cast<std::size_t>(N * W));
    for (int w = 0; w < W; ++w)
        for (int k = 0; k < N; ++k) {
            Eigen::Vector4d u;
            try {
                u = exactFlatState(ctx.airframe, air, bases[static_cast<std::size_t>(k)].sample(x), false, w).wrench;
            } catch (const SolverError& err) {
                // In the air: no attitude and thrust balance the drag at this sample. The point is
                // unusable (infinitely infeasible): a step to it is rejected.
                e.maxViolation = std::numeric_limits<double>::infinity();
                e.worst = {k, 0};
                e.airFailure = err.what();
                return e;
            }
            e.wrench[static_cast<std::size_t>(w * N + k)] = u;
            for (std::size_t f = 0; f < cs.facets.size(); ++f) {
                const double v = cs.facets[f].normal.dot(u) - cs.facets[f].offset;
                if (v > e.maxViolation) {
                    e.maxViolation = v;
                    e.worst = {k, static_cast<int>(f)};
                }
            }
        }
    if (cs.facets.empty()) e.maxViolation = 0;
    return e;
}

// The curvature of the wrench terms of the Lagrangian, sum over samples of lambda_k' N u_k(x), at x,
// as a dense n x n matrix: per sample with a positive multiplier, the Hessian in the sample's
// variables by central differences of the analytic Jacobian, kept to its positive part so that the
// subproblem stays convex.
Eigen::MatrixXd wrenchCurvature(const PlanningContext& ctx, const std::vector<ExactFeatureBasis>& bases,
                                const Eigen::Matrix<double, Eigen::Dynamic, 4>& normals, const Eigen::MatrixXd& lambda,
                                const Eigen::VectorXd& x) {
    const Eigen::Index n = x.size();
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
    const int N = static_cast<int>(bases.size());
    for (Eigen::Index K = 0; K < lambda.cols(); ++K) {
        const Eigen::Vector4d w = normals.transpose() * lambda.col(K).cwiseMax(0.0);
        if (!(w.cwiseAbs().maxCoeff() > 0)) continue;
        const int k = static_cast<int>(K % N), wind = static_cast<int>(K / N);
        const ExactFeatureBasis& b = bases[static_cast<std::size_t>(k)];
        const Eigen::Index m = static_cast<Eigen::Index>(b.vars.size());
        Eigen::MatrixXd Hk(m, m);
        try {
            Eigen::VectorXd y = x;
            for (Eigen::Index j = 0; j < m; ++j) {
                const int v = b.vars[static_cast<std::size_t>(j)];
                const double h = 1e-5 * (1 + std::abs(x[v]));
                y[v] = x[v] + h;
                const Eigen::Matrix<double, 4, Eigen::Dynamic> Gp =
                    exactWrenchMap(ctx.airframe, ctx.settings.aerodynamics, b, y, wind).G;
                y[v] = x[v] - h;
                const Eigen::Matrix<double, 4, Eigen::Dynamic> Gm =
                    exactWrenchMap(ctx.airframe, ctx.settings.aerodynamics, b, y, wind).G;
                y[v] = x[v];
                Hk.col(j) = (Gp - Gm).transpose() * w / (2 * h);
            }
        } catch (const SolverError&) {
            continue;  // no exact wrench in the air near x at this sample: no curvature from it
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Hk + Hk.transpose()));
        const Eigen::MatrixXd Hp =
            es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
        for (Eigen::Index i = 0; i < m; ++i)
            for (Eigen::Index j = 0; j < m; ++j)
                W(b.vars[static_cast<std::size_t>(i)], b.vars[static_cast<std::size_t>(j)]) += Hp(i, j);
    }
    return W;
}

// Whether the plan at x passes the waypoints (the same test as planFromSolution's).
bool passesWaypointsAt(const PlanningContext& ctx, const PlanModel& model, const Eigen::VectorXd& x) {
    std::vector<Eigen::VectorXd> control;
    for (int a = 0; a < kAxes; ++a) control.push_back(model.controlPointsOf(x, a));
    const SplineTrajectory trajectory(model.bases, std::move(control));
    for (std::size_t i = 0; i < ctx.mission.waypoints.size(); ++i) {
        const Waypoint& wp = ctx.mission.waypoints[i];
        if (!(wp.weight > 0)) continue;
        const Eigen::Vector4d q = trajectory.evaluate(model.waypointTimes[i]).q;
        if (!((q.head<3>() - wp.q.head<3>()).norm() <= ctx.settings.waypointTolerance_m) ||
            !(std::abs(q[kPsi] - wp.q[kPsi]) <= ctx.settings.yawTolerance_rad))
            return false;
    }
    return true;
}

Plan solveExact(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs, bool untilAcceptable);

}  // namespace

Plan solveExactPlan(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs) {
    return solveExact(ctx, model, cs, false);
}

Plan solveExactPlanUntilAcceptable(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs) {
    return solveExact(ctx, model, cs, true);
}

namespace {

Plan solveExact(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs, bool untilAcceptable) {
    const ScpSettings& sc = ctx.settings.scp;
    const double tol = ctx.settings.violationTolerance;
    ScpReport rep;
    int ipmIterations = 0;
    const int N = static_cast<int>(model.sampleTimes.size());
    std::vector<ExactFeatureBasis> bases;
    bases.reserve(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) bases.push_back(exactFeatureBasis(model, k));

    // Start: the linearised plan.
    QpResult last = solveStructuredQp(withFacets(model, cs), ctx.settings.qp);
    ++rep.qpSolves;
    ipmIterations += last.iterations;
    if (last.status != QpStatus::Optimal) {
        last = solveStructuredQp(model.qp, ctx.settings.qp);  // bounds only
        ++rep.qpSolves;
        ipmIterations += last.iterations;
    }
    Eigen::VectorXd x = last.x;
    ExactEvaluation cur = evaluateExact(ctx, model, bases, cs, x);
    double mu = 0;
    double delta = sc.trustRadius;
    QpStatus status = QpStatus::NotConverged;
    std::string failure;
    bool done = false;
    if (!cur.airFailure.empty()) {
        // The start has no exact wrench in the air: nothing to linearise. An infeasible plan (so a
        // minimum-time search goes on); its samples carry the vacuum's exact wrench, as it says.
        PlanningContext vacuum = ctx;
        vacuum.settings.aerodynamics = PlannerAerodynamics{};
        Plan plan = planFromSolution(vacuum, model, cs, last, x, WrenchModel::Exact);
        plan.status = QpStatus::Infeasible;
        plan.scp = rep;
        plan.scp.stopReason = "no exact wrench in the air at the start";
        plan.scp.maxExactViolation = cur.maxViolation;
        plan.message = "SCP: no exact wrench in the air at sample " + std::to_string(cur.worst.sample) +
                       " of the start (" + cur.airFailure + "; the samples' exact wrench is the vacuum's)";
        return plan;
    }
    if (cs.facets.empty()) {
        rep.stopReason = "converged (no inequalities imposed)";
        status = last.status;
        done = true;
    }
    const int n = model.qp.variables;
    const Eigen::Index F = static_cast<Eigen::Index>(cs.facets.size());
    // One block of wrench rows per design wind: sample k at wind w is the QP's sample w N + k.
    const int W = ctx.settings.aerodynamics.windCount();
    StructuredQp qp = withFacets(model, cs);
    qp.samples.resize(static_cast<std::size_t>(N * W));
    // Back-off of the linear rows: by half the tolerance while the iterate violates the exact
    // inequalities (so that the iterates approach them from inside); once it holds them, by at most
    // that and never beyond the iterate's own slack on each inequality, so that the iterate itself is
    // feasible for the subproblem: a step then never pays objective to restore a margin, and at a
    // stationary point of the exact problem the subproblem's step is zero.
    auto setBackOff = [&](const ExactEvaluation& e) {
        for (Eigen::Index f = 0; f < F; ++f) {
            double backOff = 0.5 * tol;
            if (e.maxViolation <= tol) {
                double worst = -1e300;
                for (const Eigen::Vector4d& u : e.wrench)
                    worst = std::max(worst, cs.facets[static_cast<std::size_t>(f)].normal.dot(u) -
                                                cs.facets[static_cast<std::size_t>(f)].offset);
                backOff = std::min(backOff, -worst);
            }
            qp.offsets[f] = cs.facets[static_cast<std::size_t>(f)].offset - backOff;
        }
    };
    const std::size_t boundRows = model.qp.rows.size();
    auto setTrustRegion = [&](double radius) {
        qp.rows.resize(boundRows);
        for (int i = 0; i < n; ++i)
            for (int sign : {+1, -1}) qp.rows.push_back({{i}, {static_cast<double>(sign)}, sign * x[i] + radius});
    };
    // A search trial stops at the first acceptable iterate (the start included).
    auto acceptableNow = [&] { return untilAcceptable && cur.maxViolation <= tol && passesWaypointsAt(ctx, model, x); };
    if (!done && acceptableNow()) {
        rep.stopReason = "acceptable (search trial)";
        status = QpStatus::Optimal;
        done = true;
    }
    // The rows active at the last subproblem's solution: the next subproblem (a nearby linearisation
    // or its correction) tries its active-set polish on them first.
    std::vector<int> activeRows;
    auto noteActive = [&](const QpResult& q) {
        if (q.status != QpStatus::Optimal) return;
        activeRows.clear();
        const Eigen::Index rowsF = q.lambdaWrench.rows(), K = q.lambdaWrench.cols();
        for (Eigen::Index k = 0; k < K; ++k)
            for (Eigen::Index f = 0; f < rowsF; ++f)
                if (q.lambdaWrench(f, k) > 0) activeRows.push_back(static_cast<int>(f + rowsF * k));
        for (Eigen::Index i = 0; i < q.lambdaRows.size(); ++i)
            if (q.lambdaRows[i] > 0) activeRows.push_back(static_cast<int>(rowsF * K + i));
    };
    noteActive(last);
    // Multipliers of the wrench rows at the last accepted subproblem (the linearised start's first):
    // the curvature of the exact wrench they weigh enters the next subproblem's objective.
    Eigen::MatrixXd lambda = last.lambdaWrench;
    std::vector<double> feasibleObjectives;  // of the accepted iterates since the last infeasible one
    auto merit = [&](const ExactEvaluation& e) { return e.objective + mu * std::max(0.0, e.maxViolation); };
    while (!done) {
        if (rep.iterations >= sc.maxIterations) {
            rep.stopReason = "iteration limit";
            break;
        }
        ++rep.iterations;
        // Subproblem at x: the exact wrench linearised, within the trust region.
        for (int w = 0; w < W; ++w)
            for (int k = 0; k < N; ++k)
                qp.samples[static_cast<std::size_t>(w * N + k)] =
                    exactWrenchMap(ctx.airframe, ctx.settings.aerodynamics, bases[static_cast<std::size_t>(k)], x, w);
        setBackOff(cur);
        setTrustRegion(delta);
        if (cur.maxViolation <= tol && lambda.rows() == qp.normals.rows() && lambda.size() > 0) {
            // In the feasible phase (never left once entered) the subproblem's objective is eq. (48)'s
            // cost plus 1/2 (x' - x)' W (x' - x), W the curvature of the exact wrench weighed by the
            // multipliers (a Lagrangian Hessian): without it the model is flat along the curved
            // boundary (the cost's smallest eigenvalue ~4e-4 against ~7 for W), every step runs to
            // the trust radius, is pulled back by the correction, and the iterates creep. Not before:
            // there the multipliers push towards feasibility and their curvature (weighed by ~mu)
            // held the restoring steps short and led the iterates to a worse region.
            const Eigen::MatrixXd Wc = wrenchCurvature(ctx, bases, qp.normals, lambda, x);
            qp.H = model.qp.H + Wc;
            qp.g = model.qp.g - Wc * x;
            qp.constant = model.qp.constant + 0.5 * x.dot(Wc * x);
        }
        // The working set of the subproblems: the rows that can be active inside the trust region and
        // are near active at the iterate (the others join if the relaxed solution comes near them;
        // the QP's optimum is the same, its cost is not: the full set has F x N rows, ~40 active).
        auto warmAt = [&](const StructuredQp& q) {
            QpWarmStart w{trustRegionWorkingSet(q, x, delta, kWorkingSetMargin), {}};
            w.activeRows = activeRows;
            return w;
        };
        QpResult r = solveStructuredQp(qp, ctx.settings.qp, warmAt(qp));
        noteActive(r);
        ++rep.qpSolves;
        ipmIterations += r.iterations;
        if (r.status == QpStatus::Infeasible) {
            // Infeasible within the trust region: is the convexified problem infeasible at all?
            qp.rows.resize(boundRows);
            r = solveStructuredQp(qp, ctx.settings.qp);
            ++rep.qpSolves;
            ipmIterations += r.iterations;
            if (r.status == QpStatus::Infeasible) {
                status = QpStatus::Infeasible;
                rep.stopReason = "the problem linearised at the iterate is infeasible";
                ConstraintRef worst = r.mostViolated;  // a wrench row's QP sample is w N + k
                if (worst.sample >= 0) worst.sample %= N;
                failure =
                    "; convexified at the last iterate: " + describeConstraint(ctx, model, cs, worst, r.maxViolation);
                break;
            }
        }
        if (r.status != QpStatus::Optimal) {
            rep.stopReason = std::string("inner QP ") + qpStatusName(r.status);
            break;
        }
        mu = std::max(mu, 2.0 * r.lambdaWrench.cwiseMax(0.0).sum() + 1e-6);
        ExactEvaluation next = evaluateExact(ctx, model, bases, cs, r.x);
        const double phiCur = merit(cur);
        const double stepSize = (r.x - x).cwiseAbs().maxCoeff();
        // Once an iterate holds every imposed inequality on the exact wrench, only exactly feasible
        // points that do not raise the objective are accepted (whatever stops the loop then, the plan
        // is feasible); before that, points that lower the l-inf merit or become feasible.
        const bool feasibleNow = cur.maxViolation <= tol;
        auto better = [&](const ExactEvaluation& e) {
            if (feasibleNow)
                return e.maxViolation <= tol && e.objective <= cur.objective + 1e-12 * (1 + std::abs(cur.objective));
            return merit(e) <= phiCur + 1e-12 * (1 + std::abs(phiCur)) || e.maxViolation <= tol;
        };
        bool accepted = better(next);
        Eigen::MatrixXd lambdaNext = r.lambdaWrench;
        Eigen::VectorXd xNext = r.x;
        // Second-order correction (constraint back-off by the observed linearisation error): the
        // exact wrench at the trial point differs from the linear model by e_k; shift each sample's
        // model by it (same Jacobian) and re-solve, so the rows hold on the exact wrench to second
        // order; repeated while it lowers the violation (at most 3 times).
        StructuredQp soc;
        ExactEvaluation trial = next;
        Eigen::VectorXd xTrial = r.x;
        for (int c = 0; c < 3 && !accepted && trial.airFailure.empty(); ++c) {
            if (c == 0) soc = qp;
            for (int k = 0; k < N * W; ++k) {
                WrenchMap& wm = soc.samples[static_cast<std::size_t>(k)];
                Eigen::VectorXd xv(static_cast<Eigen::Index>(wm.vars.size()));
                for (std::size_t j = 0; j < wm.vars.size(); ++j) xv[static_cast<Eigen::Index>(j)] = xTrial[wm.vars[j]];
                wm.constant += trial.wrench[static_cast<std::size_t>(k)] - (wm.constant + wm.G * xv);
            }
            const QpResult rs = solveStructuredQp(soc, ctx.settings.qp, warmAt(soc));
            noteActive(rs);
            ++rep.qpSolves;
            ipmIterations += rs.iterations;
            if (rs.status != QpStatus::Optimal) break;
            ExactEvaluation e = evaluateExact(ctx, model, bases, cs, rs.x);
            const bool improves = e.maxViolation < trial.maxViolation;
            trial = std::move(e);
            xTrial = rs.x;
            if (better(trial)) {
                next = trial;
                lambdaNext = rs.lambdaWrench;
                xNext = xTrial;
                accepted = true;
                ++rep.corrections;
            }
            if (!improves) break;
        }
        if (accepted) {
            const double change = std::abs(next.objective - cur.objective);
            const bool feasibleNext = next.maxViolation <= tol;
            x = xNext;
            cur = std::move(next);
            last = r;
            lambda = lambdaNext;
            ++rep.acceptedSteps;
            const bool interior = stepSize < 0.99 * delta;
            if (!interior) delta = std::min(2 * delta, sc.maxTrustRadius);
            if (feasibleNext)
                feasibleObjectives.push_back(cur.objective);
            else
                feasibleObjectives.clear();
            // Converged: feasible and the objective settled, either on a step the trust region did not
            // hold, or over the last three accepted feasible steps (held by the trust region, which
            // doubled after each of them: the remaining descent along the curved inequalities is
            // below the tolerance).
            const double objTol = sc.objectiveTolerance * (1 + std::abs(cur.objective));
            const std::size_t h = feasibleObjectives.size();
            const bool settled = (interior && change <= objTol) ||
                                 (h >= 4 && feasibleObjectives[h - 4] - feasibleObjectives[h - 1] <= objTol);
            if (feasibleNext && settled) {
                status = QpStatus::Optimal;
                rep.stopReason = "converged";
                break;
            }
            if (acceptableNow()) {
                status = QpStatus::Optimal;
                rep.stopReason = "acceptable (search trial)";
                break;
            }
        } else {
            // Backtrack along the step (a descent direction of the merit for this mu) before
            // shrinking the trust region.
            bool backtracked = false;
            for (double alpha = 0.5; alpha >= 1.0 / 64; alpha *= 0.5) {
                const Eigen::VectorXd y = x + alpha * (r.x - x);
                ExactEvaluation e = evaluateExact(ctx, model, bases, cs, y);
                const bool lower = feasibleNow ? e.objective < cur.objective - 1e-12 * (1 + std::abs(cur.objective))
                                               : merit(e) < phiCur - 1e-12 * (1 + std::abs(phiCur));
                if (lower && better(e)) {
                    x = y;
                    cur = std::move(e);
                    lambda = r.lambdaWrench;
                    if (cur.maxViolation <= tol)
                        feasibleObjectives.push_back(cur.objective);
                    else
                        feasibleObjectives.clear();
                    ++rep.acceptedSteps;
                    backtracked = true;
                    break;
                }
            }
            if (backtracked && acceptableNow()) {
                status = QpStatus::Optimal;
                rep.stopReason = "acceptable (search trial)";
                break;
            }
            delta = std::min(delta, stepSize) / (backtracked ? 2 : 4);
            if (delta < sc.minTrustRadius) {
                rep.stopReason = "trust region collapsed";
                break;
            }
        }
    }
    rep.maxExactViolation = cur.maxViolation;
    rep.finalTrustRadius = delta;
    // A feasible point on the exact wrench is a valid plan whatever stopped the loop; the reason says
    // whether it is also (locally) optimal.
    if (status != QpStatus::Infeasible && cur.maxViolation <= tol) status = QpStatus::Optimal;
    if (status == QpStatus::Optimal && cur.maxViolation > tol) status = QpStatus::NotConverged;
    Plan plan = planFromSolution(ctx, model, cs, last, x, WrenchModel::Exact);
    plan.status = status;
    plan.objective = cur.objective;
    plan.iterations = ipmIterations;
    plan.scp = rep;
    std::ostringstream os;
    os << "SCP: " << rep.stopReason << " after " << rep.iterations << " iteration(s), largest exact violation "
       << cur.maxViolation;
    plan.message = os.str();
    if (status != QpStatus::Optimal && !cs.facets.empty())
        plan.message +=
            "; at the last iterate " + describeConstraint(ctx, model, cs, cur.worst, cur.maxViolation) + failure;
    return plan;
}

}  // namespace

}  // namespace mavrisk::planning
