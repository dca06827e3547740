// Closed-loop flights: the paper's fault story (octocopter PPNNPPNN, Viviani curve, rotor 3 fails
// at t = 5 s), several fault events, crashes with a reason, cancellation and bad settings.
#include <QtTest>
#include <cmath>

#include "core/analysis/airframe.h"
#include "core/base/errors.h"
#include "core/sim/reference.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"

using namespace mavrisk;
using namespace mavrisk::sim;

namespace {

Airframe octo() { return makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec); }

SimulationResult flyViviani(bool fault, bool estimation,
                            AllocationMethod allocation = AllocationMethod::PseudoInverse) {
    const ReferenceSpec spec;  // Viviani, a = 1 m, z0 = 3 m, 20 s
    const auto ref = makeReference(spec);
    SimulationSettings s;
    s.estimation.enabled = estimation;
    s.allocation = allocation;
    if (fault) s.faults.push_back({5.0, 2, 0.0});
    SimulationOptions o;
    o.errorSampleTimes_s = referenceErrorSampleTimes(spec);
    return runSimulation(octo(), *ref, s, o);
}

// Cancels once the job has polled it `after` times; counts the polls after that.
class CancelAfter : public ProgressSink {
public:
    explicit CancelAfter(int after) : after_(after) {}
    void report(double fraction, std::string_view) override { lastFraction = fraction; }
    bool isCancelled() const override {
        ++polls;
        return polls > after_;
    }
    mutable int polls = 0;
    double lastFraction = 0;

private:
    int after_;
};

}  // namespace

class TestSimFlight : public QObject {
    Q_OBJECT

private slots:
    void faultIgnorantDegradesAndRlsRecovers() {
        const SimulationResult healthy = flyViviani(false, true);
        const SimulationResult ignorant = flyViviani(true, false);
        const SimulationResult rls = flyViviani(true, true);
        for (const SimulationResult* r : {&healthy, &ignorant, &rls}) QVERIFY2(!r->crashed, r->crashMessage.c_str());
        const double eh = healthy.metrics.rmsPositionError_m, ei = ignorant.metrics.rmsPositionError_m,
                     er = rls.metrics.rmsPositionError_m;
        qInfo("rms position error: healthy %.4f m, fault-ignorant %.4f m, RLS %.4f m", eh, ei, er);
        qInfo("e_R (49) over 21 waypoints: healthy %.3f m, fault-ignorant %.3f m, RLS %.3f m", healthy.metrics.eR_m,
              ignorant.metrics.eR_m, rls.metrics.eR_m);
        QCOMPARE(healthy.metrics.errorSamples, 21);
        QVERIFY2(eh < 0.05, qPrintable(QString::number(eh)));
        QVERIFY2(ei > 5 * eh && ignorant.metrics.maxPositionError_m > 0.3, qPrintable(QString::number(ei)));
        QVERIFY2(er < 2.5 * eh, qPrintable(QString::number(er)));
        QVERIFY(rls.metrics.eR_m < 0.3 * ignorant.metrics.eR_m);

        // theta_3 is diagnosed: near 0 at the end, settled within the 5 % band a few seconds after.
        QCOMPARE(int(rls.metrics.settling.size()), 1);
        const FaultSettling& f = rls.metrics.settling.front();
        QCOMPARE(f.eventTime_s, 5.0);
        QVERIFY(f.faultedSettled);
        qInfo("theta_3 settles within 5 %% after %.3f s, all rotors after %s s", f.faultedSettlingTime_s,
              f.settled ? qPrintable(QString::number(f.settlingTime_s)) : "never");
        QVERIFY2(f.faultedSettlingTime_s < 4.0, qPrintable(QString::number(f.faultedSettlingTime_s)));
        QVERIFY(rls.samples.back().thetaHat[2] < 0.05);
        QVERIFY(healthy.metrics.settling.empty() && ignorant.metrics.settling.empty());
        // The healthy estimate never leaves the band (no false alarm).
        double worstHealthy = 0;
        for (const SimulationSample& x : healthy.samples)
            worstHealthy = std::max(worstHealthy, (x.thetaHat.array() - 1).abs().maxCoeff());
        QVERIFY2(worstHealthy < 0.05, qPrintable(QString::number(worstHealthy)));
    }

    void boundedLeastSquaresAllocationFliesTheStoryToo() {
        const SimulationResult pinv = flyViviani(true, true);
        const SimulationResult bvls = flyViviani(true, true, AllocationMethod::BoundedLeastSquares);
        QVERIFY(!bvls.crashed);
        QCOMPARE(bvls.allocation, std::string("bvls"));
        qInfo("RLS flight rms error: pinv %.4f m, bvls %.4f m", pinv.metrics.rmsPositionError_m,
              bvls.metrics.rmsPositionError_m);
        QVERIFY(bvls.metrics.rmsPositionError_m < 1.5 * pinv.metrics.rmsPositionError_m);
    }

