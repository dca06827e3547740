// The exact flat wrench (flat_map.h): against the simulation plant, its Jacobians against finite
// differences, its small-motion limit against the linearised map; exact-wrench (SCP) plans.
#include <QtTest>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "core/analysis/airframe.h"
#include "core/planning/planner.h"
#include "core/planning/qp_warm_start.h"
#include "core/planning/scp_trial.h"
#include "core/sim/controller.h"
#include "core/sim/plant.h"
#include "tests/planning/sine_trajectory.h"
#include "tests/sanitizers.h"

using namespace mavrisk;
using namespace mavrisk::planning;

namespace {

using testing::randomTrajectory;
using testing::SineTrajectory;

Airframe quadNoRotorInertia() {
    Airframe a = makeSymmetricAirframe(findPreset("quad-pnpn")->spec);
    a.rotorInertia_kgm2 = 0;  // the exact flat wrench leaves out the rotors' gyroscopic term
    for (Rotor& r : a.rotors) {
        r.omegaMax_radps = 1e5;
        // Yaw authority and arms scaled up so that steep random manoeuvres keep every rotor speed
        // real (the check is of the rigid-body equations, not of this vehicle's limits).
        r.dragCoefficient *= 20;
        r.position_m *= 2;
    }
    return a;
}

// Euler angles of the reference at t from the simulation's attitude reference (an independent
// implementation of the same convention).
Eigen::Vector3d eulerAt(const Trajectory& tr, double t, double g) {
    const FlatOutputSample s = tr.evaluate(t);
    const sim::TiltReference r = sim::tiltForAcceleration(s.d2q.head<3>(), s.q[3], g);
    return {r.phi, r.theta, s.q[3]};
}

template <class F>
Eigen::Vector3d fivePoint(F f, double t, double h) {
    return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h);
}

Eigen::Vector3d bodyRatesAt(const Trajectory& tr, double t, double g) {
    const double h = 1e-3;
    const Eigen::Vector3d e = eulerAt(tr, t, g);
    const Eigen::Vector3d ed = fivePoint([&](double s) { return Eigen::Vector3d(eulerAt(tr, s, g)); }, t, h);
    // omega = W e', W the inverse of eqs. (5)-(6).
    const double sp = std::sin(e[0]), cp = std::cos(e[0]), st = std::sin(e[1]), ct = std::cos(e[1]);
    return {ed[0] - st * ed[2], cp * ed[1] + sp * ct * ed[2], cp * ct * ed[2] - sp * ed[1]};
}

}  // namespace

