// Contingency in the studio, on the default project's exact RIP plan at 18 s (mode M3, ideal
// detection, a 2 s grid): the Contingency map computed in the background and stored through one
// undoable edit, its cells painted in their branch kinds' colours, the tree's undo and its round
// trip through save and load, staleness after an edit; the Simulation dock's contingency flights
// equal to the engine calls of `mavrisk simulate --contingency`; the clicked branch drawn in the 3D
// path view from its switch point; the Campaign dock's stopped outcomes and branch table; the
// report's contingency section; the new views at 1280 x 800 and 1600 x 1000 without cut text.
#include <QApplication>
#include <QChart>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include "app/main_window.h"
#include "core/campaign/campaign.h"
#include "core/planning/design_procedure.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_flight.h"
#include "core/project/contingency_store.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "report/report_content.h"
#include "studio/document.h"
#include "tests/test_paths.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/common/branch_colours.h"
#include "widgets/common/vtk_view.h"
#include "widgets/mission/campaign_panel.h"
#include "widgets/mission/contingency_map_view.h"
#include "widgets/mission/path_scene.h"
#include "widgets/mission/path_view.h"
#include "widgets/mission/simulation_panel.h"
#include "widgets/mission/simulation_plots.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

constexpr double kStep_s = 2.0;

// The default project with a stored exact-wrench RIP plan at 18 s for M3, flown with ideal detection
// (the tree's detection delay is then 0 and needs no probe flights).
const Project& baseProject() {
    static const Project p = [] {
        Project x = loadProject(test_paths::sourceTreeFile("/projects/octo-ppnnppnn.json").toStdString());
        x.planner->settings.wrenchModel = planning::WrenchModel::Exact;
        planning::DesignSettings ds;
        ds.modes = {parseFaultSpec("M3", 8)};
        ds.fixedTime_s = 18.0;
        ds.runRcp = ds.runRcpIntersection = ds.runRsp = ds.runRspStar = false;
        x.design = std::make_shared<const planning::StoredDesign>(runProjectDesign(x, ds));
        sim::SimulationSetup setup = x.simulation.value_or(sim::SimulationSetup{});
        setup.settings.detection.mode = sim::DetectionMode::Ideal;
        setup.detectionGiven = true;
        x.simulation = setup;
        return x;
    }();
    return p;
}

const planning::PlannerRun& rip(const Project& p) { return *planning::findComparisonRun(p.design->result, "RIP"); }

// The tree as the map stored it (the first test computes it).
std::shared_ptr<const StoredContingency>& storedTree() {
    static std::shared_ptr<const StoredContingency> stored;
    return stored;
}

Project projectWithTree() {
    Project p = baseProject();
    p.contingency = storedTree();
    return p;
}

// The painted colour at a cell's centre is its branch kind's.
QString cellColourProblems(ContingencyMapView& view) {
    const QImage image = view.mapWidget()->grab().toImage();
    const planning::ContingencyTree* tree = view.shownTree();
    if (!tree) return QStringLiteral("no tree shown");
    QString problems;
    for (std::size_t i = 0; i < tree->cells.size(); ++i) {
        const QPoint c = view.cellCentre(static_cast<int>(i));
        const QColor want = branches::kindColour(tree->cells[i].branch.kind);
        const QColor got = image.pixelColor(c * image.devicePixelRatio());
        if (view.cellAt(c) != static_cast<int>(i)) problems += QStringLiteral("cell %1 not hit at its centre; ").arg(i);
        if (got.rgb() != want.rgb())
            problems +=
                QStringLiteral("cell %1 (%2) painted %3, want %4; ")
                    .arg(i)
                    .arg(QLatin1String(planning::branchKindName(tree->cells[i].branch.kind)), got.name(), want.name());
    }
    return problems;
}

int firstCellOf(const planning::ContingencyTree& tree, planning::BranchKind kind, int after = -1) {
    for (std::size_t i = 0; i < tree.cells.size(); ++i)
        if (static_cast<int>(i) > after && tree.cells[i].branch.kind == kind) return static_cast<int>(i);
    return -1;
}