    // A dead motor (kind stopped) on the paper's flight: the speed of rotor 3 decays through the
    // 20 ms lag, the record shows its actuator capacity 0, the CW rotor's stop kicks the yaw rate
    // negative (harder than the same flight without the reaction torque), and only an estimator
    // regressing on the expected speeds sees the fault.
    void stoppedMotorOnThePapersFlight() {
        const ReferenceSpec spec;
        const auto ref = makeReference(spec);
        SimulationSettings s;
        s.outputInterval_s = 0;  // every step
        s.duration_s = 12;
        s.faults.push_back({5.0, 2, 0.0, FaultKind::Stopped});
        const auto fly = [&](RegressorSpeeds speeds, bool reaction) {
            SimulationSettings x = s;
            x.estimation.regressorSpeeds = speeds;
            x.plant.rotorAccelerationTorque = reaction;
            return runSimulation(octo(), *ref, x);
        };
        const SimulationResult expected = fly(RegressorSpeeds::Expected, true);
        const SimulationResult measured = fly(RegressorSpeeds::Measured, true);
        const SimulationResult paperPlant = fly(RegressorSpeeds::Expected, false);
        QVERIFY2(!expected.crashed, expected.crashMessage.c_str());

        const SimulationSample& atFault = expected.samples[5000];
        QCOMPARE(atFault.t_s, 5.0);
        QCOMPARE(atFault.thetaTrue[2], 0.0);
        QCOMPARE(expected.samples[4999].thetaTrue[2], 1.0);
        const double w0 = atFault.speed_radps[2];
        for (int k : {10, 50, 100}) {  // the exact first-order decay, whatever the allocation commands
            const SimulationSample& x = expected.samples[5000 + k];
            QVERIFY(x.speedCommand_radps[2] > 100);
            QVERIFY2(std::abs(x.speed_radps[2] - w0 * std::exp(-k * 1e-3 / 0.02)) < 1e-6 * w0,
                     qPrintable(QString("%1 ms: %2").arg(k).arg(x.speed_radps[2])));
        }

        const auto minYawRate = [](const SimulationResult& r) {
            double lowest = 0;
            for (int k = 5000; k < 5300; ++k) lowest = std::min(lowest, r.samples[k].rates_radps.z());
            return lowest;
        };
        const double kick = minYawRate(expected), kickPaper = minYawRate(paperPlant);
        qInfo(
            "stopped rotor 3: lowest yaw rate in the 0.3 s after the stop %.4f rad/s (without the reaction "
            "torque %.4f rad/s)",
            kick, kickPaper);
        QVERIFY(kick < 0 && kick < 2 * kickPaper);

        const double hatExpected = expected.samples.back().thetaHat[2],
                     hatMeasured = measured.samples.back().thetaHat[2];
        qInfo("theta_hat_3 at 12 s: expected speeds %.3f, measured speeds %.3f; settled (expected) %s", hatExpected,
              hatMeasured,
              expected.metrics.settling.front().faultedSettled
                  ? qPrintable(QString::number(expected.metrics.settling.front().faultedSettlingTime_s))
                  : "never");
        QVERIFY(hatExpected < 0.05 && expected.metrics.settling.front().faultedSettled);
        QVERIFY(hatMeasured > 0.9 && !measured.metrics.settling.front().faultedSettled);
    }

    void severalFaultEventsAreTracked() {
        const auto ref = makeHoldTrajectory(Eigen::Vector4d(0, 0, 3, 0), 14.0);
        SimulationSettings s;
        s.faults = {{6.0, 4, 0.0}, {2.0, 0, 0.5}};  // unsorted on purpose: rotor 1 at 50 %, later rotor 5 off
        const SimulationResult r = runSimulation(octo(), *ref, s);
        QVERIFY2(!r.crashed, r.crashMessage.c_str());
        QCOMPARE(int(r.metrics.settling.size()), 2);
        QCOMPARE(r.metrics.settling[0].eventTime_s, 2.0);
        QCOMPARE(r.metrics.settling[1].eventTime_s, 6.0);
        const SimulationSample& mid = r.samples[int(5.9 / s.outputInterval_s)];
        QCOMPARE(mid.thetaTrue[0], 0.5);
        QCOMPARE(mid.thetaTrue[4], 1.0);
        const SimulationSample& last = r.samples.back();
        QCOMPARE(last.thetaTrue[4], 0.0);
        QVERIFY2(std::abs(last.thetaHat[0] - 0.5) < 0.05 && last.thetaHat[4] < 0.05,
                 qPrintable(QString("%1 %2").arg(last.thetaHat[0]).arg(last.thetaHat[4])));
        QVERIFY(r.metrics.maxPositionError_m < 0.3);
    }

