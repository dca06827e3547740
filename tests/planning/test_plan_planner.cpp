// Trajectory optimisation of eq. (48) on the paper's octocopter and mission.
#include <QtTest>

#include <nlopt.h>

#include <Eigen/Dense>

#include "core/analysis/airframe.h"
#include "core/base/errors.h"
#include "core/base/progress.h"
#include "core/planning/planner.h"
#include "tests/bench/nlopt_qp.h"
#include "tests/planning/dense_qp_rows.h"
#include "tests/sanitizers.h"

using namespace mavrisk;
using namespace mavrisk::planning;
using mavrisk::planning::testing::denseRows;

namespace {

Airframe octo() { return makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec); }

PlanningContext context(PlannerSettings s = {}) {
    return makePlanningContext(octo(), makeVivianiMission(), s, {parseFaultSpec("M1", 8), parseFaultSpec("M12", 8)});
}

// Largest n.u - e over the samples of a plan and the given inequalities.
double worstExcess(const Plan& p, const std::vector<Facet>& facets) {
    double worst = -1e300;
    for (const PlanSample& s : p.samples)
        for (const Facet& f : facets) worst = std::max(worst, f.normal.dot(s.wrench) - f.offset);
    return worst;
}

// Eq. (48) evaluated on the planned trajectory itself (5-point Gauss-Legendre per knot interval,
// exact for these splines), independently of the QP's H, g and constant.
double costOfPlan(const PlanningContext& ctx, const Plan& p) {
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                 0.2369268850561891};
    double cost = 0;
    const auto times = waypointTimes(ctx.mission, p.duration_s);
    for (std::size_t i = 0; i < times.size(); ++i)
        cost += ctx.mission.waypoints[i].weight *
                (p.trajectory->evaluate(times[i]).q - ctx.mission.waypoints[i].q).squaredNorm();
    for (int a = 0; a < 4; ++a) {
        const BSplineBasis& b = p.trajectory->basis(a);
        const double h = b.knotSpacing();
        double integral = 0;
        for (int iv = 0; iv < b.intervals(); ++iv)
            for (int q = 0; q < 5; ++q) {
                const FlatOutputSample s = p.trajectory->evaluate(h * (iv + 0.5 * (1 + gx[q])));
                const double v = a < 2 ? s.d4q[a] : s.d2q[a];
                integral += gw[q] * 0.5 * h * v * v;
            }
        cost += (a < 2 ? ctx.settings.snapWeight : ctx.settings.accelerationWeight) * integral;
    }
    return cost;
}

// The QP solvePlan solves: the model's objective and bounds plus the planner's facets.
StructuredQp planQp(const PlanModel& model, const ConstraintSet& cs) {
    StructuredQp qp = model.qp;
    qp.normals.resize(static_cast<Eigen::Index>(cs.facets.size()), 4);
    qp.offsets.resize(static_cast<Eigen::Index>(cs.facets.size()));
    for (std::size_t f = 0; f < cs.facets.size(); ++f) {
        qp.normals.row(static_cast<Eigen::Index>(f)) = cs.facets[f].normal.transpose();
        qp.offsets[static_cast<Eigen::Index>(f)] = cs.facets[f].offset;
    }
    return qp;
}

}  // namespace

class TestPlanPlanner : public QObject {
    Q_OBJECT
private slots:
    void unconstrainedOptimumIsTheClosedForm() {
        const PlanningContext ctx = context();
        const PlanModel model = buildPlanModel(ctx, 30.0);
        const Plan plan = solvePlan(ctx, model, ConstraintSet{});
        QVERIFY(plan.feasible());
        // Direct linear solve of the normal equations H x = -g.
        const Eigen::VectorXd x = model.qp.H.fullPivLu().solve(-model.qp.g);
        for (int a = 0; a < 4; ++a) {
            const Eigen::VectorXd p = model.controlPointsOf(x, a);
            QVERIFY((plan.trajectory->controlPoints(a) - p).norm() <= 1e-8 * (1 + p.norm()));
        }
        // The continuous optimum is a spline with knots at the waypoint times, so refining the
        // knots must not change it: knots_per_interval 1 and 3 give the same trajectory.
        PlannerSettings coarse, fine;
        coarse.knotsPerInterval = 1;
        fine.knotsPerInterval = 3;
        const PlanningContext c1 = context(coarse), c3 = context(fine);
        const Plan p1 = solvePlan(c1, ConstraintSet{}, 30.0), p3 = solvePlan(c3, ConstraintSet{}, 30.0);
        for (double t = 0; t <= 30.0; t += 0.7) {
            const FlatOutputSample a = p1.trajectory->evaluate(t), b = p3.trajectory->evaluate(t);
            QVERIFY2((a.q - b.q).norm() < 1e-6, qPrintable(QString("t = %1: %2").arg(t).arg((a.q - b.q).norm())));
            QVERIFY((a.d4q - b.d4q).norm() < 1e-5);
        }
    }

