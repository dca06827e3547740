// Flight-ready planning: the admissible-set inequalities imposed on the exact flat wrench
// (flat_map.h) by sequential convex programming.
//
// The inequality n . u_exact(x) <= e is not convex in the control points x. Each iteration
// linearises u_exact around the iterate x_k (exactWrenchMap: analytic Jacobian), solves the convex
// QP of eq. (48) with those rows by the structured IPM, restricted to a trust region
// |x - x_k|_inf <= Delta on the control points, and accepts the step when it lowers the exact merit
// objective + mu max(0, largest exact violation) (mu above the sum of the QP's multipliers, so that
// the l-inf penalty is exact). Rejected steps shrink Delta by 4; accepted steps that reach it
// double it. Start: the linearised plan (the paper's QP), or without admissible-set rows when that
// is infeasible. Stop: every imposed inequality holds on the exact wrench within
// violation_tolerance and the objective changed by less than scp.objective_tolerance (converged);
// or the iteration limit, a collapsed trust region, a convexified problem that is infeasible even
// without the trust region. A plan whose exact violation is above the tolerance at the stop is
// never returned as feasible: its status is infeasible / not converged with the most violated
// constraint named.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/planning/planner.h"

namespace mavrisk::planning {

namespace {

struct ExactEvaluation {
    double objective = 0;
    double maxViolation = -1e300;  // over imposed facet rows, on the exact wrench
    ConstraintRef worst;
};

ExactEvaluation evaluateExact(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs,
                              const Eigen::VectorXd& x) {
    ExactEvaluation e;
    e.objective = 0.5 * x.dot(model.qp.H * x) + model.qp.g.dot(x) + model.qp.constant;
    const int N = static_cast<int>(model.sampleTimes.size());
    for (int k = 0; k < N; ++k) {
        const Eigen::Vector4d u = exactFlatWrench(ctx.airframe, sampleFlatOutputs(model, k, x));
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

}  // namespace

Plan solveExactPlan(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs) {
    const ScpSettings& sc = ctx.settings.scp;
    const double tol = ctx.settings.violationTolerance;
    ScpReport rep;
    int ipmIterations = 0;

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
    ExactEvaluation cur = evaluateExact(ctx, model, cs, x);
    double mu = 0;
    double delta = sc.trustRadius;
    QpStatus status = QpStatus::NotConverged;
    std::string failure;
    bool done = false;
    if (cs.facets.empty()) {
        rep.stopReason = "converged (no inequalities imposed)";
        status = last.status;
        done = true;
    }
    const int n = model.qp.variables;
    const Eigen::Index F = static_cast<Eigen::Index>(cs.facets.size());
    StructuredQp qp = withFacets(model, cs);
    for (Eigen::Index f = 0; f < F; ++f) qp.offsets[f] -= 0.5 * tol;  // back-off: linear rows hold strictly
    const std::size_t boundRows = model.qp.rows.size();
    while (!done) {
        if (rep.iterations >= sc.maxIterations) {
            rep.stopReason = "iteration limit";
            break;
        }
        ++rep.iterations;
        for (int k = 0; k < static_cast<int>(model.sampleTimes.size()); ++k)
            qp.samples[static_cast<std::size_t>(k)] = exactWrenchMap(ctx.airframe, model, k, x);
        // Trust region rows |x_i - x_k,i| <= delta.
        qp.rows.resize(boundRows);
        for (int i = 0; i < n; ++i)
            for (int sign : {+1, -1}) qp.rows.push_back({{i}, {static_cast<double>(sign)}, sign * x[i] + delta});
        QpResult r = solveStructuredQp(qp, ctx.settings.qp);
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
                failure = "; convexified at the last iterate: " +
                          describeConstraint(ctx, model, cs, r.mostViolated, r.maxViolation);
                break;
            }
        }
        if (r.status != QpStatus::Optimal) {
            rep.stopReason = std::string("inner QP ") + qpStatusName(r.status);
            break;
        }
        last = r;
        mu = std::max(mu, 2.0 * r.lambdaWrench.cwiseMax(0.0).sum() + 1e-6);
        const ExactEvaluation next = evaluateExact(ctx, model, cs, r.x);
        const double phiCur = cur.objective + mu * std::max(0.0, cur.maxViolation);
        const double phiNext = next.objective + mu * std::max(0.0, next.maxViolation);
        const double stepSize = (r.x - x).cwiseAbs().maxCoeff();
        const bool feasibleNext = next.maxViolation <= tol;
        if (phiNext <= phiCur + 1e-12 * (1 + std::abs(phiCur)) || (feasibleNext && cur.maxViolation > tol)) {
            const double change = std::abs(next.objective - cur.objective);
            x = r.x;
            cur = next;
            ++rep.acceptedSteps;
            if (stepSize >= 0.99 * delta) delta = std::min(2 * delta, sc.maxTrustRadius);
            if (feasibleNext && change <= sc.objectiveTolerance * (1 + std::abs(cur.objective))) {
                status = QpStatus::Optimal;
                rep.stopReason = "converged";
                break;
            }
        } else {
            // Backtrack along the step (a descent direction of the merit for this mu) before
            // shrinking the trust region.
            bool accepted = false;
            for (double alpha = 0.5; alpha >= 1.0 / 64; alpha *= 0.5) {
                const Eigen::VectorXd y = x + alpha * (r.x - x);
                const ExactEvaluation e = evaluateExact(ctx, model, cs, y);
                if (e.objective + mu * std::max(0.0, e.maxViolation) < phiCur - 1e-12 * (1 + std::abs(phiCur))) {
                    x = y;
                    cur = e;
                    ++rep.acceptedSteps;
                    accepted = true;
                    break;
                }
            }
            delta = std::min(delta, stepSize) / (accepted ? 2 : 4);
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

}  // namespace mavrisk::planning
