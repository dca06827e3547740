// The exact flat wrench in the air (flat_map.h, PlannerAerodynamics): off it is the vacuum map bit
// for bit; its Jacobians against finite differences; against the simulation plant's drag
// (sim::Plant::aerodynamicWrench) at states on a trajectory and in a closed-loop flight of a plan.
#include <QtTest>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>

#include "core/analysis/airframe.h"
#include "core/base/errors.h"
#include "core/planning/planner.h"
#include "core/sim/plant.h"
#include "core/sim/simulation.h"
#include "tests/planning/sine_trajectory.h"

using namespace mavrisk;
using namespace mavrisk::planning;
using testing::randomTrajectory;
using testing::SineTrajectory;

namespace {

// The bundled projects' rotor drag and rolling moment (PX4 Gazebo motor model, docs/project-format.md)
// and a body drag (Cd A about 0.03-0.07 m^2, a small multirotor's order) so that every law is exercised.
AerodynamicCoefficients testAerodynamics() {
    AerodynamicCoefficients c;
    c.bodyDragCoefficient = {1.0, 1.0, 1.2};
    c.referenceArea_m2 = {0.03, 0.03, 0.06};
    c.rotorDragCoefficient = 8.06428e-05;
    c.rollingMomentCoefficient = 1e-06;
    return c;
}

Airframe octoInAir() {
    Airframe a = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
    a.aerodynamics = testAerodynamics();
    return a;
}

// A quad whose four rotor speeds follow from the wrench (A invertible); no rotor inertia (the exact
// flat wrench leaves out the rotors' gyroscopic term), yaw authority and arms as in
// test_plan_flat_wrench so that steep manoeuvres keep every rotor speed real.
Airframe quadInAir() {
    Airframe a = makeSymmetricAirframe(findPreset("quad-pnpn")->spec);
    a.rotorInertia_kgm2 = 0;
    for (Rotor& r : a.rotors) {
        r.omegaMax_radps = 1e5;
        r.dragCoefficient *= 20;
        r.position_m *= 2;
    }
    a.aerodynamics = testAerodynamics();
    return a;
}

PlannerAerodynamics air(std::vector<Eigen::Vector3d> winds = {}) {
    PlannerAerodynamics a;
    a.enabled = true;
    a.designWinds_mps = std::move(winds);
    return a;
}

template <class M>
bool sameBits(const M& a, const M& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Feature i of exactFeatures as a field of the sample.
double& featureField(FlatOutputSample& p, int i) {
    const int axis = i < 9 ? i % 3 : 3, order = i < 9 ? 2 + i / 3 : i - 9;
    Eigen::Vector4d* field[5] = {&p.q, &p.dq, &p.d2q, &p.d3q, &p.d4q};
    return (*field[order])[axis];
}

// The plant's accelerations at a state with these rotor speeds: central RK4 probes.
struct PlantAccelerations {
    Eigen::Vector3d worldAccel, omegaDot;
};
PlantAccelerations probe(const sim::Plant& plant, const sim::PlantState& st) {
    const double hp = 1e-4;
    sim::PlantState ahead = st, behind = st;
    plant.step(ahead, st.rotorSpeed_radps, hp);
    plant.step(behind, st.rotorSpeed_radps, -hp);
    const Eigen::Vector3d dv = (ahead.velocity_mps - behind.velocity_mps) / (2 * hp);
    const Eigen::Matrix3d R = sim::rotationZYX(st.euler_rad);
    return {R * (dv + st.rates_radps.cross(st.velocity_mps)), (ahead.rates_radps - behind.rates_radps) / (2 * hp)};
}

}  // namespace

class TestPlanDrag : public QObject {
    Q_OBJECT
private slots:
    void offIsTheVacuumBitForBit() {
        const Airframe af = octoInAir();
        PlannerAerodynamics off;  // disabled: density and coefficients play no part
        off.airDensity_kgpm3 = 0.5;
        std::mt19937 rng(21);
        for (int trial = 0; trial < 6; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 3 ? 3.0 : 15.0, 0.8);
            const FlatOutputSample s = tr.evaluate(0.9 + trial);
            const ExactFlatState v = exactFlatState(af, s, true), a = exactFlatState(af, off, s, true);
            QVERIFY(sameBits(v.wrench, a.wrench));
            QVERIFY(sameBits(v.jacobian, a.jacobian));
            QVERIFY(sameBits(v.euler_rad, a.euler_rad));
            QVERIFY(sameBits(v.omega_radps, a.omega_radps));
            QVERIFY(sameBits(v.omegaDot_radps2, a.omegaDot_radps2));
            QVERIFY(a.velocityJacobian.isZero(0));
            QVERIFY(sameBits(exactFlatWrench(af, s), exactFlatWrench(af, off, s)));
        }
        // A plan on the exact model with the air off is the vacuum plan, sample for sample.
        PlannerSettings st;
        st.samples = 30;
        st.wrenchModel = WrenchModel::Exact;
        PlannerSettings stOff = st;
        stOff.aerodynamics = off;
        const Mission mission = makeVivianiMission();
        const PlanningContext c0 = makePlanningContext(af, mission, st, {}),
                              c1 = makePlanningContext(af, mission, stOff, {});
        const Plan p0 = solvePlan(c0, ripConstraints(c0), 18.0), p1 = solvePlan(c1, ripConstraints(c1), 18.0);
        QCOMPARE(p0.samples.size(), p1.samples.size());
        for (std::size_t k = 0; k < p0.samples.size(); ++k) {
            QVERIFY(sameBits(p0.samples[k].exactWrench, p1.samples[k].exactWrench));
            QVERIFY(p1.samples[k].otherWindWrenches.empty());
        }
        QCOMPARE(p0.objective, p1.objective);
    }

