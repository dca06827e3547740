// Simulation plots and panel: the charts hold the run's samples (the same as a direct
// runSimulation with the panel's settings), Cancel keeps the previous run, bad fault input is
// refused with a message, the readiness selection and worst moment fill the fault events.
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGraphicsLayout>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QLabel>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <functional>
#include <limits>

#include "core/analysis/airframe.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/reference.h"
#include "core/sim/simulation_json.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/mission/detection_choice.h"
#include "widgets/mission/simulation_panel.h"
#include "widgets/mission/simulation_plots.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

QLineSeries* findSeries(QChart* chart, const QString& name) {
    for (QAbstractSeries* s : chart->series())
        if (s->name() == name) return qobject_cast<QLineSeries*>(s);
    return nullptr;
}

std::shared_ptr<const planning::StoredDesign> computeDesign(const Project& p) {
    planning::DesignSettings ds;
    for (const FaultCase& f : enumerateFaultCases(p.airframe.rotorCount(), 1))
        if (f.order() == 1) ds.modes.push_back(f);
    auto s = std::make_shared<planning::StoredDesign>();
    const planning::Mission mission = p.mission ? p.mission->mission : planning::makeVivianiMission();
    const planning::PlannerBlock block = p.planner.value_or(planning::PlannerBlock{});
    s->result = planning::runDesignProcedure(p.airframe, mission, block.settings, ds);
    s->modes = ds.modes;
    s->inputs = designInputsJson(p);
    s->createdAt = "2026-12-13T20:00:00Z";
    return s;
}

// Every text the chart draws (title, tick labels, axis titles, legend or key entries) with its
// rectangle in scene coordinates; `clipped` when part of it lies outside an ancestor that clips its
// children (Qt Charts' legend scrolls entries that do not fit out of its clip) or outside the chart.
struct DrawnText {
    QString text;
    QRectF rect;
    bool clipped = false;
};
std::vector<DrawnText> drawnTexts(QChart* chart) {
    std::vector<DrawnText> out;
    // The chart's white card: its rectangle less the layout's margins.
    qreal l = 0, t = 0, r = 0, b = 0;
    chart->layout()->getContentsMargins(&l, &t, &r, &b);
    const QRectF bounds = chart->mapRectToScene(chart->rect().adjusted(l, t, -r, -b)).adjusted(-0.5, -0.5, 0.5, 0.5);
    std::function<void(QGraphicsItem*)> walk = [&](QGraphicsItem* item) {
        if (!item->isVisible()) return;
        QString text;
        if (auto* t = dynamic_cast<QGraphicsTextItem*>(item)) text = t->toPlainText();
        if (auto* t = dynamic_cast<QGraphicsSimpleTextItem*>(item)) text = t->text();
        if (!text.isEmpty()) {
            DrawnText d{text, item->sceneBoundingRect()};
            d.clipped = !bounds.contains(d.rect);
            for (QGraphicsItem* a = item->parentItem(); a; a = a->parentItem())
                if (a->flags() & QGraphicsItem::ItemClipsChildrenToShape &&
                    !a->sceneBoundingRect().adjusted(-0.5, -0.5, 0.5, 0.5).contains(d.rect))
                    d.clipped = true;
            out.push_back(d);
        }
        for (QGraphicsItem* child : item->childItems()) walk(child);
    };
    walk(chart);
    return out;
}

// At this size every chart shows each of `labels[c]` whole and unclipped, no text
// is elided ("posit...", tick labels "..."), and no two texts overlap.
void checkChartsReadable(SimulationPanel& panel, const std::vector<QStringList>& labels) {
    for (int c = 0; c < 5; ++c) {
        QChart* chart = panel.chart(c);
        const std::vector<DrawnText> texts = drawnTexts(chart);
        QStringList shown;
        int numbers = 0;
        for (const DrawnText& t : texts) {
            QVERIFY2(!t.text.contains("...") && !t.text.contains(QChar(0x2026)),
                     qPrintable(QString("%1: '%2' elided").arg(chart->title(), t.text)));
            if (t.clipped) continue;
            shown << t.text;
            bool ok = false;
            t.text.toDouble(&ok);
            numbers += ok;
        }
        // Tick labels: at least two on each axis.
        QVERIFY2(
            numbers >= 4,
            qPrintable(QString("%1: %2 tick labels (%3)").arg(chart->title()).arg(numbers).arg(shown.join(" | "))));
        for (const QString& label : labels[static_cast<std::size_t>(c)])
            QVERIFY2(shown.contains(label), qPrintable(QString("%1 at %2x%3: '%4' not drawn whole (drawn: %5)")
                                                           .arg(chart->title())
                                                           .arg(panel.width())
                                                           .arg(panel.height())
                                                           .arg(label, shown.join(" | "))));
        for (std::size_t i = 0; i < texts.size(); ++i)
            for (std::size_t j = i + 1; j < texts.size(); ++j)
                QVERIFY2(
                    !texts[i].rect.adjusted(1, 1, -1, -1).intersects(texts[j].rect.adjusted(1, 1, -1, -1)),
                    qPrintable(QString("%1: '%2' overlaps '%3'").arg(chart->title(), texts[i].text, texts[j].text)));
    }
}