    void constraintsHoldAtEverySample_data() {
        QTest::addColumn<QString>("planner");
        QTest::addColumn<double>("time");
        QTest::newRow("RIP 15 s (tight)") << "rip" << 15.0;
        QTest::newRow("RIP 17 s") << "rip" << 17.0;
        QTest::newRow("RCP M1 16 s (tight)") << "rcp" << 16.0;
        QTest::newRow("RCP M1 20 s") << "rcp" << 20.0;
    }
    void constraintsHoldAtEverySample() {
        QFETCH(QString, planner);
        QFETCH(double, time);
        const PlanningContext ctx = context();
        const ConstraintSet cs = planner == "rip" ? ripConstraints(ctx) : rcpConstraints(ctx, {0});
        const Plan p = solvePlan(ctx, cs, time);
        QCOMPARE(p.status, QpStatus::Optimal);
        QCOMPARE(static_cast<int>(p.samples.size()), 210);
        QVERIFY2(worstExcess(p, cs.facets) <= 1e-6, qPrintable(QString::number(worstExcess(p, cs.facets))));
        if (planner == "rcp") QCOMPARE(countViolations(p, ctx.modes[0], 1e-6).pairs, 0);
        // KKT residuals of the full problem (all 210 x facets rows).
        QVERIFY2(p.kkt.stationarity < 1e-4, qPrintable(QString::number(p.kkt.stationarity)));
        QVERIFY(p.kkt.primal < 1e-6);
        QVERIFY(p.kkt.complementarity < 1e-4);
        QCOMPARE(p.kkt.dualSign, 0.0);
    }

    void objectiveIsTheCertifiedOptimum_data() {
        QTest::addColumn<QString>("planner");
        QTest::addColumn<double>("optimum");  // measured independently: 0.0377311, 0.0391833
        QTest::newRow("RIP 17 s") << "rip" << 0.0377310558482;
        QTest::newRow("RCP M1 17 s") << "rcp" << 0.0391833214933;
    }
    void objectiveIsTheCertifiedOptimum() {
        QFETCH(QString, planner);
        QFETCH(double, optimum);
        const PlanningContext ctx = context();
        const ConstraintSet cs = planner == "rip" ? ripConstraints(ctx) : rcpConstraints(ctx, {0});
        const PlanModel model = buildPlanModel(ctx, 17.0);
        const Plan plan = solvePlan(ctx, model, cs);
        QCOMPARE(plan.status, QpStatus::Optimal);
        // The reported objective is eq. (48) of the returned trajectory. H, g and the constant are
        // assembled in double from terms up to ~1e5 that cancel to ~0.04, so the QP's objective of a
        // given x differs from eq. (48) evaluated on the trajectory by ~1e-8 relative (measured
        // 8.9e-9 for both rows): that is the floor of this comparison, not of the optimisation.
        const double cost = costOfPlan(ctx, plan);
        QVERIFY2(std::abs(plan.objective - cost) <= 3e-8 * cost,
                 qPrintable(QString("%1 vs %2").arg(plan.objective, 0, 'g', 15).arg(cost, 0, 'g', 15)));

        // Weak duality, computed here with dense algebra: for any lambda >= 0 the dual function
        // d(lambda) = min_y f(y) + lambda'(A y - b) = f(x) - lambda'(b - A x) - 1/2 rd'H^-1 rd
        // (rd = H x + g + A' lambda) is below the optimum, and f(x) is above it when x is feasible.
        const StructuredQp qp = planQp(model, cs);
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.objective, plan.objective);
        Eigen::MatrixXd A;
        Eigen::VectorXd b;
        denseRows(qp, A, b);
        Eigen::VectorXd lambda(A.rows());
        lambda << Eigen::Map<const Eigen::VectorXd>(r.lambdaWrench.data(), r.lambdaWrench.size()), r.lambdaRows;
        QCOMPARE(lambda.minCoeff() >= 0, true);
        const Eigen::VectorXd slack = b - A * r.x;
        QVERIFY2(slack.minCoeff() >= -1e-9, qPrintable(QString::number(slack.minCoeff())));
        const Eigen::VectorXd rd = qp.H * r.x + qp.g + A.transpose() * lambda;
        const double gap = lambda.dot(slack) + 0.5 * rd.dot(qp.H.ldlt().solve(rd));
        const double dualBound = r.objective - gap;  // f(x) - gap, f the QP's own objective
        QVERIFY2(gap <= 1e-9 * cost, qPrintable(QString("gap %1").arg(gap)));
        QVERIFY(std::abs(plan.kkt.dualBound - dualBound) <= 1e-10 * cost);
        QVERIFY(std::abs(plan.kkt.dualityGap - gap) <= 1e-10 * cost);
        const int active = static_cast<int>((lambda.array() > 0).count());

