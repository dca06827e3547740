// Simulation plots and panel: the charts hold the run's samples, the offscreen picture renders.
#include <QChart>
#include <QLineSeries>
#include <QTest>

#include "core/airframe.h"
#include "core/sim/reference.h"
#include "core/sim/simulation_json.h"
#include "test_helpers.h"
#include "widgets/simulation_plots.h"

using namespace mavrisk;
using namespace mavrisk::widgets;

namespace {

QLineSeries* findSeries(QChart* chart, const QString& name) {
    for (QAbstractSeries* s : chart->series())
        if (s->name() == name) return qobject_cast<QLineSeries*>(s);
    return nullptr;
}

SimulationRun directRun() {
    const Airframe octo = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
    const sim::ReferenceSpec spec;  // Viviani, a = 1 m, 20 s
    const auto ref = sim::makeReference(spec);
    sim::SimulationSettings s;
    s.faults.push_back({5.0, 2, 0.0});
    SimulationRun run;
    run.planner = "Viviani a = 1 m";
    run.faults = s.faults;
    run.result = sim::runSimulation(octo, *ref, s);
    return run;
}

}  // namespace

class TestSimulationPanel : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void plotsHoldTheSamples() {
        const SimulationRun run = directRun();
        const auto& samples = run.result.samples;
        QVERIFY(samples.size() > 100);
        std::unique_ptr<QChart> position(makePositionChart(run));
        QLineSeries* x = findSeries(position.get(), "x");
        QLineSeries* zRef = findSeries(position.get(), "z ref");
        QVERIFY(x && zRef);
        QCOMPARE(x->count(), static_cast<int>(samples.size()));
        QCOMPARE(x->at(137).y(), samples[137].position_m.x());
        QCOMPARE(zRef->at(500).y(), samples[500].refPosition_m.z());
        QCOMPARE(x->at(500).x(), samples[500].t_s);
        std::unique_ptr<QChart> theta(makeCapacityChart(run));
        QLineSeries* hat3 = findSeries(theta.get(), "theta_hat 3");
        QVERIFY(hat3);
        QCOMPARE(hat3->at(1999).y(), samples[1999].thetaHat[2]);
        QVERIFY(findSeries(theta.get(), "fault 1"));
        QCOMPARE(findSeries(theta.get(), "fault 1")->at(0).x(), 5.0);
        std::unique_ptr<QChart> speeds(makeRotorSpeedChart(run));
        QLineSeries* limit = findSeries(speeds.get(), "omega_max = 874 rad/s");
        QVERIFY(limit);
        QCOMPARE(limit->at(0).y(), run.result.omegaMax_radps[0]);

        const QImage image = renderSimulationPlots(run, QSize(1600, 1000));
        QCOMPARE(image.size(), QSize(1600, 1000));
        // Not blank: the plots drew coloured pixels.
        int coloured = 0;
        for (int y = 0; y < image.height(); y += 4)
            for (int xx = 0; xx < image.width(); xx += 4) {
                const QColor c = image.pixelColor(xx, y);
                if (std::abs(c.red() - c.blue()) > 60) ++coloured;
            }
        QVERIFY2(coloured > 500, qPrintable(QString::number(coloured)));
        image.save("/tmp/simulation-plots.png");
    }
};

QTEST_MAIN(TestSimulationPanel)
#include "test_simulation_panel.moc"