// Every point of `name` in `chart` against the samples' values.
template <typename Value>
bool seriesMatches(QChart* chart, const QString& name, const std::vector<sim::SimulationSample>& samples, Value value) {
    QLineSeries* s = findSeries(chart, name);
    if (!s || s->count() != static_cast<int>(samples.size())) return false;
    for (int k = 0; k < s->count(); ++k)
        if (s->at(k).x() != samples[k].t_s || s->at(k).y() != value(samples[k])) return false;
    return true;
}

studio::SimulationRun directRun() {
    const Airframe octo = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
    const sim::ReferenceSpec spec;  // Viviani, a = 1 m, 20 s
    const auto ref = sim::makeReference(spec);
    sim::SimulationSettings s;
    s.faults.push_back({5.0, 2, 0.0});
    studio::SimulationRun run;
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

    // Once, "CRASHED (attitude-limit) at 16.12 s" with the fault at 16.72 s read like the fault's outcome.
    // A crash before the first fault event says so; one after it does not.
    void crashBeforeTheFaultSaysSo() {
        studio::SimulationRun run;
        run.planner = QStringLiteral("RIP");
        run.result.crashed = true;
        run.result.crashReason = sim::CrashReason::AttitudeLimit;
        run.result.crashTime_s = 16.12;
        run.result.settings.faults = {{16.72, 5, 0.0}, {20.0, 2, 0.0}};
        run.faults = run.result.settings.faults;
        const QString before = simulationMetricsText(run);
        QVERIFY2(before.contains(QStringLiteral("CRASHED (attitude-limit) at t = 16.120 s, 0.600 s before the fault "
                                                "(M6 at 16.720 s)")),
                 qPrintable(before));
        run.result.crashTime_s = 17.5;
        const QString after = simulationMetricsText(run);
        QVERIFY2(after.contains(QStringLiteral("CRASHED (attitude-limit) at t = 17.500 s")), qPrintable(after));
        QVERIFY2(!after.contains(QStringLiteral("before the fault")), qPrintable(after));
        run.result.settings.faults.clear();  // no fault at all: nothing to be before
        QVERIFY(!simulationMetricsText(run).contains(QStringLiteral("before the fault")));
    }

    void plotsHoldTheSamples() {
        const studio::SimulationRun run = directRun();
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
        QVERIFY(savePicture(image, "simulation-plots.png"));
    }

    void panelRunsThePlanInTheBackground() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        const auto design = computeDesign(doc.project());
        QVERIFY(doc.setDesign(design, "comparison").accepted());
        SimulationPanel panel(&doc);
        panel.resize(1500, 640);
        QStringList plans;
        for (int i = 0; i < panel.planCombo()->count(); ++i) plans << panel.planCombo()->itemText(i);
        qInfo("plans: %s", qPrintable(plans.join(", ")));
        QVERIFY(plans.contains("RIP") && plans.contains("RSP") && plans.contains("RSP*"));
        panel.planCombo()->setCurrentIndex(panel.planCombo()->findText("RSP"));
        QCOMPARE(doc.selectedPlanner(), QString("RSP"));
        QVERIFY(panel.chart(0)->series().isEmpty());  // no simulation yet

        // Rotor 3 fails at 8 s; exact attitude reference (the panel's default).
        QCOMPARE(panel.attitudeCombo()->currentData().toString(), QString("exact"));
        panel.addFaultEvent(3, 8.0, 0.0);
        QSignalSpy finished(&panel, &SimulationPanel::runFinished);
        QVERIFY(panel.run());
        QVERIFY(panel.isRunning() && !panel.runButton()->isEnabled() && panel.cancelButton()->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(finished.first().first().toBool());
        QVERIFY(doc.simulation());
        const std::shared_ptr<const studio::SimulationRun> first = doc.simulation();
        QCOMPARE(first->planner, QString("RSP"));
        QCOMPARE(static_cast<int>(first->faults.size()), 1);
        QCOMPARE(first->faults[0].rotor, 2);
        QCOMPARE(panel.progressBar()->value(), 1000);

        // The same inputs run directly give the same (deterministic) samples, and the charts hold them.
        QString error;
        const auto request = panel.buildRequest(&error);
        QVERIFY2(request, qPrintable(error));
        QCOMPARE(request->flight.planner, std::string("RSP"));
        // The panel's defaults are the core's plan-flight defaults: the same flight set up by the core.
        const planning::PlannerRun* rsp = planning::findComparisonRun(design->result, "RSP");
        QVERIFY(rsp);
        const PlanFlight core = planFlight(doc.project(), *rsp, {{.time_s = 8.0, .rotor = 2, .capacity = 0.0}});
        QVERIFY(core.settings.attitudeReference == request->flight.settings.attitudeReference);
        QCOMPARE(core.settings.limits.maxTilt_rad, request->flight.settings.limits.maxTilt_rad);
        QVERIFY(core.settings.allocation == request->flight.settings.allocation);
        QVERIFY(core.settings.allocation == sim::AllocationMethod::Prioritised);
        QVERIFY(core.settings.detection == request->flight.settings.detection);
        QVERIFY(core.settings.attitudeError == request->flight.settings.attitudeError);
        QCOMPARE(core.options.errorSampleTimes_s, request->flight.options.errorSampleTimes_s);
        const sim::SimulationResult direct = flyPlan(doc.airframe(), core);
        const auto& samples = first->result.samples;
        QCOMPARE(samples.size(), direct.samples.size());
        QCOMPARE(first->result.metrics.rmsPositionError_m, direct.metrics.rmsPositionError_m);
        QCOMPARE(first->result.crashed, direct.crashed);
        QVERIFY(seriesMatches(panel.chart(0), "x", direct.samples,
                              [](const sim::SimulationSample& s) { return s.position_m.x(); }));
        QVERIFY(seriesMatches(panel.chart(0), "z ref", direct.samples,
                              [](const sim::SimulationSample& s) { return s.refPosition_m.z(); }));
        QVERIFY(seriesMatches(panel.chart(1), "|e|", direct.samples,
                              [](const sim::SimulationSample& s) { return s.positionError_m.norm(); }));
        QVERIFY(seriesMatches(panel.chart(2), "rotor 3", direct.samples,
                              [](const sim::SimulationSample& s) { return s.speed_radps[2]; }));
        QVERIFY(seriesMatches(panel.chart(3), "theta_hat 3", direct.samples,
                              [](const sim::SimulationSample& s) { return s.thetaHat[2]; }));
        QVERIFY(seriesMatches(panel.chart(4), "R", direct.samples,
                              [](const sim::SimulationSample& s) { return s.rates_radps.z(); }));
        QVERIFY(findSeries(panel.chart(1), "fault 1"));
        QCOMPARE(findSeries(panel.chart(1), "fault 1")->at(0).x(), 8.0);
        QVERIFY(panel.metricsText().contains("RSP") && panel.metricsText().contains("RMS error"));
        qInfo("%s", qPrintable(panel.metricsText()));
        QVERIFY(savePicture(panel.grab(), "simulation-panel.png"));

        // Every key entry (rotor names M1..M8), tick label and axis title is drawn
        // whole, at the size of the documentation's screenshot (the dock 1018 x 509), at this test's size and
        // in the 1280 x 800 window's mission layout (890 px wide; the dock scrolls below 504 px).
        QStringList rotors;
        for (int i = 1; i <= 8; ++i) rotors << QStringLiteral("M%1").arg(i);
        const QString fault = QStringLiteral("M3 fails, 8.00 s");
        std::vector<QStringList> labels = {{"x", "y", "z", "reference", "x, y, z [m]", "t [s]"},
                                           {"|e|", fault, "|e| [m]", "t [s]"},
                                           rotors + QStringList{"ω_max 874", "ω [rad/s]", "t [s]"},
                                           rotors + QStringList{"θ [0..1]", "t [s]"},
                                           {"P", "Q", "R", "rate [rad/s]", "t [s]"}};
        if (first->result.crashed) labels[1] << QStringLiteral("crash, %1 s").arg(first->result.crashTime_s, 0, 'f', 2);
        for (const QSize size : {QSize(1018, 490), QSize(1500, 640), QSize(890, 400)}) {
            panel.resize(size);
            panel.show();
            QVERIFY(QTest::qWaitForWindowExposed(&panel));
            QCoreApplication::processEvents();
            qInfo("panel %dx%d, chart %.0fx%.0f", panel.width(), panel.height(), panel.chart(0)->size().width(),
                  panel.chart(0)->size().height());
            QVERIFY(savePicture(panel.grab(),
                                QStringLiteral("simulation-panel-%1x%2.png").arg(size.width()).arg(size.height())));
            checkChartsReadable(panel, labels);
            if (QTest::currentTestFailed()) return;
        }

        // Cancel: the previous run stays in the document and on the plots.
        panel.clearFaultEvents();
        panel.addFaultEvent(5, 3.0, 0.0);
        QVERIFY(panel.run());
        panel.cancel();
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 20000);
        QCOMPARE(doc.simulation(), first);
        QVERIFY(seriesMatches(panel.chart(0), "x", direct.samples,
                              [](const sim::SimulationSample& s) { return s.position_m.x(); }));
        QVERIFY(panel.runButton()->isEnabled());
        // The bar does not stay part-filled after Cancel, and the status of a run
        // of one project does not stay when another is opened.
        QCOMPARE(panel.progressBar()->value(), 0);
        QVERIFY(panel.findChild<QLabel*>("simulationStage")->text().startsWith("Cancelled"));
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QCOMPARE(panel.findChild<QLabel*>("simulationStage")->text(), QString());
    }

    // Once, the charts of a second run were clipped: rotor speeds and capacity lost their right part
    // and their keys. After two runs in a row, at the 1280 x 800 window's dock size and at the
    // screenshot's, every chart fills its view and draws its texts whole.
    void chartsWholeAfterASecondRun() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QVERIFY(doc.setDesign(computeDesign(doc.project()), "comparison").accepted());
        SimulationPanel panel(&doc);
        panel.resize(890, 400);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        panel.planCombo()->setCurrentIndex(panel.planCombo()->findText("RSP"));
        QSignalSpy finished(&panel, &SimulationPanel::runFinished);
        panel.addFaultEvent(3, 8.0, 0.0);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        panel.clearFaultEvents();
        panel.addFaultEvent(5, 10.0, 0.0);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 2, 60000);
        QVERIFY(finished.at(1).first().toBool());
        QStringList rotors;
        for (int i = 1; i <= 8; ++i) rotors << QStringLiteral("M%1").arg(i);
        const std::vector<QStringList> labels = {{"x", "y", "z", "reference", "x, y, z [m]", "t [s]"},
                                                 {"|e|", "|e| [m]", "t [s]"},
                                                 rotors + QStringList{"ω [rad/s]", "t [s]"},
                                                 rotors + QStringList{"θ [0..1]", "t [s]"},
                                                 {"P", "Q", "R", "rate [rad/s]", "t [s]"}};
        for (const QSize size : {QSize(890, 400), QSize(1018, 490)}) {
            panel.resize(size);
            QCoreApplication::processEvents();
            QVERIFY(savePicture(
                panel.grab(), QStringLiteral("simulation-second-run-%1x%2.png").arg(size.width()).arg(size.height())));
            for (int c = 0; c < 5; ++c) {
                const QSizeF chart = panel.chart(c)->size(), view = panel.chartView(c)->viewport()->size();
                QVERIFY2(std::abs(chart.width() - view.width()) <= 1 && std::abs(chart.height() - view.height()) <= 1,
                         qPrintable(QStringLiteral("%1: chart %2 x %3 in a view of %4 x %5")
                                        .arg(panel.chart(c)->title())
                                        .arg(chart.width())
                                        .arg(chart.height())
                                        .arg(view.width())
                                        .arg(view.height())));
            }
            checkChartsReadable(panel, labels);
            if (QTest::currentTestFailed()) return;
        }
    }

    // Fault rows are the project's simulation block: a bad cell is refused with the row and the value
    // named, and the block and the table stay as they were.
    void badFaultInputIsRefused_data() {
        QTest::addColumn<int>("column");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("mentions");
        QTest::newRow("rotor 0") << 0 << "0"
                                 << "rotor '0' does not exist";
        QTest::newRow("rotor 9") << 0 << "9"
                                 << "rotor '9' does not exist (the airframe has 8 rotors";
        QTest::newRow("not a rotor") << 0 << "two"
                                     << "rotor 'two'";
        QTest::newRow("capacity above 1") << 2 << "1.5"
                                          << "capacity '1.5' must be in [0, 1]";
        QTest::newRow("capacity below 0") << 2 << "-0.1"
                                          << "capacity '-0.1'";
        QTest::newRow("negative time") << 1 << "-1"
                                       << "time [s] '-1' must be a number >= 0";
        QTest::newRow("time nan") << 1 << "nan"
                                  << "time [s] 'nan'";
    }
    void badFaultInputIsRefused() {
        QFETCH(int, column);
        QFETCH(QString, text);
        QFETCH(QString, mentions);
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        static const auto design = computeDesign(doc.project());
        QVERIFY(doc.setDesign(design, "comparison").accepted());
        SimulationPanel panel(&doc);
        panel.addFaultEvent(1, 2.0, 0.0);  // a good row first: the message names the second
        panel.addFaultEvent(4, 3.0, 0.5);
        QVERIFY(doc.project().simulation);
        const sim::SimulationSetup before = *doc.project().simulation;
        QCOMPARE(int(before.settings.faults.size()), 2);
        const int undoSteps = doc.undoStack()->count();
        panel.faultTable()->item(1, column)->setText(text);
        QVERIFY2(panel.message().contains("fault 2: ") && panel.message().contains(mentions),
                 qPrintable(panel.message()));
        QVERIFY(*doc.project().simulation == before);  // nothing stored
        QCOMPARE(doc.undoStack()->count(), undoSteps);
        QCOMPARE(panel.faultTable()->item(1, 0)->text(), QString("4"));  // the form shows the block again
        QCOMPARE(panel.faultTable()->item(1, 2)->text(), QString("0.5"));
        QVERIFY(!doc.simulation());
    }

    // The dock's settings and fault events are the project's simulation block: each change one undo
    // step, saved with the project and shown again when it is opened; the defaults are not written.
    void settingsAreTheProjectsSimulationBlock() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QVERIFY(!doc.project().simulation);
        SimulationPanel panel(&doc);
        QVERIFY(!doc.project().simulation);  // showing the defaults stores nothing
        panel.estimationCheck()->setChecked(false);
        QVERIFY(doc.project().simulation && !doc.project().simulation->settings.estimation.enabled);
        QVERIFY(!doc.project().simulation->attitudeReferenceGiven && !doc.project().simulation->maxTiltGiven);
        panel.attitudeCombo()->setCurrentIndex(panel.attitudeCombo()->findData("small-angle"));
        QVERIFY(doc.project().simulation->attitudeReferenceGiven);
        QVERIFY(doc.project().simulation->settings.attitudeReference == sim::AttitudeReference::SmallAngle);
        panel.addFaultEvent(3, 6.5, 0.0, sim::FaultKind::Stopped);
        const std::vector<sim::FaultEvent> expected{{6.5, 2, 0.0, sim::FaultKind::Stopped}};
        QVERIFY(doc.project().simulation->settings.faults == expected);

        // Undo walks back one change at a time and the form follows.
        doc.undoStack()->undo();
        QCOMPARE(panel.faultTable()->rowCount(), 0);
        QVERIFY(doc.project().simulation->settings.faults.empty());
        doc.undoStack()->undo();
        QCOMPARE(panel.attitudeCombo()->currentData().toString(), QString("exact"));
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        QCOMPARE(panel.faultTable()->rowCount(), 1);
        QCOMPARE(panel.faultTable()->item(0, 2)->text(), QString("stopped"));

        // Saved and opened again: the same block, the same form.
        const QString path = dir.filePath("saved.json");
        doc.saveAs(path);
        studio::Document reopened;
        reopened.openFile(path);
        QVERIFY(reopened.project().simulation == doc.project().simulation);
        SimulationPanel second(&reopened);
        QVERIFY(!second.estimationCheck()->isChecked());
        QCOMPARE(second.attitudeCombo()->currentData().toString(), QString("small-angle"));
        QCOMPARE(second.faultTable()->rowCount(), 1);
        QCOMPARE(second.faultTable()->item(0, 0)->text(), QString("3"));
        // The CLI flies the block's events by default: the same flight as the dock's (core/project/flight.h).
        QVERIFY(reopened.project().simulation->settings.faults == expected);
    }

    void detectionAllocationAndAttitudeErrorAreUndoableSettings() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        SimulationPanel panel(&doc);
        QCOMPARE(panel.detectionCombo()->currentData().toString(), QString("rls"));
        QCOMPARE(panel.allocationCombo()->currentData().toString(), QString("prioritised"));
        QCOMPARE(panel.attitudeErrorCombo()->currentData().toString(), QString("tilt-prioritised"));
        QVERIFY(!panel.detectionDelaySpin()->isEnabled());
        panel.detectionDelaySpin()->setValue(0.3);
        panel.detectionCombo()->setCurrentIndex(panel.detectionCombo()->findData("delay"));
        QVERIFY(panel.detectionDelaySpin()->isEnabled());
        QVERIFY(doc.project().simulation && doc.project().simulation->detectionGiven);
        QVERIFY(doc.project().simulation->settings.detection.mode == sim::DetectionMode::Delay);
        QCOMPARE(doc.project().simulation->settings.detection.delay_s, 0.3);
        panel.allocationCombo()->setCurrentIndex(panel.allocationCombo()->findData("pinv"));
        QVERIFY(doc.project().simulation->allocationGiven);
        QVERIFY(planFlightSettings(doc.project()).allocation == sim::AllocationMethod::PseudoInverse);
        panel.attitudeErrorCombo()->setCurrentIndex(panel.attitudeErrorCombo()->findData("geometric"));
        QVERIFY(planFlightSettings(doc.project()).attitudeError == sim::AttitudeErrorLaw::Geometric);
        // Each change is one undo step; the form follows.
        doc.undoStack()->undo();
        QCOMPARE(panel.attitudeErrorCombo()->currentData().toString(), QString("tilt-prioritised"));
        doc.undoStack()->undo();
        QCOMPARE(panel.allocationCombo()->currentData().toString(), QString("prioritised"));
        doc.undoStack()->undo();
        QCOMPARE(panel.detectionCombo()->currentData().toString(), QString("rls"));
        QVERIFY(planFlightSettings(doc.project()).detection.mode == sim::DetectionMode::Rls);
    }

    // A flight in the air: the airspeed and aerodynamic-force plots hold its samples and show in the
    // dock; a flight in the vacuum hides them.
    void airPlotsHoldTheSamplesOfAFlightInTheAir() {
        Airframe octo = makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec);
        octo.aerodynamics.bodyDragCoefficient = {1.0, 1.0, 1.2};
        octo.aerodynamics.referenceArea_m2 = {0.05, 0.05, 0.1};
        octo.aerodynamics.rotorDragCoefficient = 8e-5;
        const sim::ReferenceSpec spec;  // Viviani, a = 1 m, 20 s
        const auto ref = sim::makeReference(spec);
        sim::SimulationSettings settings;
        settings.air.enabled = true;
        settings.air.wind_mps = {4, -3, 0};
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = "Viviani a = 1 m";
        run->result = sim::runSimulation(octo, *ref, settings);
        const auto& samples = run->result.samples;
        QVERIFY(samples.size() > 100);
        QCOMPARE(samples[300].wind_mps.norm(), 5.0);  // steady wind: 5 m/s throughout
        std::unique_ptr<QChart> air(makeAirspeedChart(*run));
        QVERIFY(seriesMatches(air.get(), "airspeed", samples,
                              [](const sim::SimulationSample& x) { return x.airVelocity_mps.norm(); }));
        QVERIFY(seriesMatches(air.get(), "wind", samples,
                              [](const sim::SimulationSample& x) { return x.wind_mps.norm(); }));
        std::unique_ptr<QChart> force(makeAerodynamicForceChart(*run));
        for (int k = 0; k < 3; ++k)
            QVERIFY(seriesMatches(force.get(), QStringLiteral("F_%1").arg(QChar("xyz"[k])), samples,
                                  [k](const sim::SimulationSample& x) { return x.aeroForce_N[k]; }));
        // The drag opposes the airspeed: in the body frame F . v_air < 0 once the vehicle moves through the air.
        QVERIFY(samples[500].aeroForce_N.dot(samples[500].airVelocity_mps) < 0);

        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        SimulationPanel panel(&doc);
        QVERIFY(panel.chartView(5)->isHidden() && panel.chartView(6)->isHidden());  // no flight yet
        doc.setSimulation(run);
        QVERIFY(!panel.chartView(5)->isHidden() && !panel.chartView(6)->isHidden());
        QVERIFY(findSeries(panel.chart(5), "airspeed"));
        QCOMPARE(panel.chart(6)->title(), QString("Aerodynamic force (body frame)"));
        panel.resize(1500, 900);
        QVERIFY(savePicture(panel.grab(), "simulation-panel-air.png"));
        auto vacuum = std::make_shared<studio::SimulationRun>(directRun());
        doc.setSimulation(vacuum);
        QVERIFY(panel.chartView(5)->isHidden() && panel.chartView(6)->isHidden());
        std::unique_ptr<QChart> none(makeAirspeedChart(*vacuum));
        QVERIFY(none->series().isEmpty());
        QVERIFY(none->title().contains("aerodynamics off"));
    }

    // The air of the flights: aerodynamics, wind and turbulence are the block's keys, each change one
    // undo step; a wind beyond the plausible bound is refused.
    void airIsAnUndoableSetting() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        SimulationPanel panel(&doc);
        QVERIFY(!panel.aerodynamicsCheck()->isChecked() && !panel.windSpin(0)->isEnabled());
        panel.aerodynamicsCheck()->setChecked(true);
        QVERIFY(doc.project().simulation && doc.project().simulation->settings.air.enabled);
        QVERIFY(panel.windSpin(0)->isEnabled());
        panel.windSpin(0)->setValue(6);
        emit panel.windSpin(0)->editingFinished();
        QVERIFY(doc.project().simulation->settings.air.wind_mps == Eigen::Vector3d(6, 0, 0));
        panel.turbulenceSeedSpin()->setValue(9);
        panel.turbulenceCombo()->setCurrentIndex(panel.turbulenceCombo()->findData("moderate"));
        const sim::TurbulenceSettings& t = doc.project().simulation->settings.air.turbulence;
        QVERIFY(t.enabled && t.intensity == sim::TurbulenceIntensity::Moderate && t.seed == std::uint64_t{9});
        // 40 m/s on two axes is 57 m/s: refused, the block keeps its wind.
        const int steps = doc.undoStack()->count();
        panel.windSpin(1)->setValue(40);
        panel.windSpin(0)->setValue(40);
        emit panel.windSpin(0)->editingFinished();
        QCOMPARE(doc.undoStack()->count(), steps);
        QVERIFY(doc.project().simulation->settings.air.wind_mps == Eigen::Vector3d(6, 0, 0));
        QCOMPARE(panel.windSpin(0)->value(), 6.0);
        doc.undoStack()->undo();
        QCOMPARE(panel.turbulenceCombo()->currentData().toString(), QString());
        doc.undoStack()->undo();
        QCOMPARE(panel.windSpin(0)->value(), 0.0);
        doc.undoStack()->undo();
        QVERIFY(!panel.aerodynamicsCheck()->isChecked());
        QVERIFY(!doc.project().simulation || doc.project().simulation->settings.air == sim::AerodynamicsSettings{});
    }

    // The detection choice of both docks: "plan default" keeps the settings it is given, a mode
    // replaces theirs, and only delay takes the spin box's delay.
    void detectionChoiceOntoSettings() {
        DetectionChoice choice(true);
        sim::DetectionSettings base;
        base.mode = sim::DetectionMode::Rls;
        base.threshold = 0.3;
        base.delay_s = 0.7;
        QVERIFY(!choice.mode());
        QVERIFY(!choice.delaySpin()->isEnabled());
        QVERIFY(choice.settings(base) == base);
        choice.delaySpin()->setValue(1.25);
        choice.combo()->setCurrentIndex(choice.combo()->findData("ideal"));
        QVERIFY(!choice.delaySpin()->isEnabled());
        sim::DetectionSettings ideal = base;
        ideal.mode = sim::DetectionMode::Ideal;
        QVERIFY(choice.settings(base) == ideal);
        choice.combo()->setCurrentIndex(choice.combo()->findData("delay"));
        QVERIFY(choice.delaySpin()->isEnabled());
        const sim::DetectionSettings delay = choice.settings(base);
        QVERIFY(delay.mode == sim::DetectionMode::Delay);
        QCOMPARE(delay.delay_s, 1.25);
        QCOMPARE(delay.threshold, 0.3);
        choice.setSettings(base);
        QCOMPARE(choice.combo()->currentData().toString(), QString("rls"));
        QCOMPARE(choice.delaySpin()->value(), 0.7);
        QVERIFY(!choice.delaySpin()->isEnabled());
        DetectionChoice withoutDefault(false);
        QCOMPARE(withoutDefault.combo()->findData(QString()), -1);
        QCOMPARE(withoutDefault.combo()->count(), 4);
    }

    // A stopped motor is a row with "stopped" in the capacity column, both ways.
    void stoppedMotorRows() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        static const auto design = computeDesign(doc.project());
        QVERIFY(doc.setDesign(design, "comparison").accepted());
        SimulationPanel panel(&doc);
        panel.addFaultEvent(3, 6.0, 0.0, sim::FaultKind::Stopped);
        QCOMPARE(panel.faultTable()->item(0, 2)->text(), QString("stopped"));
        panel.addFaultEvent(5, 7.0, 0.4);
        panel.addFaultEvent(1, 8.0, 0.0);
        panel.faultTable()->item(2, 2)->setText(" Stopped ");  // typed by hand
        QString error;
        const auto request = panel.buildRequest(&error);
        QVERIFY2(request, qPrintable(error));
        const std::vector<sim::FaultEvent>& f = request->flight.settings.faults;
        QCOMPARE(int(f.size()), 3);
        QVERIFY(f[0].kind == sim::FaultKind::Stopped && f[0].rotor == 2 && f[0].time_s == 6.0);
        QVERIFY(f[1].kind == sim::FaultKind::Capacity && f[1].capacity == 0.4);
        QVERIFY(f[2].kind == sim::FaultKind::Stopped && f[2].rotor == 0);
    }

    void faultEventsFromTheReadinessMap() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        const auto design = computeDesign(doc.project());
        QVERIFY(doc.setDesign(design, "comparison").accepted());
        SimulationPanel panel(&doc);
        panel.planCombo()->setCurrentIndex(panel.planCombo()->findText("RIP"));
        // Nothing selected: refused with a message.
        QVERIFY(!panel.useReadinessSelection());
        QVERIFY(panel.message().contains("no fault selected"));

        FaultCase m5;
        m5.faults.push_back({4, 0.0});
        doc.setCurrentFault(m5);
        doc.setCurrentTime(5.5);
        QVERIFY(panel.useReadinessSelection());
        QCOMPARE(panel.faultTable()->rowCount(), 1);
        QCOMPARE(panel.faultTable()->item(0, 0)->text(), QString("5"));
        QCOMPARE(panel.faultTable()->item(0, 1)->text().toDouble(), 5.5);
        QCOMPARE(panel.faultTable()->item(0, 2)->text().toDouble(), 0.0);

        // Worst moment of M5 on the RIP plan: the sample of its most negative margin.
        const planning::PlannerRun* rip = planning::findComparisonRun(design->result, "RIP");
        std::size_t mode = 0;
        while (mode < design->modes.size() && (design->modes[mode] != m5)) ++mode;
        QVERIFY(mode < design->modes.size());
        double worst = std::numeric_limits<double>::infinity(), at = -1;
        for (std::size_t k = 0; k < rip->readiness.size(); ++k)
            if (rip->readiness[k][mode] < worst) worst = rip->readiness[k][mode], at = rip->plan.samples[k].t;
        QVERIFY(panel.useWorstMoment());
        QCOMPARE(panel.faultTable()->rowCount(), 1);
        QCOMPARE(panel.faultTable()->item(0, 0)->text(), QString("5"));
        QVERIFY(std::abs(panel.faultTable()->item(0, 1)->text().toDouble() - at) < 1e-3);
        QCOMPARE(doc.currentTime(), at);
        qInfo("M5 on RIP: worst margin %.4g at t = %.3f s", worst, at);

        // A fault that is not a mode of interest (a double fault) has no margins.
        FaultCase m12;
        m12.faults = {{0, 0.0}, {1, 0.0}};
        doc.setCurrentFault(m12);
        QVERIFY(!panel.useWorstMoment());
        QVERIFY2(panel.message().contains("not a mode of interest"), qPrintable(panel.message()));
    }
};

QTEST_MAIN(TestSimulationPanel)
#include "test_simulation_panel.moc"