        // A general-purpose SQP (NLopt SLSQP) on the rows within 1 % of active at the plan: a
        // relaxation, so its optimum is at most the optimum of the full problem, and equal to it
        // when the relaxed solution satisfies every row.
        StructuredQp relaxed;
        relaxed.variables = qp.variables;
        relaxed.H = qp.H;
        relaxed.g = qp.g;
        relaxed.constant = qp.constant;
        relaxed.normals.resize(0, 4);
        for (Eigen::Index i = 0; i < A.rows(); ++i) {
            if (slack[i] > 0.01 * (1 + std::abs(b[i]))) continue;
            SparseRow row;
            for (Eigen::Index j = 0; j < A.cols(); ++j)
                if (A(i, j) != 0) row.vars.push_back(static_cast<int>(j)), row.coefs.push_back(A(i, j));
            row.rhs = b[i];
            relaxed.rows.push_back(std::move(row));
        }
        const QpResult sqp = mavrisk::testing::solveStructuredQpWithNlopt(relaxed, NLOPT_LD_SLSQP, 30.0);
        QVERIFY2((A * sqp.x - b).maxCoeff() <= 1e-8, qPrintable(QString::number((A * sqp.x - b).maxCoeff())));
        qInfo("%s: objective %.13g, dual bound %.13g, SLSQP on %zu rows %.13g (%s), %d active rows, %d IPM iterations",
              qPrintable(planner), plan.objective, dualBound, relaxed.rows.size(), sqp.objective, sqp.message.c_str(),
              active, plan.iterations);
        QVERIFY2(std::abs(sqp.objective - plan.objective) <= 1e-7 * plan.objective,
                 qPrintable(QString("SLSQP %1 vs %2").arg(sqp.objective, 0, 'g', 15).arg(plan.objective, 0, 'g', 15)));
        // Pinned: the optimum (an earlier, looser stopping rule stopped at 0.0378203 and 0.0392813).
        QVERIFY2(std::abs(plan.objective - optimum) <= 1e-9 * optimum,
                 qPrintable(QString::number(plan.objective, 'g', 15)));
    }

    void tightTimeMakesConstraintsActive() {
        // At 15 s the unconstrained plan leaves the healthy set, so the planner must deviate more.
        const PlanningContext ctx = context();
        const Plan free = solvePlan(ctx, ConstraintSet{}, 15.0), rip = solvePlan(ctx, ripConstraints(ctx), 15.0);
        QVERIFY(worstExcess(free, ctx.healthy.inequalities) > 1e-3);
        QVERIFY(rip.maxPositionDeviation_m > free.maxPositionDeviation_m);
        QVERIFY(rip.objective > free.objective);
    }

    void trajectoryHasConsistentDerivativesAndWrench() {
        const PlanningContext ctx = context();
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 17.0);
        const double h = 1e-4;
        for (double t : {1.0, 5.3, 11.7}) {
            const FlatOutputSample s = p.trajectory->evaluate(t), sp = p.trajectory->evaluate(t + h),
                                   sm = p.trajectory->evaluate(t - h);
            QVERIFY(((sp.q - sm.q) / (2 * h) - s.dq).norm() < 1e-4 * (1 + s.dq.norm()));
            QVERIFY(((sp.d2q - sm.d2q) / (2 * h) - s.d3q).norm() < 1e-3 * (1 + s.d3q.norm()));
            QVERIFY(((sp.d3q - sm.d3q).head<2>() / (2 * h) - s.d4q.head<2>()).norm() < 1e-3 * (1 + s.d4q.norm()));
        }
        // Sample wrench = the linearised flat mapping: T = m (g + z''), tau_x = -Ixx y''''/g at psi = 0.
        const Airframe af = octo();
        const PlanSample& s = p.samples[57];
        QVERIFY(std::abs(s.wrench[0] - af.mass_kg * (af.gravity_mps2 + s.flat.d2q[2])) < 1e-9);
        QVERIFY(std::abs(s.wrench[1] + af.inertia_kgm2[0] * s.flat.d4q[1] / af.gravity_mps2) < 1e-9);
        QVERIFY(std::abs(s.wrench[2] - af.inertia_kgm2[1] * s.flat.d4q[0] / af.gravity_mps2) < 1e-9);
        QVERIFY(std::abs(s.wrench[3] - af.inertia_kgm2[2] * s.flat.d2q[3]) < 1e-9);
        // After the mission the trajectory holds its end position at rest.
        const FlatOutputSample after = p.trajectory->evaluate(20.0);
        QVERIFY((after.q - p.trajectory->evaluate(17.0).q).norm() < 1e-12);
        QCOMPARE(after.dq.norm(), 0.0);
    }

    void metricsFollowEquations49And50() {
        const PlanningContext ctx = context();
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 16.5);
        double eR = 0;
        const auto times = waypointTimes(ctx.mission, 16.5);
        for (std::size_t i = 0; i < times.size(); ++i)
            eR += (p.trajectory->evaluate(times[i]).q.head<3>() - ctx.mission.waypoints[i].q.head<3>()).norm();
        QVERIFY(std::abs(eR - p.eR_m) < 1e-12);
        QCOMPARE(p.waypointCount, 21);
    }

    void releaseRunOnlySkipsExactlyInTheSanitizerTree() {
        // MAVRISK_RELEASE_RUN_ONLY decides at run time; the tree says at configure time which it is.
        const QByteArray tree = qgetenv("MAVRISK_SANITIZED");
        QVERIFY2(tree == "0" || tree == "1", "MAVRISK_SANITIZED is set by tests/CMakeLists.txt");
        QCOMPARE(test_sanitizers::linkedWithAddressSanitizer(), tree == "1");
    }

    void minimumTimeIsMonotoneAtTheAnswer() {
        MAVRISK_RELEASE_RUN_ONLY("the minimum-time search runs in the other functions; this checks its numbers");
        PlannerSettings s;
        s.timeSearch.tolerance_s = 0.05;
        const PlanningContext ctx = context(s);
        const TimeSearchResult r = minimumTime(ctx, ripConstraints(ctx));
        QVERIFY(r.tMin_s.has_value());
        const double t = *r.tMin_s;
        QVERIFY(acceptable(r.plan));
        QVERIFY(!acceptable(solvePlan(ctx, ripConstraints(ctx), t - s.timeSearch.tolerance_s)));
        for (double above : {t + 0.5, t + 2.0, t + 8.0})
            QVERIFY(acceptable(solvePlan(ctx, ripConstraints(ctx), above)));
        // Calibration (core/planning/README.md): near the paper's 16 s.
        QVERIFY2(t > 15.0 && t < 17.5, qPrintable(QString::number(t)));
        // Grid search agrees to within its step.
        PlannerSettings g = s;
        g.timeSearch.method = TimeSearchSettings::Method::Grid;
        g.timeSearch.min_s = 10;
        g.timeSearch.step_s = 0.5;
        const PlanningContext cg = context(g);
        const TimeSearchResult rg = minimumTime(cg, ripConstraints(cg));
        QVERIFY(rg.tMin_s && *rg.tMin_s >= t - 1e-9 && *rg.tMin_s <= t + 0.5 + 1e-9);
    }

    void minimumTimeNearAGuessFindsTheSameBracket() {
        MAVRISK_RELEASE_RUN_ONLY("four searches; the search itself runs in the other functions");
        // From a guess below, at, or above the answer the seeded search ends on the same answer (the
        // linearised model's acceptability is monotone in T) to within the tolerance, its bracket
        // accepted above and rejected below, with fewer trials than from min when the guess is close.
        PlannerSettings s;
        s.timeSearch.tolerance_s = 0.05;
        const PlanningContext ctx = context(s);
        const ConstraintSet cs = ripConstraints(ctx);
        const TimeSearchResult plain = minimumTime(ctx, cs);
        QVERIFY(plain.tMin_s.has_value());
        const double t = *plain.tMin_s;
        for (double guess : {0.6 * t, t, 1.02 * t, 1.7 * t}) {
            const TimeSearchResult r = minimumTimeNear(ctx, cs, guess);
            QVERIFY2(r.tMin_s.has_value(), qPrintable(QString::number(guess)));
            QVERIFY2(std::abs(*r.tMin_s - t) <= s.timeSearch.tolerance_s + 1e-9,
                     qPrintable(QString("guess %1: %2 against %3").arg(guess).arg(*r.tMin_s).arg(t)));
            QCOMPARE(r.tried.front().first, guess);
            QVERIFY(acceptable(r.plan));
            QCOMPARE(r.plan.duration_s, *r.tMin_s);
            QVERIFY(!acceptable(solvePlan(ctx, cs, *r.tMin_s - s.timeSearch.tolerance_s)));
            if (std::abs(guess - t) < 0.05 * t) QVERIFY(r.tried.size() < plain.tried.size());
        }
    }

    void minimumTimeDoesNotDependOnTheThreadCount() {
        MAVRISK_RELEASE_RUN_ONLY("three full searches; threads are checked by the tsan preset");
        // The threaded bisection evaluates ahead but must try, accept and return exactly what the
        // sequential one does: from 2 s (bracket growth) and from a lower bound that is acceptable.
        const PlanningContext ctx = context(PlannerSettings{});
        const ConstraintSet cs = rcpConstraints(ctx, {0});
        for (double lower : {0.0, 17.5}) {
            const TimeSearchResult one = minimumTime(ctx, cs, lower, nullptr, 1);
            QVERIFY(one.tMin_s.has_value());
            QVERIFY(one.tried.size() >= (lower > 0 ? 1u : 8u));
            for (int threads : {2, 3}) {
                const TimeSearchResult r = minimumTime(ctx, cs, lower, nullptr, threads);
                QCOMPARE(r.tried, one.tried);
                QCOMPARE(r.tMin_s, one.tMin_s);
                QCOMPARE(r.plan.objective, one.plan.objective);
                QCOMPARE(r.plan.duration_s, one.plan.duration_s);
            }
        }
    }

    void unstabilizableModeIsInfeasible() {
        // PPNNPPNN loses controllability with rotors 1 and 2 (docs/paper-errata.md): hover is outside the set.
        // Starting and ending at rest, the mean wrench over the mission is hover, so no plan keeps
        // every sample inside the set. (With free ends the QP stays feasible by drifting away from
        // the waypoints; the deviation tolerance then rejects it.)
        PlannerSettings s;
        s.restAtEnds = true;
        const PlanningContext ctx = context(s);
        const Plan p = solvePlan(ctx, rcpConstraints(ctx, {1}), 25.0);
        QCOMPARE(p.status, QpStatus::Infeasible);
        QVERIFY2(p.message.find("most violated: inequality") != std::string::npos, p.message.c_str());
        QVERIFY(p.message.find("M12") != std::string::npos);
    }

    void badInputsGiveClearErrors_data() {
        QTest::addColumn<int>("which");
        QTest::addColumn<QString>("field");
        QTest::newRow("one waypoint") << 0 << "mission.waypoints";
        QTest::newRow("NaN waypoint") << 1 << "mission.waypoints[3].q[2]";
        QTest::newRow("outside bounds") << 2 << "mission.waypoints[0].q[2]";
        QTest::newRow("weight above 1") << 3 << "mission.waypoints[1].weight";
        QTest::newRow("N too small") << 4 << "planner.samples";
        QTest::newRow("T zero") << 5 << "time";
        QTest::newRow("T negative") << 6 << "time";
        QTest::newRow("inverted bounds") << 7 << "mission.bounds.qdot";
    }
    void badInputsGiveClearErrors() {
        QFETCH(int, which);
        QFETCH(QString, field);
        Mission m = makeVivianiMission();
        PlannerSettings s;
        double T = 20;
        switch (which) {
            case 0:
                m.waypoints.resize(1);
                break;
            case 1:
                m.waypoints[3].q[2] = std::nan("");
                break;
            case 2:
                m.bounds.qMax[2] = m.waypoints[0].q[2] - 1;
                break;
            case 3:
                m.waypoints[1].weight = 1.5;
                break;
            case 4:
                s.samples = 3;
                break;
            case 5:
                T = 0;
                break;
            case 6:
                T = -4;
                break;
            case 7:
                m.bounds.qdotMin[0] = 2, m.bounds.qdotMax[0] = 1;
                break;
        }
        try {
            const PlanningContext ctx = makePlanningContext(octo(), m, s, {});
            (void)solvePlan(ctx, ripConstraints(ctx), T);
            QFAIL("no error");
        } catch (const ValidationError& e) {
            QCOMPARE(QString::fromStdString(e.field()), field);
        }
    }

    void boundsAreRespected() {
        Mission m = makeVivianiMission();
        PlannerSettings s;
        double zMax = -1e300;
        for (const Waypoint& w : m.waypoints) zMax = std::max(zMax, w.q[2]);
        m.bounds.qMax[2] = zMax + 0.01;  // the free plan overshoots the top waypoint slightly
        m.bounds.qdotMax[0] = 12.0;      // and flies faster than this along x
        m.bounds.qdotMin[0] = -12.0;
        const PlanningContext ctx = makePlanningContext(octo(), m, s, {});
        const Plan p = solvePlan(ctx, ConstraintSet{}, 20.0);
        QCOMPARE(p.status, QpStatus::Optimal);
        for (const PlanSample& smp : p.samples) {
            QVERIFY(smp.flat.q[2] <= zMax + 0.01 + 1e-6);
            QVERIFY(std::abs(smp.flat.dq[0]) <= 12.0 + 1e-6);
        }
    }

    void cancellationStopsTheSearch() {
        const PlanningContext ctx = context();
        CancelFlag flag;
        flag.cancel();
        QVERIFY_THROWS_EXCEPTION(CancelledError, minimumTime(ctx, ripConstraints(ctx), 0, &flag));
    }

    void readinessMapIsSignedDistance() {
        const PlanningContext ctx = context();
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 16.5);
        const auto map = faultReadiness(p, ctx.modes);
        QCOMPARE(map.size(), p.samples.size());
        const ViolationCount v = countViolations(p, ctx.modes[0], 1e-6);
        int outside = 0;
        for (const auto& row : map) outside += row[0] < -1e-6 ? 1 : 0;
        QCOMPARE(outside, v.samples);  // a sample outside M1's set has negative margin, and only those
        int outsideM12 = 0;            // M12: hover is outside its set, so are the near-hover samples
        for (const auto& row : map) outsideM12 += row[1] < 0 ? 1 : 0;
        QVERIFY(outsideM12 > 0);
    }
};

QTEST_APPLESS_MAIN(TestPlanPlanner)
#include "test_plan_planner.moc"