    void stillAirWithoutCoefficientsIsTheVacuum() {
        // Enabled, but an airframe without aerodynamic coefficients and no wind: Newton's method and the
        // chord iterations on the jets must give the vacuum's closed form (an independent route).
        Airframe af = octoInAir();
        af.aerodynamics = AerodynamicCoefficients{};
        std::mt19937 rng(4);
        for (int trial = 0; trial < 6; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 3 ? 3.0 : 15.0, 0.8);
            const FlatOutputSample s = tr.evaluate(1.1 + trial);
            const ExactFlatState v = exactFlatState(af, s, true), a = exactFlatState(af, air(), s, true);
            QVERIFY2((v.wrench - a.wrench).norm() <= 1e-10 * (1 + v.wrench.norm()),
                     qPrintable(QString::number((v.wrench - a.wrench).norm())));
            QVERIFY((v.jacobian - a.jacobian).norm() <= 1e-9 * (1 + v.jacobian.norm()));
            QVERIFY(a.velocityJacobian.norm() <= 1e-12);
            QVERIFY((v.omegaDot_radps2 - a.omegaDot_radps2).norm() <= 1e-9 * (1 + v.omegaDot_radps2.norm()));
        }
    }

    void jacobianInTheAirMatchesFiniteDifferences() {
        const Airframe af = octoInAir();
        const PlannerAerodynamics a = air({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, -3, 1)});
        std::mt19937 rng(9);
        double largestVelocityColumn = 0;
        for (int trial = 0; trial < 8; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 4 ? 3.0 : 12.0, 1.0);
            const FlatOutputSample s = tr.evaluate(1.7 + trial);
            for (int w = 0; w < a.windCount(); ++w) {
                const ExactFlatState ex = exactFlatState(af, a, s, true, w);
                QVERIFY(sameBits(ex.wrench, exactFlatWrench(af, a, s, w)));
                auto wrenchAt = [&](auto edit) {
                    FlatOutputSample p = s;
                    edit(p);
                    return exactFlatWrench(af, a, p, w);
                };
                for (int i = 0; i < kExactFeatureCount; ++i) {
                    const double h = 1e-5 * (1 + std::abs(featureField(const_cast<FlatOutputSample&>(s), i)));
                    const Eigen::Vector4d fd = (wrenchAt([&](FlatOutputSample& p) { featureField(p, i) += h; }) -
                                                wrenchAt([&](FlatOutputSample& p) { featureField(p, i) -= h; })) /
                                               (2 * h);
                    const Eigen::Vector4d an = ex.jacobian.col(i);
                    QVERIFY2((fd - an).norm() <= 1e-6 * (1 + an.norm()),
                             qPrintable(QString("wind %1 feature %2: analytic %3, fd %4, diff %5")
                                            .arg(w)
                                            .arg(i)
                                            .arg(an.norm())
                                            .arg(fd.norm())
                                            .arg((fd - an).norm())));
                }
                for (int i = 0; i < 3; ++i) {
                    const double h = 1e-5 * (1 + std::abs(s.dq[i]));
                    const Eigen::Vector4d fd = (wrenchAt([&](FlatOutputSample& p) { p.dq[i] += h; }) -
                                                wrenchAt([&](FlatOutputSample& p) { p.dq[i] -= h; })) /
                                               (2 * h);
                    const Eigen::Vector4d an = ex.velocityJacobian.col(i);
                    largestVelocityColumn = std::max(largestVelocityColumn, an.norm());
                    QVERIFY2((fd - an).norm() <= 1e-6 * (1 + an.norm()),
                             qPrintable(QString("wind %1 velocity %2: analytic %3, fd %4, diff %5")
                                            .arg(w)
                                            .arg(i)
                                            .arg(an.norm())
                                            .arg(fd.norm())
                                            .arg((fd - an).norm())));
                }
            }
        }
        QVERIFY(largestVelocityColumn > 1e-2);  // the velocity does move the wrench
    }

    void controlPointJacobianInTheAirMatchesFiniteDifferences() {
        const Airframe af = octoInAir();
        PlannerSettings st;
        st.samples = 30;
        st.aerodynamics = air({Eigen::Vector3d(4, 2, 0)});
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {});
        const PlanModel model = buildPlanModel(ctx, 17.0);
        std::mt19937 rng(5);
        std::normal_distribution<double> n(0.0, 0.3);
        Eigen::VectorXd x = model.qp.H.ldlt().solve(-model.qp.g);
        for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += n(rng);
        for (int k : {0, 11, 29}) {
            const WrenchMap wm = exactWrenchMap(af, st.aerodynamics, model, k, x);
            const Eigen::Vector4d u0 = exactFlatWrench(af, st.aerodynamics, sampleFlatOutputs(model, k, x));
            Eigen::VectorXd xs(wm.vars.size());
            for (std::size_t j = 0; j < wm.vars.size(); ++j) xs[static_cast<Eigen::Index>(j)] = x[wm.vars[j]];
            QVERIFY((wm.constant + wm.G * xs - u0).norm() <= 1e-9 * (1 + u0.norm()));
            for (int v = 0; v < model.qp.variables; ++v) {
                const double h = 1e-6;
                Eigen::VectorXd xp = x, xm = x;
                xp[v] += h;
                xm[v] -= h;
                const Eigen::Vector4d fd = (exactFlatWrench(af, st.aerodynamics, sampleFlatOutputs(model, k, xp)) -
                                            exactFlatWrench(af, st.aerodynamics, sampleFlatOutputs(model, k, xm))) /
                                           (2 * h);
                const auto it = std::find(wm.vars.begin(), wm.vars.end(), v);
                const Eigen::Vector4d an =
                    it == wm.vars.end() ? Eigen::Vector4d::Zero() : Eigen::Vector4d(wm.G.col(it - wm.vars.begin()));
                QVERIFY2(
                    (fd - an).norm() <= 1e-5 * (1 + an.norm()),
                    qPrintable(
                        QString("sample %1 var %2: analytic %3 fd %4").arg(k).arg(v).arg(an.norm()).arg(fd.norm())));
            }
        }
    }

    void everyDesignWindHoldsTheInequalities() {
        // An exact RCP M1 plan with two opposite design winds: at every sample the exact wrench at
        // each wind holds every imposed inequality; the plan for one wind alone does not hold them at
        // the other (so the second wind is really imposed).
        const Airframe af = octoInAir();
        PlannerSettings st;
        st.samples = 40;
        st.wrenchModel = WrenchModel::Exact;
        const std::vector<Eigen::Vector3d> winds{{6, 0, 0}, {-6, 0, 0}};
        st.aerodynamics = air(winds);
        const std::vector<FaultCase> m1{parseFaultSpec("M1", 8)};
        const PlanningContext two = makePlanningContext(af, makeVivianiMission(), st, m1);
        const ConstraintSet cs = rcpConstraints(two, {0});
        const double T = 22.5;
        const Plan p = solvePlan(two, cs, T);
        QVERIFY2(p.feasible(), p.message.c_str());
        double worst = -1e300;
        for (const PlanSample& s : p.samples) {
            QCOMPARE(s.otherWindWrenches.size(), std::size_t(1));
            for (int w = 0; w < 2; ++w) {
                const Eigen::Vector4d u = exactFlatWrench(af, st.aerodynamics, s.flat, w);
                QVERIFY(sameBits(u, w == 0 ? s.exactWrench : s.otherWindWrenches[0]));
                for (const Facet& f : cs.facets) worst = std::max(worst, f.normal.dot(u) - f.offset);
            }
        }
        QVERIFY2(worst <= st.violationTolerance, qPrintable(QString::number(worst)));
        // Planned for the first wind only, evaluated at the second.
        PlannerSettings one = st;
        one.aerodynamics = air({winds[0]});
        const PlanningContext c1 = makePlanningContext(af, makeVivianiMission(), one, m1);
        const Plan p1 = solvePlan(c1, rcpConstraints(c1, {0}), T);
        QVERIFY2(p1.feasible(), p1.message.c_str());
        double worstOther = -1e300;
        for (const PlanSample& s : p1.samples) {
            const Eigen::Vector4d u = exactFlatWrench(af, st.aerodynamics, s.flat, 1);
            for (const Facet& f : cs.facets) worstOther = std::max(worstOther, f.normal.dot(u) - f.offset);
        }
        qInfo("RCP M1 at %.1f s: largest exact excess over both winds %.3g; planned for +6 m/s only, at -6 m/s %.3g", T,
              worst, worstOther);
        QVERIFY2(worstOther > 10 * st.violationTolerance, qPrintable(QString::number(worstOther)));
        // Too short: the message names a sample of the plan (not a row of the second wind's block).
        const Plan tooShort = solvePlan(two, cs, 9.0);
        QVERIFY(!tooShort.feasible());
        const std::string& msg = tooShort.message;
        const auto at = msg.find("at sample ");
        if (at != std::string::npos) QVERIFY2(std::stoi(msg.substr(at + 10)) < st.samples, msg.c_str());
    }

    void noBalanceInTheAirIsAnInfeasiblePlan() {
        // Rotor drag far beyond any airframe's (k_drag at its upper bound 1) in a 20 m/s wind: no tilt
        // and thrust balance it. The exact map says so (SolverError); a plan is infeasible, naming it.
        Airframe af = octoInAir();
        af.aerodynamics.rotorDragCoefficient = 1.0;
        const PlannerAerodynamics a = air({Eigen::Vector3d(20, 0, 0)});
        FlatOutputSample hover;
        hover.q = Eigen::Vector4d(0, 0, 10, 0);
        QVERIFY_THROWS_EXCEPTION(SolverError, exactFlatState(af, a, hover));
        PlannerSettings st;
        st.samples = 20;
        st.wrenchModel = WrenchModel::Exact;
        st.aerodynamics = a;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {});
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 20.0);
        QVERIFY(!p.feasible());
        QVERIFY2(p.message.find("no exact wrench in the air at sample") != std::string::npos, p.message.c_str());
    }

    void agreesWithThePlantInTheAir() {
        // The plant with its aerodynamics on (sim::Plant::aerodynamicWrench, the same coefficients), put
        // on the planner's state in the air (attitude, body rates, the velocity through the wind) with
        // the rotor speeds that make the planner's wrench, has the trajectory's acceleration and the
        // planner's angular acceleration. The planner's attitude is a trajectory of the kinematics:
        // its rates are W (d/dt of its Euler angles) and its omega' the time derivative of its rates.
        const Airframe af = quadInAir();
        const double m = af.mass_kg;
        const Eigen::Vector3d wind(4, -3, 0.5);
        const PlannerAerodynamics a = air({wind});
        sim::Plant plant(af, 0.0);
        plant.setAerodynamics(a.airDensity_kgpm3, -1e3);
        plant.setWind(wind);
        const Eigen::Matrix4d Ainv = plant.actuation().inverse();
        std::mt19937 rng(17);
        double worstLaw = 0, worstForce = 0, worstTorque = 0, worstYaw = 0, vacuumForce = 1e300, smallestDrag = 1e300,
               worstKin = 0;
        for (int trial = 0; trial < 10; ++trial) {
            const SineTrajectory tr = randomTrajectory(rng, trial < 5 ? 3.0 : 10.0, 0.5);
            for (double t : {0.4, 1.9, 3.3}) {
                const FlatOutputSample s = tr.evaluate(t);
                const ExactFlatState ex = exactFlatState(af, a, s);
                auto stateOf = [&](const ExactFlatState& e) {
                    sim::PlantState st;
                    st.position_m = s.q.head<3>();
                    st.euler_rad = e.euler_rad;
                    st.velocity_mps = sim::rotationZYX(e.euler_rad).transpose() * s.dq.head<3>();
                    st.rates_radps = e.omega_radps;
                    const Eigen::Vector4d speedSq = Ainv * e.wrench;
                    st.rotorSpeed_radps = speedSq.cwiseMax(0.0).cwiseSqrt();
                    return std::make_pair(st, speedSq.minCoeff());
                };
                const auto [st, smallest] = stateOf(ex);
                QVERIFY2(smallest > 0, "test trajectory needs a negative rotor speed");
                // The same laws and coefficients: the plant's aerodynamic wrench with every rotor at
                // the planner's equal speed is the planner's.
                sim::PlantState equal = st;
                equal.rotorSpeed_radps.setConstant(ex.rotorSpeed_radps);
                const sim::AerodynamicWrench pw = plant.aerodynamicWrench(equal, sim::rotationZYX(st.euler_rad));
                worstLaw = std::max({worstLaw, (pw.force_N - ex.aeroForce_N).norm() / ex.aeroForce_N.norm(),
                                     (pw.moment_Nm - ex.aeroMoment_Nm).norm() / (1e-3 + ex.aeroMoment_Nm.norm())});
                const double thrustAtEqual = plant.wrench(equal.rotorSpeed_radps)[0];
                QVERIFY(std::abs(thrustAtEqual - ex.wrench[0]) <= 1e-9 * ex.wrench[0]);
                const PlantAccelerations p = probe(plant, st);
                const double drag = ex.aeroForce_N.norm();
                smallestDrag = std::min(smallestDrag, drag);
                const Eigen::Vector3d torqueError = af.inertia_kgm2.cwiseProduct(p.omegaDot - ex.omegaDot_radps2);
                worstForce = std::max(worstForce, m * (p.worldAccel - s.d2q.head<3>()).norm() / drag);
                worstTorque = std::max(worstTorque, torqueError.head<2>().norm());
                worstYaw = std::max(worstYaw, std::abs(torqueError[2]));
                // The vacuum's wrench and attitude in the same air: off by about the drag.
                const auto [sv, smallestVacuum] = stateOf(exactFlatState(af, s));
                QVERIFY(smallestVacuum > 0);
                const PlantAccelerations pv = probe(plant, sv);
                vacuumForce = std::min(vacuumForce, m * (pv.worldAccel - s.d2q.head<3>()).norm() / drag);
                // Kinematics of the planner's attitude (five-point differences in time).
                const double h = 1e-3;
                auto at = [&](double x) { return exactFlatState(af, a, tr.evaluate(x)); };
                const Eigen::Vector3d ed = (-at(t + 2 * h).euler_rad + 8 * at(t + h).euler_rad -
                                            8 * at(t - h).euler_rad + at(t - 2 * h).euler_rad) /
                                           (12 * h);
                const Eigen::Vector3d wd = (-at(t + 2 * h).omega_radps + 8 * at(t + h).omega_radps -
                                            8 * at(t - h).omega_radps + at(t - 2 * h).omega_radps) /
                                           (12 * h);
                QVERIFY((sim::eulerRates(ex.euler_rad, ex.omega_radps) - ed).norm() <= 1e-7 * (1 + ed.norm()));
                worstKin = std::max(worstKin, (ex.omegaDot_radps2 - wd).norm() / (1 + wd.norm()));
            }
        }
        qInfo(
            "in the air, relative to |drag| (smallest %.3g N): force error %.2e (vacuum wrench %.3g); torque "
            "error roll/pitch %.2e N m, yaw %.2e N m; omega' against differences %.2e",
            smallestDrag, worstForce, vacuumForce, worstTorque, worstYaw, worstKin);
        qInfo("plant's aerodynamic wrench at the equal rotor speed against the planner's: %.2e relative", worstLaw);
        QVERIFY2(worstLaw <= 1e-12, qPrintable(QString::number(worstLaw)));
        QVERIFY(smallestDrag > 0.2);
        QVERIFY(worstKin <= 1e-6);
        // At the allocation's unequal rotor speeds the closure's errors (flat_map.h): the drag force
        // and the roll/pitch moment at second order in the spread of the speeds (measured 2.2e-4 of
        // |drag|, 9e-6 N m), the yaw moment of the rotors' drag at first order (measured 1.1e-2 N m;
        // the planner leaves it out).
        QVERIFY2(worstForce <= 1e-3, qPrintable(QString::number(worstForce)));
        QVERIFY2(worstTorque <= 1e-4, qPrintable(QString::number(worstTorque)));
        QVERIFY2(worstYaw <= 2e-2, qPrintable(QString::number(worstYaw)));
        // Without the drag the planner's wrench misses about the whole drag.
        QVERIFY2(vacuumForce >= 0.5, qPrintable(QString::number(vacuumForce)));
    }

    void flownPlanNeedsTheWrenchPlannedInTheAir() {
        // A plan flown in closed loop by the simulation (aerodynamics on, a steady wind, ideal motors,
        // no rotor inertia): the wrench the rotors produced (achieved) at the plan's samples against
        // the planner's exact wrench in that air and against the vacuum's.
        Airframe af = octoInAir();
        af.rotorInertia_kgm2 = 0;
        const Eigen::Vector3d wind(5, 0, 0);
        PlannerSettings st;
        st.samples = 60;
        const PlanningContext ctx = makePlanningContext(af, makeVivianiMission(), st, {});
        const Plan p = solvePlan(ctx, ripConstraints(ctx), 20.0);
        QVERIFY(p.feasible() && p.trajectory);
        sim::SimulationSettings ss;
        ss.motorTimeConstant_s = 0;
        ss.plant.rotorAccelerationTorque = false;
        ss.air.enabled = true;
        ss.air.wind_mps = wind;
        ss.attitudeReference = sim::AttitudeReference::Exact;
        ss.estimation.enabled = false;
        ss.detection.mode = sim::DetectionMode::Ideal;
        ss.outputInterval_s = 0;
        sim::SimulationOptions opt;
        opt.startOnReference = true;
        const sim::SimulationResult r = sim::runSimulation(af, *p.trajectory, ss, opt);
        QVERIFY2(!r.crashed, r.crashMessage.c_str());
        const PlannerAerodynamics a = air({wind});
        Eigen::Vector4d sqAir = Eigen::Vector4d::Zero(), sqVac = Eigen::Vector4d::Zero();
        double maxPositionError = 0;
        int n = 0;
        for (const PlanSample& s : p.samples) {
            if (s.t < 2.0 || s.t > p.duration_s - 0.5) continue;  // past the start's transient
            const auto it = std::min_element(r.samples.begin(), r.samples.end(), [&](const auto& x, const auto& y) {
                return std::abs(x.t_s - s.t) < std::abs(y.t_s - s.t);
            });
            QVERIFY(std::abs(it->t_s - s.t) <= 1e-3);
            const Eigen::Vector4d achieved = it->achieved;
            sqAir += (achieved - exactFlatWrench(af, a, s.flat)).cwiseAbs2();
            sqVac += (achieved - exactFlatWrench(af, s.flat)).cwiseAbs2();
            maxPositionError = std::max(maxPositionError, it->positionError_m.norm());
            ++n;
        }
        const Eigen::Vector4d rmsAir = (sqAir / n).cwiseSqrt(), rmsVac = (sqVac / n).cwiseSqrt();
        qInfo(
            "flown in a 5 m/s wind, %d samples, largest position error %.3f m: rms |achieved - planned| in the air "
            "[%.4f N, %.4f %.4f %.4f N m], in the vacuum [%.4f N, %.4f %.4f %.4f N m]",
            n, maxPositionError, rmsAir[0], rmsAir[1], rmsAir[2], rmsAir[3], rmsVac[0], rmsVac[1], rmsVac[2],
            rmsVac[3]);
    }
};

QTEST_APPLESS_MAIN(TestPlanDrag)
#include "test_plan_drag.moc"