int firstCellWithBranch(const planning::ContingencyTree& tree, int after = -1) {
    for (std::size_t i = 0; i < tree.cells.size(); ++i)
        if (static_cast<int>(i) > after && tree.cells[i].branch.exists()) return static_cast<int>(i);
    return -1;
}

// `mavrisk simulate --plan RIP --fault ... --contingency MODE` as the command line calls the engine.
sim::SimulationResult cliFlight(const Project& project, const std::vector<sim::FaultEvent>& faults,
                                ContingencyMode mode, bool keepReadyPlan = false) {
    const sim::SimulationSettings settings = planFlightSettings(project);
    PlanFlight flight = planFlight(project, rip(project), faults, settings);
    ContingencyFlightSettings c;
    c.mode = mode;
    c.keepReadyPlan = keepReadyPlan;
    std::shared_ptr<const planning::ContingencyTree> tree;
    if (mode == ContingencyMode::Tree) {
        c.treeStep_s = kStep_s;
        tree = storedTreeFor(project, "RIP", {parseFaultSpec("M3", 8)}, c.treeStep_s, c.branch, settings.detection);
        if (!tree) throw std::runtime_error("no stored tree for the flight");
    }
    flight.options.supervisor = makeContingencySupervisor(project, *project.design, rip(project), c, tree);
    return flyPlan(project.airframe, flight);
}

void requireSameFlight(const sim::SimulationResult& a, const sim::SimulationResult& b) {
    QCOMPARE(a.switches.size(), b.switches.size());
    for (std::size_t i = 0; i < a.switches.size(); ++i) {
        QCOMPARE(a.switches[i].detectionTime_s, b.switches[i].detectionTime_s);
        QCOMPARE(a.switches[i].effectiveTime_s, b.switches[i].effectiveTime_s);
        QCOMPARE(a.switches[i].endTime_s, b.switches[i].endTime_s);
        QCOMPARE(a.switches[i].label, b.switches[i].label);
    }
    QCOMPARE(a.crashed, b.crashed);
    QCOMPARE(a.samples.size(), b.samples.size());
    QVERIFY((a.samples.back().position_m - b.samples.back().position_m).norm() == 0);
    QCOMPARE(contingencyOutcomeText(a), contingencyOutcomeText(b));
}

}  // namespace