    void losingEveryRotorEndsOnTheGround() {
        const auto ref = makeHoldTrajectory(Eigen::Vector4d(0, 0, 2, 0), 10.0);
        SimulationSettings s;
        for (int i = 0; i < 8; ++i) s.faults.push_back({1.0, i, 0.0});
        const SimulationResult r = runSimulation(octo(), *ref, s);
        QVERIFY(r.crashed);
        QCOMPARE(r.crashReason, CrashReason::GroundContact);
        const double expected = 1.0 + std::sqrt(2 * 2.0 / 9.81);  // free fall from 2 m
        QVERIFY2(std::abs(r.crashTime_s - expected) < 2e-3, qPrintable(QString::number(r.crashTime_s)));
        QVERIFY(QString::fromStdString(r.crashMessage).contains("ground"));
        // The speed at impact with its centimetres per second, not "-6.26416".
        const QRegularExpressionMatch speed =
            QRegularExpression(R"(vertical speed (-?\d+\.\d+) m/s)").match(QString::fromStdString(r.crashMessage));
        QVERIFY2(speed.hasMatch(), r.crashMessage.c_str());
        QCOMPARE(speed.captured(1).section('.', 1).size(), 2);
        QVERIFY(r.metrics.simulatedTime_s < 1.7);
    }

    void trackingLossAndTiltEndTheRun() {
        // A quadcopter cannot hold yaw or attitude after losing a rotor (Sec. 3.3.1): the run
        // ends with a crash reason rather than flying on.
        const Airframe quad = makeSymmetricAirframe(findPreset("quad-pnpn")->spec);
        const auto ref = makeHoldTrajectory(Eigen::Vector4d(0, 0, 20, 0), 20.0);
        SimulationSettings s;
        s.faults.push_back({1.0, 0, 0.0});
        const SimulationResult r = runSimulation(quad, *ref, s);
        QVERIFY(r.crashed);
        QVERIFY(r.crashReason != CrashReason::None);
        QVERIFY(!r.crashMessage.empty());
        QVERIFY(r.crashTime_s > 1.0 && r.crashTime_s < 20.0);
    }

    void cancelStopsPromptly() {
        // The longest flight a run accepts (kMaxDuration_s): 3.6e6 steps.
        const auto ref = makeHoldTrajectory(Eigen::Vector4d(0, 0, 3, 0), 3600.0);
        SimulationSettings s;
        CancelAfter sink(20);
        QVERIFY_THROWS_EXCEPTION(CancelledError, runSimulation(octo(), *ref, s, {}, &sink));
        // The job polls every 256 steps and stops at the first poll that sees the request.
        QCOMPARE(sink.polls, 21);
        QVERIFY(sink.lastFraction < 0.001);
    }

    void badSettingsNameTheField_data() {
        QTest::addColumn<QString>("what");
        QTest::addColumn<QString>("field");
        QTest::newRow("zero step") << "step=0"
                                   << "simulation.step";
        QTest::newRow("negative duration") << "duration=-1"
                                           << "simulation.duration";
        QTest::newRow("unknown rotor") << "fault rotor=9"
                                       << "simulation.faults[0].rotor";
        QTest::newRow("capacity above 1") << "fault capacity=1.5"
                                          << "simulation.faults[0].capacity";
        QTest::newRow("motor faster than step") << "motor=0.0001"
                                                << "simulation.motor_time_constant";
        QTest::newRow("ideal motors with the reaction torque") << "motor=0"
                                                               << "simulation.motor_time_constant";
        QTest::newRow("negative noise") << "gyro=-1"
                                        << "simulation.noise.gyro";
        QTest::newRow("zero memory") << "memory=0"
                                     << "simulation.estimation.memory";
    }
    void badSettingsNameTheField() {
        QFETCH(QString, what);
        QFETCH(QString, field);
        SimulationSettings s;
        if (what == "step=0") s.step_s = 0;
        if (what == "duration=-1") s.duration_s = -1;
        if (what == "fault rotor=9") s.faults.push_back({5.0, 8, 0.0});
        if (what == "fault capacity=1.5") s.faults.push_back({5.0, 2, 1.5});
        if (what == "motor=0.0001") s.motorTimeConstant_s = 1e-4;
        if (what == "motor=0") s.motorTimeConstant_s = 0;
        if (what == "gyro=-1") s.noise.gyro_radps = -1;
        if (what == "memory=0") s.estimation.memory_s = 0;
        const auto ref = makeHoldTrajectory(Eigen::Vector4d(0, 0, 3, 0), 1.0);
        try {
            runSimulation(octo(), *ref, s);
            QFAIL("no error");
        } catch (const ValidationError& e) {
            QCOMPARE(QString::fromStdString(e.field()), field);
            if (what == "fault rotor=9") QVERIFY(QString(e.what()).contains("rotor 9 does not exist"));
            if (what == "motor=0")
                QVERIFY(QString(e.what()).contains("simulation.plant.rotor_acceleration_torque false"));
        }
    }
};

QTEST_APPLESS_MAIN(TestSimFlight)
#include "test_sim_flight.moc"