class TestPlanFlatWrench : public QObject {
    Q_OBJECT
private slots:
    void agreesWithThePlant() {
        // The plant, started on the trajectory's state with the rotor speeds that make this wrench,
        // has exactly the trajectory's acceleration and angular acceleration (RK4 probe, central).
        const Airframe af = quadNoRotorInertia();
        const double g = af.gravity_mps2, m = af.mass_kg;
        const sim::Plant plant(af, 0.0);
        const Eigen::Matrix4d Ainv = plant.actuation().inverse();
        std::mt19937 rng(7);
        double maxTilt = 0, worstThrust = 0, worstTorque = 0;
        for (int trial = 0; trial < 12; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 6 ? 4.0 : 17.0, 0.8);
            for (double t : {0.3, 1.7, 2.9, 4.4}) {
                const FlatOutputSample s = tr.evaluate(t);
                const ExactFlatState ex = exactFlatState(af, s);
                const Eigen::Vector3d f = s.d2q.head<3>() + Eigen::Vector3d(0, 0, g);
                maxTilt = std::max(maxTilt, std::acos(f.z() / f.norm()));
                // The plant state on the trajectory (attitude and rates from the independent route).
                sim::PlantState st;
                st.position_m = s.q.head<3>();
                st.euler_rad = eulerAt(tr, t, g);
                const Eigen::Matrix3d R = sim::rotationZYX(st.euler_rad);
                st.velocity_mps = R.transpose() * s.dq.head<3>();
                st.rates_radps = bodyRatesAt(tr, t, g);
                const Eigen::Vector4d speedSq = Ainv * ex.wrench;
                QVERIFY2(speedSq.minCoeff() > 0, "test trajectory needs a negative rotor speed");
                st.rotorSpeed_radps = speedSq.cwiseSqrt();
                const sim::RotorVector ref = st.rotorSpeed_radps;
                const double hp = 1e-4;
                sim::PlantState ahead = st, behind = st;
                plant.step(ahead, ref, hp);
                plant.step(behind, ref, -hp);
                const Eigen::Vector3d dv = (ahead.velocity_mps - behind.velocity_mps) / (2 * hp);
                const Eigen::Vector3d dw = (ahead.rates_radps - behind.rates_radps) / (2 * hp);
                const Eigen::Vector3d accel = R * (dv + st.rates_radps.cross(st.velocity_mps));
                const Eigen::Vector3d omegaDot =
                    fivePoint([&](double x) { return Eigen::Vector3d(bodyRatesAt(tr, x, g)); }, t, 1e-3);
                // The wrench error these accelerations stand for: m da and J dw'.
                const double thrustError = m * (accel - s.d2q.head<3>()).norm() / ex.wrench[0];
                const Eigen::Vector3d tau = ex.wrench.tail<3>();
                const double torqueError =
                    af.inertia_kgm2.cwiseProduct(dw - omegaDot).norm() / std::max(tau.norm(), 1e-3);
                worstThrust = std::max(worstThrust, thrustError);
                worstTorque = std::max(worstTorque, torqueError);
                // The map's own body rates and accelerations agree with the independent route.
                QVERIFY2((ex.omega_radps - st.rates_radps).norm() <= 1e-7 * (1 + st.rates_radps.norm()),
                         qPrintable(QString("%1 %2 %3 / %4 %5 %6")
                                        .arg(ex.omega_radps[0])
                                        .arg(ex.omega_radps[1])
                                        .arg(ex.omega_radps[2])
                                        .arg(st.rates_radps[0])
                                        .arg(st.rates_radps[1])
                                        .arg(st.rates_radps[2])));
                QVERIFY((ex.omegaDot_radps2 - omegaDot).norm() <= 1e-6 * (1 + omegaDot.norm()));
                QVERIFY((ex.euler_rad - st.euler_rad).norm() <= 1e-12);
            }
        }
        qInfo("largest tilt %.1f deg; relative wrench error: thrust %.2e, torque %.2e", maxTilt * 180 / M_PI,
              worstThrust, worstTorque);
        QVERIFY(maxTilt >= 60 * M_PI / 180);
        QVERIFY2(worstThrust <= 1e-6, qPrintable(QString::number(worstThrust)));
        QVERIFY2(worstTorque <= 1e-6, qPrintable(QString::number(worstTorque)));
    }

    void rotorGyroscopicTermOnTheDefaultPlan() {
        // What leaving out omega x h_rotors costs on the default project's RIP plan (17 s): h_rotors
        // from the plant's own rotorMomentum at the pseudo-inverse allocation of the exact wrench,
        // cross-checked against I_r |sum s_i Omega_i| |omega_xy| (planar frame: h along body z).
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), PlannerSettings{}, {});
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 17.0);
        QVERIFY(p.feasible());
        const sim::Plant plant(af, 0.0);
        const Eigen::MatrixXd A = plant.actuation();
        const Eigen::MatrixXd pinv = A.transpose() * (A * A.transpose()).inverse();
        double gyroMax = 0, tauMax = 0, ratioMax = 0;
        for (const PlanSample& s : p.samples) {
            const ExactFlatState ex = exactFlatState(af, s.flat);
            const Eigen::VectorXd sq = (pinv * ex.wrench).cwiseMax(0.0);
            const sim::RotorVector speeds = sq.cwiseSqrt();
            const Eigen::Vector3d gyro = ex.omega_radps.cross(plant.rotorMomentum(speeds));
            double spin = 0;
            for (int i = 0; i < af.rotorCount(); ++i)
                spin -= yawSign(af.rotors[static_cast<std::size_t>(i)].spin) * speeds[i];
            const double expected = af.rotorInertia_kgm2 * std::abs(spin) * ex.omega_radps.head<2>().norm();
            QVERIFY(std::abs(gyro.norm() - expected) <= 1e-12 + 1e-9 * expected);
            gyroMax = std::max(gyroMax, gyro.norm());
            tauMax = std::max(tauMax, ex.wrench.tail<3>().norm());
            ratioMax = std::max(ratioMax, gyro.norm() / std::max(1e-3, ex.wrench.tail<3>().norm()));
        }
        // Measured (docs/findings.md): max 0.050 N m against a largest |tau| of 0.42 N m.
        qInfo("rotor gyroscopic torque on the default RIP plan: max %.3g N m; max |tau| %.3g N m; largest ratio %.3g",
              gyroMax, tauMax, ratioMax);
        QVERIFY(gyroMax > 0);  // the plan turns (omega_xy != 0) while the rotors spin
    }

    void featureJacobianMatchesFiniteDifferences() {
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        std::mt19937 rng(3);
        for (int trial = 0; trial < 8; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 4 ? 3.0 : 17.0, 1.0);
            const FlatOutputSample s = tr.evaluate(1.3 + trial);
            const ExactFlatState ex = exactFlatState(af, s, true);
            QVERIFY((ex.wrench - exactFlatWrench(af, s)).norm() == 0.0);
            const ExactFeatures f0 = exactFeatures(s);
            for (int i = 0; i < kExactFeatureCount; ++i) {
                // Feature i as a sample field.
                auto perturbed = [&](double d) {
                    FlatOutputSample p = s;
                    const int axis = i < 9 ? i % 3 : 3, order = i < 9 ? 2 + i / 3 : i - 9;
                    Eigen::Vector4d* field[5] = {&p.q, &p.dq, &p.d2q, &p.d3q, &p.d4q};
                    (*field[order])[axis] += d;
                    return exactFlatWrench(af, p);
                };
                const double h = 1e-5 * (1 + std::abs(f0[i]));
                const Eigen::Vector4d fd = (perturbed(h) - perturbed(-h)) / (2 * h);
                const Eigen::Vector4d an = ex.jacobian.col(i);
                QVERIFY2((fd - an).norm() <= 1e-6 * (1 + an.norm()),
                         qPrintable(QString("feature %1: analytic %2, fd %3").arg(i).arg(an.norm()).arg(fd.norm())));
            }
        }
    }

    void controlPointJacobianMatchesFiniteDifferences() {
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        for (bool rest : {false, true}) {
            PlannerSettings st;
            st.samples = 40;
            st.restAtEnds = rest;
            const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {});
            const PlanModel model = buildPlanModel(ctx, 17.0);
            const Plan p = solvePlan(ctx, model, ripConstraints(ctx));
            // x of that plan, perturbed so yaw and every axis move.
            std::mt19937 rng(5);
            std::normal_distribution<double> n(0.0, 0.3);
            Eigen::VectorXd x = model.qp.H.ldlt().solve(-model.qp.g);
            for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += n(rng);
            for (int k : {0, 7, 20, 39}) {
                const WrenchMap wm = exactWrenchMap(af, model, k, x);
                const Eigen::Vector4d u0 = exactFlatWrench(af, sampleFlatOutputs(model, k, x));
                Eigen::VectorXd xs(wm.vars.size());
                for (std::size_t j = 0; j < wm.vars.size(); ++j) xs[static_cast<Eigen::Index>(j)] = x[wm.vars[j]];
                QVERIFY((wm.constant + wm.G * xs - u0).norm() <= 1e-9 * (1 + u0.norm()));
                for (int v = 0; v < model.qp.variables; ++v) {
                    const double h = 1e-6;
                    Eigen::VectorXd xp = x, xm = x;
                    xp[v] += h;
                    xm[v] -= h;
                    const Eigen::Vector4d fd = (exactFlatWrench(af, sampleFlatOutputs(model, k, xp)) -
                                                exactFlatWrench(af, sampleFlatOutputs(model, k, xm))) /
                                               (2 * h);
                    const auto it = std::find(wm.vars.begin(), wm.vars.end(), v);
                    const Eigen::Vector4d an =
                        it == wm.vars.end() ? Eigen::Vector4d::Zero() : Eigen::Vector4d(wm.G.col(it - wm.vars.begin()));
                    QVERIFY2((fd - an).norm() <= 1e-5 * (1 + an.norm()),
                             qPrintable(QString("sample %1 var %2: analytic %3 fd %4")
                                            .arg(k)
                                            .arg(v)
                                            .arg(an.norm())
                                            .arg(fd.norm())));
                }
            }
            QVERIFY(p.feasible());
        }
    }

    void smallMotionsReduceToTheLinearisedMap() {
        // Near hover at yaw psi the exact wrench agrees with eq. (20)/(22)/(26) to second order.
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        std::mt19937 rng(11);
        for (double eps : {1e-2, 1e-3}) {
            SineTrajectory tr = randomTrajectory(rng, 1.0, 0.0);
            for (auto& axis : tr.terms)
                for (auto& term : axis) term.amplitude *= eps;
            const FlatOutputSample s = tr.evaluate(0.7);
            const Eigen::Vector4d lin = flatWrench(af, s, s.q[3]), ex = exactFlatWrench(af, s);
            const Eigen::Vector4d dev = (lin - Eigen::Vector4d(af.hoverThrust_N(), 0, 0, 0));
            QVERIFY2((lin - ex).norm() <= 50 * eps * dev.norm(),
                     qPrintable(QString("eps %1: |lin - exact| %2, |lin - hover| %3")
                                    .arg(eps)
                                    .arg((lin - ex).norm())
                                    .arg(dev.norm())));
        }
    }

    void exactPlansHoldTheirInequalitiesOnTheExactWrench_data() {
        QTest::addColumn<QString>("planner");
        QTest::addColumn<double>("time");
        QTest::newRow("RIP 18 s") << "rip" << 18.0;
        QTest::newRow("RCP M1 20 s") << "rcp" << 20.0;
        QTest::newRow("RCP M1+M2+M3 20 s") << "rcp3" << 20.0;
    }
    void exactPlansHoldTheirInequalitiesOnTheExactWrench() {
        if (QByteArray(QTest::currentDataTag()) == "RCP M1+M2+M3 20 s")
            MAVRISK_RELEASE_RUN_ONLY("three modes run the SCP code of the one-mode row");
        QFETCH(QString, planner);
        QFETCH(double, time);
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        PlannerSettings st;
        st.wrenchModel = WrenchModel::Exact;
        const PlanningContext ctx = makePlanningContext(
            af, makeVivianiMission(), st, {parseFaultSpec("M1", 8), parseFaultSpec("M2", 8), parseFaultSpec("M3", 8)});
        const ConstraintSet cs = planner == "rip"   ? ripConstraints(ctx)
                                 : planner == "rcp" ? rcpConstraints(ctx, {0})
                                                    : rcpConstraints(ctx, {0, 1, 2});
        PlanningContext linCtx = ctx;
        linCtx.settings.wrenchModel = WrenchModel::Linearised;
        const Plan lin = solvePlan(linCtx, cs, time);
        const Plan p = solvePlan(ctx, cs, time);
        double linWorst = -1e300;
        for (const PlanSample& s : lin.samples)
            for (const Facet& f : cs.facets) linWorst = std::max(linWorst, f.normal.dot(s.exactWrench) - f.offset);
        qInfo("%s: %s; linearised plan's worst exact excess %.4g", qPrintable(planner), p.message.c_str(), linWorst);
        QCOMPARE(p.wrenchModel, WrenchModel::Exact);
        QVERIFY2(p.feasible(), p.message.c_str());
        double worst = -1e300;
        for (const PlanSample& s : p.samples) {
            QCOMPARE(s.wrench, s.exactWrench);
            QVERIFY((s.exactWrench - exactFlatWrench(af, s.flat)).norm() == 0.0);
            for (const Facet& f : cs.facets) worst = std::max(worst, f.normal.dot(s.exactWrench) - f.offset);
        }
        // Every imposed inequality holds on the exact wrench at every sample, and the report says so.
        QVERIFY2(worst <= st.violationTolerance, qPrintable(QString::number(worst)));
        QCOMPARE(p.scp.maxExactViolation, worst);
        QVERIFY(p.scp.iterations >= 1);
        if (planner != "rip") {
            // The linearised plan is outside these sets on the exact wrench: the SCP had work to do.
            QVERIFY(linWorst > 0.1);
            for (int m = 0; m < (planner == "rcp" ? 1 : 3); ++m)
                QCOMPARE(countViolations(p, ctx.modes[static_cast<std::size_t>(m)], st.violationTolerance).pairs, 0);
        }
    }

    // The SCP's subproblem (exact wrench linearised at the linearised RCP M1 plan, trust region 0.5 on
    // every control point) solved with the trust region's working set and a guessed active set has
    // the same certified optimum as the plain solve over all rows, with a fraction of the rows.
    void warmStartedSubproblemHasTheSameOptimum() {
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        PlannerSettings st;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {parseFaultSpec("M1", 8)});
        const ConstraintSet cs = rcpConstraints(ctx, {0});
        const PlanModel model = buildPlanModel(ctx, 20.0);
        StructuredQp qp = withFacets(model, cs);
        const QpResult start = solveStructuredQp(qp, st.qp);
        QCOMPARE(start.status, QpStatus::Optimal);
        const Eigen::VectorXd x = start.x;
        for (int k = 0; k < static_cast<int>(model.sampleTimes.size()); ++k)
            qp.samples[static_cast<std::size_t>(k)] = exactWrenchMap(af, model, k, x);
        const double radius = 0.5;
        for (int i = 0; i < qp.variables; ++i)
            for (int sign : {+1, -1}) qp.rows.push_back({{i}, {static_cast<double>(sign)}, sign * x[i] + radius});
        const QpResult plain = solveStructuredQp(qp, st.qp);
        QCOMPARE(plain.status, QpStatus::Optimal);
        QVERIFY(plain.activeRows > 0);
        QpWarmStart warm;
        warm.workingSet = trustRegionWorkingSet(qp, x, radius, 0.1);
        const long kept = std::count(warm.workingSet.begin(), warm.workingSet.end(), 1);
        // The linearised start's active rows (no trust-region rows among them) as the guess.
        const Eigen::Index F = start.lambdaWrench.rows();
        for (Eigen::Index k = 0; k < start.lambdaWrench.cols(); ++k)
            for (Eigen::Index f = 0; f < F; ++f)
                if (start.lambdaWrench(f, k) > 0) warm.activeRows.push_back(static_cast<int>(f + F * k));
        const QpResult warmed = solveStructuredQp(qp, st.qp, warm);
        qInfo(
            "rows %d, in the trust region's working set %ld; IPM iterations plain %d, warm %d; objective %.12g / %.12g",
            qp.constraintCount(), kept, plain.iterations, warmed.iterations, plain.objective, warmed.objective);
        QCOMPARE(warmed.status, QpStatus::Optimal);
        QVERIFY(kept < qp.constraintCount() / 4);
        QVERIFY2((warmed.x - plain.x).cwiseAbs().maxCoeff() < 1e-7,
                 qPrintable(QString::number((warmed.x - plain.x).cwiseAbs().maxCoeff())));
        QVERIFY(std::abs(warmed.objective - plain.objective) <= 1e-8 * std::abs(plain.objective));
        QVERIFY(warmed.kkt.primal <= 1e-8 && plain.kkt.primal <= 1e-8);
        // A row that cannot be reached inside the trust region (reachability alone, no margin) holds strictly on the
        // whole box, so at the solution too; rows left out only for their margin may join and be active.
        const std::vector<char> reachable =
            trustRegionWorkingSet(qp, x, radius, std::numeric_limits<double>::infinity());
        Eigen::MatrixXd wrenchRows;
        Eigen::VectorXd genericRows;
        qp.residuals(warmed.x, wrenchRows, genericRows);
        int unreachable = 0;
        for (Eigen::Index i = 0; i < wrenchRows.size(); ++i)
            if (!reachable[static_cast<std::size_t>(i)]) {
                ++unreachable;
                QVERIFY(wrenchRows(i) < 0);
            }
        QVERIFY(unreachable > 0);
    }

    // A search trial on the exact model stops at the first acceptable iterate; where the full SCP's plan
    // never reaches an acceptable iterate (too short a time), the trial is the full SCP.
    void searchTrialStopsAtTheFirstAcceptableIterate() {
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        PlannerSettings st;
        st.wrenchModel = WrenchModel::Exact;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {parseFaultSpec("M1", 8)});
        const ConstraintSet cs = rcpConstraints(ctx, {0});
        const PlanModel model = buildPlanModel(ctx, 21.91);
        const Plan full = solvePlan(ctx, model, cs);
        const Plan trial = solveExactPlanUntilAcceptable(ctx, model, cs);
        qInfo("full: %d iterations, %d QP solves, %s; trial: %d iterations, %d QP solves, %s", full.scp.iterations,
              full.scp.qpSolves, full.scp.stopReason.c_str(), trial.scp.iterations, trial.scp.qpSolves,
              trial.scp.stopReason.c_str());
        QVERIFY(acceptable(full));
        QVERIFY(acceptable(trial));
        QCOMPARE(trial.scp.stopReason, std::string("acceptable (search trial)"));
        QVERIFY(trial.scp.qpSolves < full.scp.qpSolves);
        double worst = -1e300;
        for (const PlanSample& s : trial.samples)
            for (const Facet& f : cs.facets) worst = std::max(worst, f.normal.dot(s.exactWrench) - f.offset);
        QVERIFY(worst <= st.violationTolerance);
        // Too short: never acceptable, so the trial is the full SCP, iterate for iterate.
        const PlanModel shortModel = buildPlanModel(ctx, 4.0);
        const Plan a = solvePlan(ctx, shortModel, cs), b = solveExactPlanUntilAcceptable(ctx, shortModel, cs);
        QVERIFY(!acceptable(a) && !acceptable(b));
        QCOMPARE(b.scp.iterations, a.scp.iterations);
        QCOMPARE(b.scp.qpSolves, a.scp.qpSolves);
        QCOMPARE(b.objective, a.objective);
        QCOMPARE(b.message, a.message);
    }

    // RCP M1 at its exact minimum time on the default project (21.64 s): the plan lies on the curved
    // boundary of M1's set on the exact wrench. With the curvature of the exact wrench in the
    // subproblems the SCP converges there; with a model flat along the boundary it crept to the
    // 30-iteration limit (every step held by the trust radius and pulled back by its correction),
    // and its 30th iterate had the objective 0.02085767106.
    void rcpAtItsMinimumTimeConvergesOnTheCurvedBoundary() {
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        PlannerSettings st;
        st.wrenchModel = WrenchModel::Exact;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {parseFaultSpec("M1", 8)});
        const ConstraintSet cs = rcpConstraints(ctx, {0});
        const double T = 21.64;
        const Plan p = solvePlan(ctx, cs, T);
        // The same SCP run far past its stopping rule: the optimum it converges to.
        PlanningContext tight = ctx;
        tight.settings.scp.maxIterations = 300;
        tight.settings.scp.objectiveTolerance = 1e-12;
        const Plan ref = solvePlan(tight, cs, T);
        qInfo("%s, %d QP solves, objective %.10g; reference: %s after %d, objective %.10g", p.message.c_str(),
              p.scp.qpSolves, p.objective, ref.scp.stopReason.c_str(), ref.scp.iterations, ref.objective);
        QCOMPARE(p.scp.stopReason, std::string("converged"));
        QVERIFY2(p.scp.iterations <= 20, p.message.c_str());
        QVERIFY(acceptable(p));
        QVERIFY(p.scp.maxExactViolation <= st.violationTolerance);
        QCOMPARE(ref.scp.stopReason, std::string("converged"));
        QVERIFY(ref.scp.maxExactViolation <= st.violationTolerance);
        // Converged means within the objective tolerance of the 30th iterate of the creeping loop, and
        // not below the optimum the same path reaches.
        const double objTol = st.scp.objectiveTolerance * (1 + std::abs(p.objective));
        QVERIFY2(std::abs(p.objective - 0.02085767106) <= objTol, qPrintable(QString::number(p.objective, 'g', 12)));
        QVERIFY(ref.objective <= p.objective);
    }

    void exactPlanTooShortIsRefusedWithTheMostViolatedInequality() {
        // Far below any feasible time: never a bad plan, the status says so and names the inequality.
        const Airframe af = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        PlannerSettings st;
        st.wrenchModel = WrenchModel::Exact;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {parseFaultSpec("M1", 8)});
        const Plan p = solvePlan(ctx, rcpConstraints(ctx, {0}), 4.0);
        qInfo("%s", p.message.c_str());
        QVERIFY(!p.feasible());
        QVERIFY(!acceptable(p));
        QVERIFY(p.scp.maxExactViolation > st.violationTolerance);
        QVERIFY(p.message.find("most violated: inequality") != std::string::npos);
    }
};

QTEST_APPLESS_MAIN(TestPlanFlatWrench)
#include "test_plan_flat_wrench.moc"