class TestContingencyStudio : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY(rip(baseProject()).plan.feasible());
    }

    void mapComputesStoresAndPaintsTheTree() {
        studio::Document doc;
        doc.newProject(baseProject());
        ContingencyMapView view(&doc);
        view.resize(1100, 420);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QCOMPARE(view.plannerCombo()->currentText(), QString("RIP"));
        QVERIFY(view.bannerText().contains("No contingency tree of RIP"));

        // Bad input is refused with the field named; nothing runs.
        view.modesEdit()->setText("M9");
        QVERIFY(!view.compute());
        QVERIFY2(view.message().startsWith("modes:"), qPrintable(view.message()));

        // Cancelled: nothing stored, no undo step.
        const int before = doc.undoStack()->count();
        QSignalSpy finished(&view, &ContingencyMapView::computeFinished);
        view.modesEdit()->clear();
        view.stepSpin()->setValue(0.25);
        QVERIFY(view.compute());
        QVERIFY(view.isComputing());
        view.cancelButton()->click();
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(0).toBool(), false);
        QTRY_VERIFY(!view.isComputing());
        QTest::qWait(200);
        QCOMPARE(finished.count(), 1);
        QVERIFY(!doc.project().contingency);
        QCOMPARE(doc.undoStack()->count(), before);
        finished.clear();

        view.modesEdit()->setText("M3");
        view.stepSpin()->setValue(kStep_s);
        QVERIFY(view.compute());
        QVERIFY(view.isComputing());
        QVERIFY(view.cancelButton()->isEnabled());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        QCOMPARE(doc.undoStack()->count(), before + 1);
        QVERIFY(doc.project().contingency);
        QVERIFY(doc.contingencyIsCurrent());
        QVERIFY(view.bannerText().isEmpty());
        const planning::ContingencyTree& tree = doc.project().contingency->trees.front();
        QCOMPARE(tree.planner, std::string("RIP"));
        QCOMPARE(tree.modes, std::vector<std::string>{"M3"});
        QCOMPARE(tree.cells.size(),
                 planning::contingencyFaultTimes(rip(baseProject()).plan.duration_s, kStep_s).size());
        QCOMPARE(tree.settings.detection, std::string("ideal"));
        storedTree() = doc.project().contingency;

        // The painted map: every cell in its kind's colour, the tooltip with duration, margin or reason.
        QString problems = cellColourProblems(view);
        QVERIFY2(problems.isEmpty(), qPrintable(problems));
        for (std::size_t i = 0; i < tree.cells.size(); ++i) {
            const planning::Branch& b = tree.cells[i].branch;
            const QString tip = view.cellToolTip(static_cast<int>(i));
            QVERIFY2(tip.contains(QString("failing at %1 s").arg(tree.cells[i].faultTime_s, 0, 'f', 2)),
                     qPrintable(tip));
            if (b.exists()) {
                QVERIFY(tip.contains(
                    QString("%1: %2 s long").arg(planning::branchKindName(b.kind)).arg(b.duration_s, 0, 'f', 2)));
                QVERIFY(tip.contains("min margin"));
            } else {
                QVERIFY(tip.contains("none: no way out"));
            }
        }
        QVERIFY(savePicture(view.grab(), "contingency-map.png"));

        // Undo removes the stored tree, redo brings the same one back.
        doc.undoStack()->undo();
        QVERIFY(!doc.project().contingency);
        QVERIFY(!view.shownTree());
        QVERIFY(view.bannerText().contains("No contingency tree"));
        doc.undoStack()->redo();
        QCOMPARE(doc.project().contingency, storedTree());
        problems = cellColourProblems(view);
        QVERIFY2(problems.isEmpty(), qPrintable(problems));

        // Stale with the design's inputs: the banner says so, undo makes it current again.
        Airframe heavier = doc.airframe();
        heavier.mass_kg *= 1.01;
        QVERIFY(doc.editAirframe(heavier, "heavier").accepted());
        QVERIFY(!doc.contingencyIsCurrent());
        QVERIFY2(view.bannerText().startsWith("Stale"), qPrintable(view.bannerText()));
        doc.undoStack()->undo();
        QVERIFY(doc.contingencyIsCurrent());
        QVERIFY(view.bannerText().isEmpty());

        // Saved and opened again: the same tree, current, painted alike.
        QTemporaryDir dir;
        const QString path = dir.filePath("with-tree.json");
        doc.saveAs(path);
        studio::Document back;
        back.openFile(path);
        QVERIFY(back.project().contingency);
        QVERIFY(back.contingencyIsCurrent());
        const planning::ContingencyTree& read = back.project().contingency->trees.front();
        QCOMPARE(read.cells.size(), tree.cells.size());
        for (std::size_t i = 0; i < tree.cells.size(); ++i) {
            QCOMPARE(read.cells[i].branch.kind, tree.cells[i].branch.kind);
            QCOMPARE(read.cells[i].branch.duration_s, tree.cells[i].branch.duration_s);
            QCOMPARE(read.cells[i].detectionTime_s, tree.cells[i].detectionTime_s);
        }
        ContingencyMapView reopened(&back);
        reopened.resize(1100, 420);
        reopened.show();
        QVERIFY(QTest::qWaitForWindowExposed(&reopened));
        problems = cellColourProblems(reopened);
        QVERIFY2(problems.isEmpty(), qPrintable(problems));
    }

    void simulationDockFliesTheEngineCall() {
        QVERIFY(storedTree());
        studio::Document doc;
        doc.newProject(projectWithTree());
        SimulationPanel panel(&doc);
        panel.resize(1200, 800);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        const planning::ContingencyTree& tree = storedTree()->trees.front();
        // A fault at a cell with a branch (a stop one when the tree has one): ideal detection declares it
        // at once, and the next cell's branch is that cell's.
        int cell = -1;  // the last stop cell (else the last with a branch): a fault in flight, not at rest
        for (int i = 0; i < static_cast<int>(tree.cells.size()); ++i)
            if (tree.cells[static_cast<std::size_t>(i)].branch.kind == planning::BranchKind::Stop) cell = i;
        for (int i = 0; cell < 0 && i < static_cast<int>(tree.cells.size()); ++i)
            if (tree.cells[static_cast<std::size_t>(i)].branch.exists()) cell = i;
        QVERIFY(cell >= 0);
        const double faultTime = tree.cells[static_cast<std::size_t>(cell)].faultTime_s;
        panel.addFaultEvent(3, faultTime, 0.0);
        const std::vector<sim::FaultEvent> faults = doc.project().simulation->settings.faults;
        QCOMPARE(faults.size(), std::size_t(1));

        // The choice is an undoable document edit.
        const int before = doc.undoStack()->count();
        panel.contingencyCombo()->setCurrentIndex(panel.contingencyCombo()->findData("tree"));
        QCOMPARE(doc.simulationContingency(), ContingencyMode::Tree);
        QCOMPARE(doc.undoStack()->count(), before + 1);
        doc.undoStack()->undo();
        QCOMPARE(doc.simulationContingency(), ContingencyMode::Off);
        QCOMPARE(panel.contingencyCombo()->currentData().toString(), QString("off"));
        doc.undoStack()->redo();
        QCOMPARE(panel.contingencyCombo()->currentData().toString(), QString("tree"));
        QVERIFY2(panel.contingencyText().contains("Flies the stored tree of RIP"), qPrintable(panel.contingencyText()));
        QVERIFY(!panel.computeTreeButton()->isVisibleTo(&panel));

        for (const ContingencyMode mode : {ContingencyMode::Tree, ContingencyMode::Online}) {
            doc.setSimulationContingency(mode);
            QString error;
            const auto request = panel.buildRequest(&error);
            QVERIFY2(request, qPrintable(error));
            QVERIFY(request->supervisor);
            QVERIFY(!request->flight.options.supervisor);  // made on the worker thread
            const sim::SimulationResult dock = request->fly();
            const sim::SimulationResult cli = cliFlight(doc.project(), faults, mode);
            QVERIFY(!cli.switches.empty());
            requireSameFlight(dock, cli);
            if (mode == ContingencyMode::Tree)
                QCOMPARE(cli.switches.front().effectiveTime_s,
                         tree.cells[static_cast<std::size_t>(cell)].detectionTime_s);

            // Run in the dock: the outcome line and the plots' markers.
            QSignalSpy finished(&panel, &SimulationPanel::runFinished);
            QVERIFY(panel.run());
            QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
            QVERIFY(doc.simulation());
            requireSameFlight(doc.simulation()->result, cli);
            auto* stage = panel.findChild<QLabel*>("simulationStage");
            const QString outcome = contingencyOutcomeText(cli);
            QVERIFY(!outcome.isEmpty());
            QVERIFY2(stage->text().contains(outcome), qPrintable(stage->text()));
            campaign::FlightOutcome judged;
            judged.faultTime_s = faultTime;
            campaign::judgeFlight(cli, 1.0, judged);
            QCOMPARE(outcome.startsWith("stopped"), judged.outcome == campaign::Outcome::Stopped);
            QVERIFY(panel.metricsText().contains("switched at"));
            bool switchMarker = false, detectionMarker = false;
            for (QAbstractSeries* s : panel.chart(0)->series()) {
                switchMarker |= s->name() == "switch 1";
                detectionMarker |= s->name() == "detection 1";
            }
            QVERIFY(switchMarker && detectionMarker);
            auto* marker = static_cast<QLineSeries*>([&]() -> QAbstractSeries* {
                for (QAbstractSeries* s : panel.chart(0)->series())
                    if (s->name() == "switch 1") return s;
                return nullptr;
            }());
            QCOMPARE(marker->at(0).x(), cli.switches.front().effectiveTime_s);
        }
        QVERIFY(savePicture(panel.grab(), "simulation-contingency.png"));

        // Keep a ready plan: offered with a contingency mode, flown as `simulate --keep-ready-plan`.
        QVERIFY(panel.keepReadyPlanCheck()->isEnabled());
        doc.setSimulationContingency(ContingencyMode::Off);
        QVERIFY(!panel.keepReadyPlanCheck()->isEnabled());
        doc.setSimulationContingency(ContingencyMode::Online);
        QVERIFY(panel.keepReadyPlanCheck()->isEnabled());
        panel.keepReadyPlanCheck()->setChecked(true);
        {
            QString error;
            const auto request = panel.buildRequest(&error);
            QVERIFY2(request, qPrintable(error));
            const sim::SimulationResult kept = cliFlight(doc.project(), faults, ContingencyMode::Online, true);
            requireSameFlight(request->fly(), kept);
            QCOMPARE(kept.switches.size(), std::size_t(1));
            // Kept exactly where what is left of the plan stays in M3's set.
            const planning::ModeSet m3 = planning::makeModeSet(doc.project().airframe, parseFaultSpec("M3", 8));
            const double margin = planning::readinessFrom(rip(doc.project()).plan, m3, kept.switches[0].detectionTime_s,
                                                          planning::WrenchModel::Exact);
            QCOMPARE(kept.switches[0].kept, margin >= -doc.project().planner->settings.violationTolerance);
            // Run in the dock: the metrics line and the plots' marker say what the supervisor did.
            QSignalSpy finished(&panel, &SimulationPanel::runFinished);
            QVERIFY(panel.run());
            QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
            const QString said = kept.switches[0].kept ? QStringLiteral("plan kept") : QStringLiteral("switched at");
            QVERIFY2(panel.metricsText().contains(said), qPrintable(panel.metricsText()));
            QVERIFY(savePicture(panel.grab(), "simulation-keep-ready-plan.png"));
            // A fault from where the plan stays in M3's set to its end: the dock keeps the plan.
            const planning::Plan& plan = rip(doc.project()).plan;
            double readyFrom = -1;
            for (auto k = plan.samples.size(); k-- > 0;) {
                if (planning::readinessFrom(plan, m3, plan.samples[k].t, planning::WrenchModel::Exact) <
                    -doc.project().planner->settings.violationTolerance)
                    break;
                readyFrom = plan.samples[k].t;
            }
            QVERIFY(readyFrom > 0 && readyFrom < plan.duration_s - 0.5);
            panel.clearFaultEvents();
            panel.addFaultEvent(3, readyFrom + 0.2, 0.0);
            QVERIFY(panel.run());
            QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, 60000);
            QCOMPARE(doc.simulation()->result.switches.size(), std::size_t(1));
            QVERIFY(doc.simulation()->result.switches[0].kept);
            QVERIFY2(panel.metricsText().contains("plan kept: ready for M3"), qPrintable(panel.metricsText()));
            QVERIFY2(panel.metricsText().contains("completed on the plan"), qPrintable(panel.metricsText()));
            bool keptMarker = false;
            for (QAbstractSeries* series : panel.chart(0)->series()) keptMarker |= series->name() == "switch 1";
            QVERIFY(keptMarker);
            QTest::qWait(300);
            QVERIFY(savePicture(panel.grab(), "simulation-plan-kept.png"));
            panel.clearFaultEvents();
            panel.addFaultEvent(3, faultTime, 0.0);
        }
        panel.keepReadyPlanCheck()->setChecked(false);

        // Tree mode without a current tree says so and offers to compute one.
        studio::Document bare;
        bare.newProject(baseProject());
        SimulationPanel barePanel(&bare);
        barePanel.show();
        barePanel.addFaultEvent(3, faultTime, 0.0);
        bare.setSimulationContingency(ContingencyMode::Tree);
        QString error;
        QVERIFY(!barePanel.buildRequest(&error));
        QVERIFY2(error.contains("Contingency dock"), qPrintable(error));
        QVERIFY(barePanel.computeTreeButton()->isVisibleTo(&barePanel));
        QStringList asked;
        connect(&barePanel, &SimulationPanel::treeRequested, this,
                [&](const QString& planner, const std::vector<FaultCase>& modes) {
                    asked << planner + ": " + QString::fromStdString(faultListText(modes));
                });
        barePanel.computeTreeButton()->click();
        QCOMPARE(asked, QStringList{"RIP: M3"});
    }

    void clickedBranchIsDrawnFromItsSwitchPoint() {
        QVERIFY(storedTree());
        studio::Document doc;
        doc.newProject(projectWithTree());
        ContingencyMapView view(&doc);
        view.resize(1100, 420);
        view.show();
        PathView path(&doc);
        path.resize(900, 700);
        path.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(QTest::qWaitForWindowExposed(&path));
        const planning::ContingencyTree& tree = storedTree()->trees.front();
        const planning::PlannerRun& run = rip(doc.project());
        QVERIFY(path.scene().branchPoints().empty());

        const int first = firstCellWithBranch(tree);
        const int second = firstCellWithBranch(tree, first);
        QVERIFY(first >= 0 && second > first);
        for (const int cell : {first, second}) {
            QTest::mouseClick(view.mapWidget(), Qt::LeftButton, {}, view.cellCentre(cell));
            QCOMPARE(doc.shownBranchCell(), &tree.cells[static_cast<std::size_t>(cell)]);
            const auto& points = path.scene().branchPoints();
            QVERIFY(points.size() > 2);
            const planning::ContingencyCell& c = tree.cells[static_cast<std::size_t>(cell)];
            const Eigen::Vector3d onPlan = run.plan.trajectory->evaluate(c.detectionTime_s).q.head<3>();
            QVERIFY2((points.front() - onPlan).norm() <= 1e-9,
                     qPrintable(QString("switch point off the plan by %1 m").arg((points.front() - onPlan).norm())));
            const Eigen::Vector3d end =
                c.branch.plan.trajectory->evaluate(c.branch.plan.trajectory->duration()).q.head<3>();
            QVERIFY((points.back() - end).norm() <= 1e-9);
            bool legend = false;
            for (const QString& t : path.scene().legendTexts())
                legend |= t.contains(QString("branch of M3 (RIP) from %1 s").arg(c.detectionTime_s, 0, 'f', 2));
            QVERIFY2(legend, qPrintable(path.scene().legendTexts().join(" | ")));
        }
        QVERIFY(savePicture(path.grabImage(), "path-with-branch.png"));
        // A cell without a branch draws nothing new and says why.
        const int none = firstCellOf(tree, planning::BranchKind::None);
        if (none >= 0) {
            QTest::mouseClick(view.mapWidget(), Qt::LeftButton, {}, view.cellCentre(none));
            QCOMPARE(doc.shownBranchCell(), &tree.cells[static_cast<std::size_t>(second)]);
            QVERIFY(view.message().contains("has no branch"));
        }
        // Cleared: no branch in the scene or its legend.
        QVERIFY(view.clearBranchButton()->isEnabled());
        view.clearBranchButton()->click();
        QVERIFY(!doc.shownBranchCell());
        QVERIFY(path.scene().branchPoints().empty());
        for (const QString& t : path.scene().legendTexts()) QVERIFY(!t.contains("branch of"));
    }

    void campaignDockCountsStoppedAndBranches() {
        studio::Document doc;
        doc.newProject(baseProject());
        CampaignPanel panel(&doc);
        panel.resize(1400, 900);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        for (int i = 0; i < panel.planList()->count(); ++i)
            panel.planList()->item(i)->setCheckState(panel.planList()->item(i)->text() == "RIP" ? Qt::Checked
                                                                                                : Qt::Unchecked);
        panel.modeCombo()->setCurrentIndex(CampaignPanel::ModeSpec);
        panel.modeSpecEdit()->setText("M3");
        panel.samplingCombo()->setCurrentIndex(0);
        panel.timesSpin()->setValue(2);
        panel.contingencyCombo()->setCurrentIndex(panel.contingencyCombo()->findData("online"));
        QString error;
        const auto request = panel.buildRequest(&error);
        QVERIFY2(request, qPrintable(error));
        QCOMPARE(request->settings.contingency.mode, ContingencyMode::Online);
        QVERIFY(!request->settings.contingency.keepReadyPlan);
        QVERIFY(panel.keepReadyPlanCheck()->isEnabled());
        panel.keepReadyPlanCheck()->setChecked(true);
        QVERIFY(panel.buildRequest(&error)->settings.contingency.keepReadyPlan);
        panel.contingencyCombo()->setCurrentIndex(panel.contingencyCombo()->findData("off"));
        QVERIFY(!panel.keepReadyPlanCheck()->isEnabled());
        QVERIFY(!panel.buildRequest(&error)->settings.contingency.keepReadyPlan);
        panel.keepReadyPlanCheck()->setChecked(false);
        panel.contingencyCombo()->setCurrentIndex(panel.contingencyCombo()->findData("online"));
        QSignalSpy finished(&panel, &CampaignPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
        QVERIFY(doc.project().campaign);
        const campaign::CampaignResult direct =
            campaign::runCampaign(doc.project(), *doc.project().design, request->settings);
        const campaign::PlanSummary& p = direct.plans.front();
        QCOMPARE(doc.project().campaign->result.plans.front().overall.stopped, p.overall.stopped);
        QCOMPARE(panel.survivalTable()->item(0, 3)->text(), QString::number(p.overall.survived));
        QCOMPARE(panel.survivalTable()->item(0, 4)->text(), QString::number(p.overall.stopped));
        QCOMPARE(panel.survivalTable()->item(0, 7)->text(),
                 QString::number(100.0 * (p.overall.survived + p.overall.stopped) / p.overall.flights, 'f', 1));
        QVERIFY(!panel.branchConfusionTable()->isHidden());
        QCOMPARE(panel.branchConfusionTable()->rowCount(), 1);
        QCOMPARE(panel.branchConfusionTable()->item(0, 1)->text(), QString::number(p.branchConfusion.truePositive));
        QCOMPARE(panel.branchConfusionTable()->item(0, 2)->text(), QString::number(p.branchConfusion.falsePositive));
        QCOMPARE(panel.branchConfusionTable()->item(0, 3)->text(), QString::number(p.branchConfusion.falseNegative));
        QCOMPARE(panel.branchConfusionTable()->item(0, 4)->text(), QString::number(p.branchConfusion.trueNegative));
        QVERIFY(panel.statusText().contains("contingency online"));

        // The report: the tree's completeness and map, and survival with and without contingency.
        Project reported = doc.project();
        QVERIFY(storedTree());
        reported.contingency = storedTree();
        campaign::CampaignSettings off = request->settings;
        off.contingency = {};
        auto without = std::make_shared<const campaign::StoredCampaign>(
            campaign::makeStoredCampaign(reported, campaign::runCampaign(reported, *reported.design, off)));
        report::ReportOptions options;
        options.glFigures = false;
        options.comparedCampaigns = {without};
        const report::ReportContent content = report::buildProjectReport(reported, nullptr, options);
        QVERIFY(report::reportSectionHeadings().contains("8 Contingency"));
        const report::ReportTable* completeness = nullptr;
        const report::ReportTable* survival = nullptr;
        for (const report::ReportTable& t : content.tables) {
            if (t.id == "contingency_completeness") completeness = &t;
            if (t.id == "contingency_campaigns") survival = &t;
        }
        QVERIFY(completeness && survival);
        const planning::ContingencyTree& tree = storedTree()->trees.front();
        QCOMPARE(completeness->rows.size(), std::size_t(1));
        QCOMPARE(completeness->rows[0][6].value.value(), double(tree.cells.size()));
        QCOMPARE(completeness->rows[0][7].value.value(), double(tree.count(planning::BranchKind::Continue)));
        QCOMPARE(completeness->rows[0][8].value.value(), double(tree.count(planning::BranchKind::Stop)));
        QCOMPARE(completeness->rows[0][9].value.value(), double(tree.count(planning::BranchKind::None)));
        QCOMPARE(completeness->rows[0][10].text, tree.ready() ? QString("yes") : QString("no"));
        QCOMPARE(survival->rows.size(), std::size_t(2));
        QCOMPARE(survival->rows[0][1].text, QString("online"));
        QCOMPARE(survival->rows[1][1].text, QString("off"));
        QCOMPARE(survival->rows[0][5].value.value(), double(p.overall.stopped));
        QCOMPARE(survival->rows[1][5].value.value(), 0.0);
        bool figure = false;
        for (const report::ReportFigure& f : content.figures)
            if (f.id == "contingency_1") {
                figure = !f.image.isNull();
                QVERIFY(f.caption.contains("fault time t [s]"));
                QVERIFY(savePicture(f.image, "report-contingency-map.png"));
            }
        QVERIFY(figure);
    }

    // The contingency map and the Simulation dock's contingency lines in the window at both sizes:
    // no painted text of the map is cut, every word-wrapped label shows all its lines.
    void contingencyViewsReadableAtBothSizes_data() {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1280x800") << QSize(1280, 800);
        QTest::newRow("1600x1000") << QSize(1600, 1000);
    }
    void contingencyViewsReadableAtBothSizes() {
        QFETCH(QSize, size);
        QVERIFY(storedTree());
        app::MainWindow w(test_paths::sourceTreeFile("/projects"));
        w.document()->newProject(projectWithTree());
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.showMissionLayout();
        w.document()->setSimulationContingency(ContingencyMode::Tree);
        for (const char* name : {"contingencyDock", "simulationDock"}) {
            QDockWidget* dock = w.dock(name);
            QVERIFY(dock);
            dock->raise();
            QTRY_VERIFY(dock->widget()->isVisible());
            QApplication::processEvents();
            QString cut;
            const bool whole = QTest::qWaitFor(
                [&] {
                    cut.clear();
                    for (QLabel* label : dock->findChildren<QLabel*>()) {
                        if (!label->isVisible() || !label->wordWrap() || label->text().isEmpty()) continue;
                        if (label->height() + 1 < label->heightForWidth(label->width()))
                            cut += QStringLiteral("'%1' %2x%3; ")
                                       .arg(label->text().left(40))
                                       .arg(label->width())
                                       .arg(label->height());
                    }
                    return cut.isEmpty();
                },
                2000);
            QVERIFY2(whole, qPrintable(QString(name) + ": " + cut));
        }
        w.dock("contingencyDock")->raise();
        ContingencyMapView* map = w.contingencyMap();
        QTRY_VERIFY(map->mapWidget()->isVisible());
        QVERIFY(map->shownTree());
        map->mapWidget()->grab();  // paints
        QVERIFY2(map->cutTexts().isEmpty(), qPrintable(map->cutTexts().join(" | ")));
        QVERIFY(map->mapWidget()->height() >= 150);
        QVERIFY(savePicture(w.grab(), QString("window-contingency-%1x%2.png").arg(size.width()).arg(size.height())));
        QVERIFY(savePicture(map->grab(), QString("contingency-dock-%1x%2.png").arg(size.width()).arg(size.height())));
    }
};

QTEST_MAIN(TestContingencyStudio)
#include "test_contingency_studio.moc"
