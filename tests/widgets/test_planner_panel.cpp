// Planner comparison panel: a run in the background fills the tables with exactly the engine's
// numbers, the result is stored in the project (save + reopen shows the same tables), a cancelled
// second run leaves the previous result intact while the event loop keeps turning, clear + undo,
// and the fault-mode list syntax.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <cmath>

#include "core/base/errors.h"
#include "core/base/table.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/planning/plan_report.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/mission/planner_panel.h"
#include "widgets/mission/planner_settings_form.h"
#include "widgets/mission/simulation_panel.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

QString fmt(double v, const char* spec = "%.4g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return QString::fromLatin1(buf);
}

// The engine's result for the document's inputs, computed here directly.
planning::DesignResult directRun(const studio::Document& doc, std::optional<planning::WrenchModel> model = {}) {
    planning::PlannerBlock block = doc.plannerOrDefault();
    if (model) block.settings.wrenchModel = *model;
    planning::DesignSettings design;
    design.modes = planning::plannerModes(block, doc.airframe().rotorCount());
    design.rotorFailureProbability = block.rotorFailureProbability;
    design.minimumModeProbability = block.minimumModeProbability;
    design.rspStarMaxRounds = block.rspStarMaxRounds;
    return planning::runDesignProcedure(doc.airframe(), doc.missionOrDefault().mission, block.settings, design);
}

// The moderate mission (Viviani a = 3 m, rest at the ends) with one mode, 80 samples and the time
// search starting at 16 s: both designs in a few seconds.
QString smallProject(const QTemporaryDir& dir) {
    Project p = loadProject(projectPath("octo-viviani-3m.json").toStdString());
    p.planner->modes = {"M1"};
    p.planner->settings.samples = 80;
    p.planner->settings.timeSearch.min_s = 16;  // the minimum times are 18.4-18.8 s: fewer bracket trials
    const QString path = dir.filePath("small.json");
    saveProject(p, path.toStdString());
    return path;
}

// A results table read by row and column: each cell's text, its value (Qt::UserRole) and tooltip.
struct ShownCell {
    QModelIndex index;
    QString text() const { return index.data().toString(); }
    QVariant data(int role) const { return index.data(role); }
};
struct ShownTable {
    QTableView* view;
    int rowCount() const { return view->model()->rowCount(); }
    int columnCount() const { return view->model()->columnCount(); }
    ShownCell item(int row, int column) const { return {view->model()->index(row, column)}; }
};

QString allTables(const PlannerPanel& panel) {
    QString s;
    for (int t = 0; t < PlannerPanel::TableCount; ++t) s += panel.tableText(static_cast<PlannerPanel::Table>(t));
    return s;
}

}  // namespace

class TestPlannerPanel : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void openingAProjectShowsNoFalseError() {
        // The panel exists before any project is open (0 rotors); opening one
        // showed "max_order: must be between 0 and the rotor count 0, got 1".
        studio::Document doc;
        PlannerPanel panel(&doc);
        QCOMPARE(panel.message(), QString());
        QVERIFY(!panel.findChild<QLabel*>("plannerMessage")->isVisibleTo(&panel));
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QCOMPARE(panel.message(), QString());
        QVERIFY(!panel.findChild<QLabel*>("plannerMessage")->isVisibleTo(&panel));
        QCOMPARE(panel.findChild<QCheckBox*>("rotorMode1")->isChecked(), true);
        // A message about one project does not stay when another is opened.
        QVERIFY(!panel.settings()->setModeChoice(PlannerSettingsForm::List, "M1, M9").isEmpty());
        QVERIFY(!panel.message().isEmpty());
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QCOMPARE(panel.message(), QString());
    }

    void modeChoicesAreUndoableEdits() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        PlannerPanel panel(&doc);
        QCOMPARE(panel.settings()->modeChoice(), PlannerSettingsForm::List);  // the project lists M1
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::List, "M1, M3, 2+5, M4:40%").isEmpty());
        QCOMPARE(doc.project().planner->modes, (std::vector<std::string>{"M1", "M3", "M25", "4:0.4"}));
        QCOMPARE(doc.undoStack()->undoText(), QString("Fault modes: M1, M3, M25, M4:40%"));
        QVERIFY(panel.findChild<QCheckBox*>("rotorMode3")->isChecked());
        QVERIFY(!panel.findChild<QCheckBox*>("rotorMode2")->isChecked());
        // The rotor check boxes edit the list.
        panel.findChild<QCheckBox*>("rotorMode2")->setChecked(true);
        QCOMPARE(doc.project().planner->modes.back(), std::string("M2"));
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::AllDouble).isEmpty());
        QCOMPARE(doc.project().planner->modes.size(), std::size_t(28));
        QCOMPARE(panel.settings()->modeChoice(), PlannerSettingsForm::AllDouble);
        QVERIFY(!panel.settings()->setModeChoice(PlannerSettingsForm::List, "M1, M9").isEmpty());  // refused: 8 rotors
        QVERIFY(panel.message().startsWith("fault modes, item 2 'M9'"));
        QCOMPARE(doc.project().planner->modes.size(), std::size_t(28));
        QVERIFY(panel.settings()->setFailureProbabilities(std::vector<double>(8, 0.01), 1e-3).isEmpty());
        QCOMPARE(doc.project().planner->minimumModeProbability, 1e-3);
        QVERIFY(panel.settings()->setRspStarMaxRounds(4).isEmpty());
        QVERIFY(!panel.settings()->setRspStarMaxRounds(0).isEmpty());
        QCOMPARE(doc.project().planner->rspStarMaxRounds, 4);
        QCOMPARE(doc.undoStack()->count(), 5);  // list, M2 box, all double, probabilities, rounds
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QCOMPARE(doc.project().planner->modes, std::vector<std::string>{"M1"});
        QCOMPARE(panel.settings()->modeChoice(), PlannerSettingsForm::List);
        QCOMPARE(doc.project().planner->rspStarMaxRounds, 10);
    }

    void runStoresTheEngineResultAndCancelKeepsIt() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        PlannerPanel panel(&doc);
        panel.resize(1100, 800);
        QVERIFY(panel.banner().startsWith("No planner comparison"));
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::AllSingle).isEmpty());
        QCOMPARE(panel.settings()->modeChoice(), PlannerSettingsForm::AllSingle);

        // The event loop keeps turning while the job runs.
        int ticks = 0;
        QTimer timer;
        timer.setInterval(10);
        connect(&timer, &QTimer::timeout, [&] { ++ticks; });
        timer.start();
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QSignalSpy progress(panel.job(), &studio::JobSignals::progressChanged);
        const int commands = doc.undoStack()->count();
        QTest::mouseClick(panel.findChild<QPushButton*>("runComparison"), Qt::LeftButton);
        QVERIFY(panel.isRunning());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        const int ticksDuringRun = ticks;
        timer.stop();
        QVERIFY(finished.at(0).at(0).toBool());
        qInfo("first run: %d timer ticks, %d progress reports, stage '%s'", ticksDuringRun, int(progress.count()),
              qPrintable(panel.stageText()));
        QVERIFY(ticksDuringRun > 0);
        QVERIFY(progress.count() > 0);
        // The stage text names the step and planner.
        bool namedStep = false;
        for (const auto& args : progress) namedStep = namedStep || args.at(1).toString().startsWith("(");
        QVERIFY(namedStep);

        // Stored in the project as one undoable command; current.
        QVERIFY(doc.project().design);
        QCOMPARE(doc.undoStack()->count(), commands + 1);
        QCOMPARE(doc.undoStack()->undoText(), QString("Planner comparison (8 modes, T = 17.00 s)"));
        QVERIFY(doc.designIsCurrent());
        QVERIFY(panel.banner().isEmpty());
        const auto stored = doc.project().design;
        QCOMPARE(stored->modes.size(), std::size_t(8));

        // The tables hold exactly the engine's numbers.
        const planning::DesignResult direct = directRun(doc);
        QVERIFY(direct.rip.tMin_s);
        qInfo("RIP T_min %.4f s, comparison time %.4f s", *direct.rip.tMin_s, direct.comparisonTime_s);
        QVERIFY(std::abs(*direct.rip.tMin_s - 16.21) <= 0.05);
        const ShownTable minTable{panel.table(PlannerPanel::MinimumTimes)};
        std::vector<const planning::PlannerRun*> searched{&direct.rip};
        for (const auto& p : direct.rcp) searched.push_back(&p);
        if (direct.rcpIntersection) searched.push_back(&*direct.rcpIntersection);
        if (direct.rsp) searched.push_back(&*direct.rsp);
        QCOMPARE(minTable.rowCount(), static_cast<int>(searched.size()));
        QCOMPARE(minTable.rowCount(), 11);  // RIP, 8 RCP, RCP over all, RSP
        for (int i = 0; i < minTable.rowCount(); ++i) {
            const planning::PlannerRun& p = *searched[static_cast<std::size_t>(i)];
            const int n = p.plan.waypointCount;
            QCOMPARE(n, 21);
            QCOMPARE(minTable.item(i, 0).text(), QString::fromStdString(p.name));
            QCOMPARE(minTable.item(i, 1).data(Qt::UserRole).toDouble(), *p.tMin_s);
            QCOMPARE(minTable.item(i, 1).text(), fmt(*p.tMin_s, "%.2f"));
            QCOMPARE(minTable.item(i, 2).data(Qt::UserRole).toDouble(), p.plan.eR_m);
            QCOMPARE(minTable.item(i, 3).data(Qt::UserRole).toDouble(), p.plan.eR_m / n);
            QCOMPARE(minTable.item(i, 4).data(Qt::UserRole).toDouble(), p.plan.ePsi_rad);
            QCOMPARE(minTable.item(i, 5).data(Qt::UserRole).toDouble(), p.plan.ePsi_rad / n);
            QCOMPARE(minTable.item(i, 2).text(), fmt(p.plan.eR_m));
        }
        QCOMPARE(minTable.item(0, 1).text(), QString("16.21"));
        const ShownTable cmp{panel.table(PlannerPanel::AtComparison)};
        QCOMPARE(cmp.rowCount(), static_cast<int>(direct.atComparison.size()));
        QCOMPARE(cmp.columnCount(), 4 + 8);
        for (int i = 0; i < cmp.rowCount(); ++i) {
            const planning::PlannerRun& run = direct.atComparison[static_cast<std::size_t>(i)];
            QCOMPARE(cmp.item(i, 0).text(), QString::fromStdString(run.name));
            QCOMPARE(cmp.item(i, 2).data(Qt::UserRole).toDouble(), run.plan.eR_m);
            QCOMPARE(cmp.item(i, 3).data(Qt::UserRole).toDouble(), run.plan.ePsi_rad);
            for (int m = 0; m < 8; ++m) {
                const auto& v = run.violations[static_cast<std::size_t>(m)];
                QCOMPARE(cmp.item(i, 4 + m).data(Qt::UserRole).toInt(), v.pairs);
                QCOMPARE(cmp.item(i, 4 + m).text(), QString("%1/%2").arg(v.pairs).arg(v.samples));
            }
        }
        QVERIFY(panel.caption(PlannerPanel::AtComparison).contains("T = 17.00 s"));
        QVERIFY(panel.caption(PlannerPanel::AtComparison).contains("(sample, inequality) pairs / distinct samples"));
        QCOMPARE(ShownTable{panel.table(PlannerPanel::StepLog)}.rowCount(), static_cast<int>(direct.steps.size()));
        QCOMPARE(ShownTable{panel.table(PlannerPanel::RspStar)}.item(1, 0).text(), QString("RSP*"));
        QCOMPARE(ShownTable{panel.table(PlannerPanel::RspStar)}.item(1, 10).text(),
                 direct.rspStarClean ? QString("yes") : QString("no"));
        const QString shownText = allTables(panel);
        qInfo("%s", qPrintable(panel.tableText(PlannerPanel::MinimumTimes)));
        qInfo("%s", qPrintable(panel.tableText(PlannerPanel::AtComparison)));
        QVERIFY(savePicture(panel.grab(), "planner_panel.png"));
        panel.showTable(PlannerPanel::AtComparison);
        QVERIFY(savePicture(panel.grab(), "planner_panel_comparison.png"));
        panel.showTable(PlannerPanel::RspStar);
        QVERIFY(savePicture(panel.grab(), "planner_panel_rsp.png"));
        panel.showTable(PlannerPanel::StepLog);
        QVERIFY(savePicture(panel.grab(), "planner_panel_steps.png"));
        panel.showTable(PlannerPanel::MinimumTimes);

        // Selecting a row selects the planner everywhere.
        panel.table(PlannerPanel::AtComparison)->selectRow(cmp.rowCount() - 2);
        QCOMPARE(doc.selectedPlanner(), cmp.item(cmp.rowCount() - 2, 0).text());

        // Export: the table as CSV, the result as the CLI's JSON.
        QTemporaryDir dir;
        QVERIFY(panel.exportTable(PlannerPanel::MinimumTimes, dir.filePath("t.csv")).isEmpty());
        QFile csv(dir.filePath("t.csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        QCOMPARE(QString::fromUtf8(csv.readLine()).trimmed(),
                 QString("planner,T_min [s],e_R [m],e_R/N [m],e_ψ [rad],e_ψ/N [rad],feasible,inequalities per sample"));
        const QString firstRow = QString::fromUtf8(csv.readLine()).trimmed();
        QCOMPARE(firstRow.section(',', 0, 0), QString("RIP"));
        QCOMPARE(firstRow.section(',', 1, 1), QString::number(*direct.rip.tMin_s, 'g', 12));  // full precision
        QVERIFY(panel.exportTable(PlannerPanel::MinimumTimes, dir.filePath("r.json")).isEmpty());
        QFile json(dir.filePath("r.json"));
        QVERIFY(json.open(QIODevice::ReadOnly));
        const auto j = nlohmann::json::parse(json.readAll().toStdString());
        QCOMPARE(j.at("comparison_time").get<double>(), direct.comparisonTime_s);

        // Saved with the project and shown again after reopening.
        const QString path = dir.filePath("with-result.json");
        doc.saveAs(path);
        {
            studio::Document reopened;
            reopened.openFile(path);
            QVERIFY(reopened.project().design);
            QVERIFY(reopened.designIsCurrent());
            PlannerPanel again(&reopened);
            QCOMPARE(allTables(again), shownText);
            QVERIFY(again.banner().isEmpty());
        }

        // A second run with changed settings, cancelled mid-way: the previous result stays.
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::AllDouble).isEmpty());
        QVERIFY(panel.banner().contains("stale"));
        const int commandsBefore = doc.undoStack()->count();
        ticks = 0;
        timer.start();
        progress.clear();
        finished.clear();
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(progress.count() >= 2, 60000);  // running for a while
        QVERIFY(panel.isRunning());
        QElapsedTimer sinceCancel;
        sinceCancel.start();
        const qsizetype reportsBeforeCancel = progress.count();
        const QString stageAtCancel = progress.last().at(1).toString();
        QTest::mouseClick(panel.findChild<QPushButton*>("cancelComparison"), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 10000);
        const qint64 cancelLatency = sinceCancel.elapsed();
        timer.stop();
        qInfo("cancelled run: %d timer ticks, last stage before cancel '%s', worker idle %lld ms after Cancel", ticks,
              qPrintable(stageAtCancel), static_cast<long long>(cancelLatency));
        QVERIFY(ticks > 0);
        // Cancel stops the design procedure within its current step (stages read "(c) RCP M3: ..."):
        // nothing after the cancel reports a step beyond the next one, and the run never completes.
        QVERIFY2(stageAtCancel.startsWith('(') && stageAtCancel.size() > 2, qPrintable(stageAtCancel));
        for (qsizetype i = reportsBeforeCancel; i < progress.count(); ++i) {
            const QString stage = progress.at(i).at(1).toString();
            QVERIFY2(stage.size() > 1 && stage[1] <= QChar(stageAtCancel[1].unicode() + 1),
                     qPrintable(stageAtCancel + QStringLiteral(" -> ") + stage));
            QVERIFY(progress.at(i).at(0).toDouble() < 1.0);
        }
        QCOMPARE(finished.count(), 0);  // nothing delivered
        QVERIFY(doc.project().design == stored);
        QCOMPARE(doc.undoStack()->count(), commandsBefore);
        QCOMPARE(allTables(panel), shownText);
        QVERIFY(panel.stageText().startsWith("Cancelled"));
        QCOMPARE(panel.progressBar()->value(), 0);  // not left part-filled
        QVERIFY(panel.banner().contains("stale"));

        // Clear + undo.
        QTest::mouseClick(panel.findChild<QPushButton*>("clearResults"), Qt::LeftButton);
        QVERIFY(!doc.project().design);
        QCOMPARE(ShownTable{panel.table(PlannerPanel::MinimumTimes)}.rowCount(), 0);
        QVERIFY(panel.banner().startsWith("No planner comparison"));
        doc.undoStack()->undo();
        QVERIFY(doc.project().design == stored);
        QCOMPARE(allTables(panel), shownText);
        // Undo of the mode change makes the result current again.
        doc.undoStack()->undo();
        QVERIFY(doc.designIsCurrent());
        QVERIFY(panel.banner().isEmpty());
    }

    void failureProbabilitiesDropImprobableModes() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        PlannerPanel panel(&doc);
        // P(single) = 0.01 * 0.99^7 = 9.3e-3 stays, P(M12) = 1e-4 * 0.99^6 = 9.4e-5 is dropped.
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::List, "M1, M2, 1+2").isEmpty());
        QVERIFY(panel.settings()->setFailureProbabilities(std::vector<double>(8, 0.01), 1e-3).isEmpty());
        panel.settings()->setFixedTime(17.0);  // one QP per planner: quick
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(finished.at(0).at(0).toBool());
        const auto& stored = *doc.project().design;
        QCOMPARE(stored.result.modes.size(), std::size_t(2));
        QCOMPARE(stored.result.droppedModes, std::vector<std::string>{"M12"});
        QCOMPARE(stored.modes.size(), std::size_t(2));  // the cases behind the kept modes only
        QCOMPARE(QString::fromStdString(stored.modes[1].name()), QString("M2"));
        QVERIFY(std::abs(stored.result.modes[0].probability - 0.01 * std::pow(0.99, 7)) < 1e-15);
        QCOMPARE(ShownTable{panel.table(PlannerPanel::AtComparison)}.columnCount(), 4 + 2);
        QVERIFY(ShownTable{panel.table(PlannerPanel::StepLog)}.item(0, 1).text().contains("dropped as improbable: 1"));
    }

    void fixedTimeRunsEveryPlannerThere() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        PlannerPanel panel(&doc);
        panel.settings()->setFixedTime(18.0);
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(finished.at(0).at(0).toBool());
        const auto& r = doc.project().design->result;
        QCOMPARE(r.comparisonTime_s, 18.0);
        QCOMPARE(ShownTable{panel.table(PlannerPanel::MinimumTimes)}.rowCount(), 0);
        QVERIFY(panel.caption(PlannerPanel::MinimumTimes).contains("fixed time"));
        QVERIFY(panel.caption(PlannerPanel::AtComparison).contains("T = 18.00 s"));
        panel.settings()->setFixedTime(-1.0);
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith("fixed time: '-1'"));
    }

    // Drag in the exact wrench and the design winds are the planner block's keys, each change one
    // undo step; a malformed or implausible wind is refused naming its entry.
    void plannerAirIsAnUndoableSetting() {
        studio::Document doc;
        doc.openFile(projectPath("octo-moderate.json"));
        PlannerPanel panel(&doc);
        auto* air = panel.findChild<QCheckBox*>("plannerAerodynamics");
        auto* winds = panel.findChild<QLineEdit*>("designWinds");
        QVERIFY(air && winds);
        QVERIFY(!air->isChecked() && !winds->isEnabled());
        air->setChecked(true);
        QVERIFY(doc.project().planner->settings.aerodynamics.enabled);
        QCOMPARE(doc.undoStack()->undoText(), QString("Planner with drag, calm air"));
        QVERIFY(winds->isEnabled());
        winds->setText("5,0,0; 0, -3.5, 0");
        emit winds->editingFinished();
        const auto& set = doc.project().planner->settings.aerodynamics.designWinds_mps;
        QCOMPARE(set.size(), std::size_t(2));
        QVERIFY(set[0] == Eigen::Vector3d(5, 0, 0) && set[1] == Eigen::Vector3d(0, -3.5, 0));
        QCOMPARE(doc.undoStack()->undoText(), QString("Planner with drag, 2 design wind(s)"));
        const int steps = doc.undoStack()->count();
        winds->setText("5,0,0; 7,1");
        emit winds->editingFinished();
        QCOMPARE(doc.undoStack()->count(), steps);
        QVERIFY2(panel.message().contains("planner.design_winds[1]"), qPrintable(panel.message()));
        winds->setText("60,0,0");
        emit winds->editingFinished();
        QCOMPARE(doc.undoStack()->count(), steps);
        QVERIFY2(panel.message().contains("design_winds[0]"), qPrintable(panel.message()));
        QCOMPARE(winds->text(), QString("5,0,0; 0,-3.5,0"));  // the block's winds shown again
        doc.undoStack()->undo();
        QVERIFY(doc.project().planner->settings.aerodynamics.designWinds_mps.empty());
        doc.undoStack()->undo();
        QVERIFY(!air->isChecked());
        QVERIFY(!doc.project().planner || !doc.project().planner->settings.aerodynamics.enabled);
    }

    // Contingency-ready plans are the planner block's require_contingency: the check box and the grid
    // step are one undo step each; a step <= 0 is refused naming the field, and nothing is pushed.
    void requireContingencyIsAnUndoableSetting() {
        studio::Document doc;
        doc.openFile(projectPath("octo-moderate.json"));
        PlannerPanel panel(&doc);
        auto* box = panel.findChild<QCheckBox*>("requireContingency");
        auto* step = panel.findChild<QLineEdit*>("contingencyStep");
        QVERIFY(box && step);
        QVERIFY(!box->isChecked() && !step->isEnabled());
        const int before = doc.undoStack()->index();
        box->setChecked(true);
        QVERIFY(doc.project().planner && doc.project().planner->requireContingency);
        QVERIFY(doc.project().planner->requireContingency->enabled);
        QCOMPARE(doc.project().planner->requireContingency->step_s, 0.25);
        QCOMPARE(doc.undoStack()->index(), before + 1);
        QCOMPARE(doc.undoStack()->undoText(), QString("Contingency-ready plans, grid step 0.25 s"));
        QVERIFY(step->isEnabled());
        step->setText("2");
        emit step->editingFinished();
        QCOMPARE(doc.project().planner->requireContingency->step_s, 2.0);
        QCOMPARE(doc.undoStack()->index(), before + 2);
        step->setText("0");
        emit step->editingFinished();
        QCOMPARE(doc.undoStack()->index(), before + 2);
        QVERIFY2(panel.message().contains("planner.require_contingency.step"), qPrintable(panel.message()));
        QCOMPARE(step->text(), QString("2"));  // the block's step shown again
        // The run takes it from the block (planProject reads the planner block).
        PlanRequest request;
        QVERIFY(panel.findChild<PlannerSettingsForm*>()->fillRequest(request).isEmpty());
        QVERIFY(!request.requireContingency);
        doc.undoStack()->undo();
        QCOMPARE(doc.project().planner->requireContingency->step_s, 0.25);
        QCOMPARE(step->text(), QString("0.25"));
        doc.undoStack()->undo();
        QVERIFY(!box->isChecked());
        QVERIFY(!doc.project().planner || !doc.project().planner->requireContingency ||
                !doc.project().planner->requireContingency->enabled);
        QCOMPARE(doc.undoStack()->index(), before);
    }

    // A run with the requirement on shows what it cost in the minimum-times table, from the engine's
    // result stored in the project.
    void contingencyReadyRunShowsItsCost() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(smallProject(dir));
        PlannerPanel panel(&doc);
        QVERIFY(panel.settings()->setRequireContingency(true, 4.0, "ideal").isEmpty());
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        QVERIFY(finished.at(0).at(0).toBool());
        const planning::DesignResult& r = doc.project().design->result;
        QVERIFY(r.rip.contingency && r.rsp && r.rsp->contingency);
        QCOMPARE(r.rip.contingency->step_s, 4.0);
        QCOMPARE(r.rip.contingency->detection, std::string("ideal"));
        const QString shown = panel.tableText(PlannerPanel::MinimumTimes);
        qInfo("%s", qPrintable(shown));
        QVERIFY(shown.contains("T_min without contingency"));
        QVERIFY(shown.contains("cost"));
        QVERIFY(shown.contains(fmt(*r.rip.contingency->plainTMin_s, "%.2f")));
        QVERIFY(shown.contains(
            r.rip.contingency->status == planning::ContingencySearch::Status::Ready ? "ready" : "no complete"));
    }

    void wrenchModelChoiceIsAnUndoableEditTheRunUses() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        PlannerPanel panel(&doc);
        auto* combo = panel.findChild<QComboBox*>("wrenchModel");
        QVERIFY(combo);
        QCOMPARE(panel.settings()->wrenchModel(), planning::WrenchModel::Linearised);
        combo->setCurrentIndex(combo->findData(static_cast<int>(planning::WrenchModel::Exact)));
        QCOMPARE(doc.project().planner->settings.wrenchModel, planning::WrenchModel::Exact);
        QCOMPARE(doc.undoStack()->undoText(), QString("Wrench model: exact"));
        panel.settings()->setFixedTime(18.0);
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        QVERIFY(finished.at(0).at(0).toBool());
        const auto& r = doc.project().design->result;
        QCOMPARE(r.wrenchModel, planning::WrenchModel::Exact);
        for (const auto& run : r.atComparison) {
            QCOMPARE(run.plan.wrenchModel, planning::WrenchModel::Exact);
            if (!run.plan.samples.empty()) QCOMPARE(run.plan.samples[5].wrench, run.plan.samples[5].exactWrench);
        }
        doc.undoStack()->undo();  // the stored result
        doc.undoStack()->undo();  // the wrench model
        QCOMPARE(doc.project().planner->settings.wrenchModel, planning::WrenchModel::Linearised);
        QCOMPARE(panel.settings()->wrenchModel(), planning::WrenchModel::Linearised);
    }

    void bothWrenchModelsSideBySideShowTheEngineValues() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(smallProject(dir));
        PlannerPanel panel(&doc);
        QCOMPARE(ShownTable{panel.table(PlannerPanel::WrenchModels)}.rowCount(), 0);
        panel.settings()->setBothModels(true);
        QVERIFY(panel.findChild<QCheckBox*>("bothWrenchModels")->isChecked());
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QSignalSpy progress(panel.job(), &studio::JobSignals::progressChanged);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        QVERIFY(finished.at(0).at(0).toBool());
        // The stored result is the project's (linearised) model; the exact one ran in the same job.
        QCOMPARE(doc.project().design->result.wrenchModel, planning::WrenchModel::Linearised);
        QVERIFY(panel.otherModelDesign());
        QCOMPARE(panel.otherModelDesign()->wrenchModel, planning::WrenchModel::Exact);
        bool sawExactStage = false;
        for (const auto& args : progress)
            sawExactStage = sawExactStage || args.at(1).toString().startsWith("exact model, (");
        QVERIFY(sawExactStage);

        // The engine, called here directly on both models.
        const planning::DesignResult lin = directRun(doc);
        const planning::DesignResult exact = directRun(doc, planning::WrenchModel::Exact);
        const std::vector<planning::WrenchModelRow> rows = planning::compareWrenchModels(lin, exact);
        const ShownTable t{panel.table(PlannerPanel::WrenchModels)};
        QCOMPARE(t.rowCount(), static_cast<int>(rows.size()));
        QCOMPARE(t.columnCount(), 8);
        QVERIFY(rows.size() >= 3);  // RIP, RCP M1, RSP, RSP*
        bool anyCost = false;
        for (int i = 0; i < t.rowCount(); ++i) {
            const planning::WrenchModelRow& r = rows[static_cast<std::size_t>(i)];
            QCOMPARE(t.item(i, 0).text(), QString::fromStdString(r.name));
            QVERIFY(r.inLinearised && r.inExact);
            if (r.tMinLinearised_s && r.tMinExact_s) {
                anyCost = true;
                QCOMPARE(t.item(i, 1).data(Qt::UserRole).toDouble(), *r.tMinLinearised_s);
                QCOMPARE(t.item(i, 2).data(Qt::UserRole).toDouble(), *r.tMinExact_s);
                QCOMPARE(t.item(i, 1).text(), fmt(*r.tMinLinearised_s, "%.2f"));
                QCOMPARE(t.item(i, 3).data(Qt::UserRole).toDouble(), *r.tMinExact_s - *r.tMinLinearised_s);
                if (r.name == "RIP") {  // the designs' own step (b)
                    QCOMPARE(*r.tMinLinearised_s, *lin.rip.tMin_s);
                    QCOMPARE(*r.tMinExact_s, *exact.rip.tMin_s);
                }
            } else {
                QCOMPARE(t.item(i, 3).text(), QString("–"));
            }
            QCOMPARE(t.item(i, 4).data(Qt::UserRole).toDouble(), r.linearisedPlanOnLinearised);
            QCOMPARE(t.item(i, 5).data(Qt::UserRole).toDouble(), r.linearisedPlanOnExact);
            QCOMPARE(t.item(i, 6).data(Qt::UserRole).toDouble(), r.exactPlanOnLinearised);
            QCOMPARE(t.item(i, 7).data(Qt::UserRole).toDouble(), r.exactPlanOnExact);
            const double m = r.exactPlanOnExact;  // 4 decimals, 3 significant digits below 1e-3, 0 within 1e-6
            QCOMPARE(t.item(i, 7).text(), QString::fromStdString(measuredText(m, 1e-6)));
            // Independent of the table: the rows are the planners' own worst margins.
            const planning::PlannerRun* l = planning::findComparisonRun(lin, r.name);
            const planning::PlannerRun* e = planning::findComparisonRun(exact, r.name);
            QVERIFY(l && e);
            QCOMPARE(r.linearisedPlanOnExact, l->worstMarginExact);
            QCOMPARE(r.exactPlanOnExact, e->worstMarginExact);
        }
        QVERIFY(anyCost);
        // RCP M1 made on the exact wrench holds M1's set on it at every sample (the SCP's promise).
        const auto rcp = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.name == "RCP M1"; });
        QVERIFY(rcp != rows.end());
        QVERIFY2(rcp->exactPlanOnExact >= -1e-6, qPrintable(QString::number(rcp->exactPlanOnExact)));
        QVERIFY(panel.caption(PlannerPanel::WrenchModels).contains("The project uses the linearised model"));
        panel.showTable(PlannerPanel::WrenchModels);
        panel.resize(1100, 700);
        QVERIFY(savePicture(panel.grab(), "planner_panel_wrench_models.png"));
        qInfo("%s", qPrintable(panel.tableText(PlannerPanel::WrenchModels)));

        // The side-by-side belongs to the stored result it was run with: undo hides it, redo shows it.
        const QString shown = panel.tableText(PlannerPanel::WrenchModels);
        doc.undoStack()->undo();
        QVERIFY(!panel.otherModelDesign());
        QCOMPARE(ShownTable{panel.table(PlannerPanel::WrenchModels)}.rowCount(), 0);
        doc.undoStack()->redo();
        QCOMPARE(panel.tableText(PlannerPanel::WrenchModels), shown);
        // A run without the other model says how to get it; undoing that run brings the pair back.
        panel.settings()->setBothModels(false);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 2, 120000);
        QVERIFY(panel.caption(PlannerPanel::WrenchModels).startsWith("Not computed"));
        QCOMPARE(ShownTable{panel.table(PlannerPanel::WrenchModels)}.rowCount(), 0);
        doc.undoStack()->undo();
        QCOMPARE(panel.tableText(PlannerPanel::WrenchModels), shown);
    }

    // Once, after undoing an airframe edit the Simulation dock still called the plan stale while the
    // Planner dock had no banner, and "Done in 21.08 s ... T = 35.41 s" stayed after undoing the run and
    // after opening another project. Both docks follow the document's designIsCurrent(), and the
    // status line speaks only of the design the project holds.
    void staleFlagsAndStatusFollowUndoAndOpen() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(smallProject(dir));
        PlannerPanel panel(&doc);
        SimulationPanel simulation(&doc);
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        QVERIFY(finished.at(0).at(0).toBool());
        QVERIFY2(panel.stageText().startsWith("Done in"), qPrintable(panel.stageText()));
        auto stale = [&] { return panel.banner().contains("stale") || simulation.planInfoText().contains("stale"); };
        auto bothStale = [&] {
            return panel.banner().contains("stale") && simulation.planInfoText().contains("stale");
        };
        QVERIFY(!stale());
        QVERIFY(simulation.planInfoText().startsWith("T = "));

        Airframe heavier = doc.airframe();
        heavier.mass_kg *= 1.1;
        QVERIFY(doc.editAirframe(heavier, "Heavier").message().isEmpty());
        QVERIFY(!doc.designIsCurrent());
        QVERIFY2(bothStale(), qPrintable(panel.banner() + " | " + simulation.planInfoText()));
        doc.undoStack()->undo();
        QVERIFY(doc.designIsCurrent());
        QVERIFY2(!stale(), qPrintable(panel.banner() + " | " + simulation.planInfoText()));
        QVERIFY(panel.stageText().startsWith("Done in"));  // still the design shown

        doc.undoStack()->undo();  // the run's result goes
        QVERIFY(!doc.project().design);
        QVERIFY2(panel.stageText().isEmpty(), qPrintable(panel.stageText()));
        QVERIFY(panel.banner().startsWith("No planner comparison"));
        doc.undoStack()->redo();
        QVERIFY(doc.project().design);
        QVERIFY(!stale());

        doc.openFile(projectPath("quad-pnpn.json"));
        QVERIFY2(panel.stageText().isEmpty(), qPrintable(panel.stageText()));
        QVERIFY(panel.banner().startsWith("No planner comparison"));
        QVERIFY(simulation.planInfoText().startsWith("No planner comparison"));
    }

    // Once, choosing "all double faults" made the stored result stale and its banner, shown above Run,
    // pushed Run and the settings down: the next click landed on the banner. Run, the mode choices and
    // the wrench-model box stay where they were when the banner or a message comes and goes.
    void runAndSettingsStayPutWhenTheBannerAppears() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(smallProject(dir));
        PlannerPanel panel(&doc);
        panel.resize(1200, 420);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
        QVERIFY(doc.designIsCurrent());
        QTRY_VERIFY(!panel.findChild<QLabel*>("plannerBanner")->isVisible());
        QWidget* watched[] = {panel.findChild<QPushButton*>("runComparison"),
                              panel.findChild<QWidget*>("modesAllDouble"), panel.findChild<QComboBox*>("wrenchModel")};
        auto positions = [&] {
            QList<QPoint> p;
            for (QWidget* w : watched) p << w->mapTo(&panel, QPoint(0, 0));
            return p;
        };
        for (QWidget* w : watched) QVERIFY(w);
        const QList<QPoint> before = positions();
        QVERIFY(panel.settings()->setModeChoice(PlannerSettingsForm::AllDouble).isEmpty());
        QVERIFY(!doc.designIsCurrent());
        QTRY_VERIFY(panel.findChild<QLabel*>("plannerBanner")->isVisible());
        QApplication::processEvents();
        QCOMPARE(positions(), before);
        panel.settings()->setRspStarMaxRounds(0);  // refused: the message shows
        QTRY_VERIFY(panel.findChild<QLabel*>("plannerMessage")->isVisible());
        QApplication::processEvents();
        QCOMPARE(positions(), before);
    }

    void cancellingTheBothModelsRunKeepsThePreviousResult() {
        QTemporaryDir dir;
        studio::Document doc;
        doc.openFile(smallProject(dir));
        PlannerPanel panel(&doc);
        panel.settings()->setBothModels(true);
        QSignalSpy finished(&panel, &PlannerPanel::runFinished);
        QSignalSpy progress(panel.job(), &studio::JobSignals::progressChanged);
        QVERIFY(panel.run());
        // Cancel once the exact model's design is under way (the linearised one is done).
        QTRY_VERIFY_WITH_TIMEOUT(!progress.isEmpty() && progress.last().at(1).toString().startsWith("exact model"),
                                 120000);
        QVERIFY(panel.isRunning());
        panel.cancel();
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 10000);
        QCOMPARE(finished.count(), 0);
        QVERIFY(!doc.project().design);  // nothing stored, not even the finished linearised design
        QVERIFY(!panel.otherModelDesign());
        QCOMPARE(ShownTable{panel.table(PlannerPanel::WrenchModels)}.rowCount(), 0);
        QVERIFY(panel.stageText().startsWith("Cancelled"));
        QVERIFY(panel.findChild<QPushButton*>("runComparison")->isEnabled());
    }
};

QTEST_MAIN(TestPlannerPanel)
#include "test_planner_panel.moc"
