// Main window: default project, title and modified mark, open errors keep the project, recent
// files, close with unsaved changes asks, selecting a fault row updates every view, screenshots.
// GL (the window hosts the VTK view): needs X.
#include <QtTest/qtestspontaneevent.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QApplication>
#include <QChartView>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QUndoView>
#include <QWheelEvent>

#include "app/main_window.h"
#include "core/analysis/controllability.h"
#include "core/analysis/faults.h"
#include "studio/document.h"
#include "tests/requirements.h"
#include "tests/test_paths.h"
#include "tests/widgets/test_helpers.h"
#include "tests/widgets/tick_labels.h"
#include "widgets/airframe/admissible_set_view.h"
#include "widgets/airframe/fault_matrix_view.h"
#include "widgets/airframe/fault_table_model.h"
#include "widgets/airframe/geometry_optimiser_panel.h"
#include "widgets/airframe/hover_section_view.h"
#include "widgets/airframe/rotor_editor.h"
#include "widgets/airframe/rotor_layout_view.h"
#include "widgets/common/scene_band.h"
#include "widgets/common/vtk_view.h"
#include "widgets/common/welcome_panel.h"
#include "widgets/mission/campaign_panel.h"
#include "widgets/mission/simulation_panel.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::app;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

// A wheel turn as the mouse makes it: spontaneous, so QApplication passes it on to the parents of a
// widget that ignores it (sendEvent makes any event synthesised, and those stop at their receiver).
void spontaneousWheel(QWidget* target, int angleDelta) {
    const QPointF at = QPointF(target->rect().center());
    QWheelEvent e(at, target->mapToGlobal(at), QPoint(), QPoint(0, angleDelta), Qt::NoButton, Qt::NoModifier,
                  Qt::NoScrollPhase, false);
    QSpontaneKeyEvent::setSpontaneous(&e);
    qApp->notify(target, &e);
}

// The default project open in `w` at `size`, in the mission or the design layout, shown.
bool showDefaultProjectAt(MainWindow& w, QSize size, bool mission) {
    w.openProject(w.defaultProjectPath());
    w.resize(size);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) return false;
    mission ? w.showMissionLayout() : w.resetLayout();
    QApplication::processEvents();
    return true;
}

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        MAVRISK_SKIP_WITHOUT(VtkView::platformSupportsGl(),
                             "the main window hosts VTK views: needs X (xvfb-run); platform is offscreen");
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void titleShowsNameAndModifiedMark() {
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(w.openProject(w.defaultProjectPath()));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY2(w.windowTitle().contains("Octocopter"), qPrintable(w.windowTitle()));
        QVERIFY(!w.isWindowModified());
        w.document()->flipSpin(0);
        QVERIFY(w.isWindowModified());
        w.document()->undoStack()->undo();
        QVERIFY(!w.isWindowModified());
        QVERIFY(w.dock("faultMatrixDock") && w.dock("admissibleSetDock") && w.dock("hoverSectionDock") &&
                w.dock("undoHistoryDock") && w.dock("layoutSearchDock") && w.dock("campaignDock") &&
                w.dock("geometryOptimiserDock"));
        QVERIFY(w.layoutSearchPanel());
        QVERIFY(w.geometryOptimiserPanel());
        QVERIFY(w.campaignPanel());
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    // The geometry optimiser's optimum is drawn in the rotor editor until it is applied.
    void optimisedGeometryPreviewedInTheRotorEditor() {
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(w.openProject(projectPath("hexa-pnpnpn.json")));
        widgets::GeometryOptimiserPanel* panel = w.geometryOptimiserPanel();
        panel->setVaried({optimise::VariableKind::Dihedral});
        panel->setStarts(1);
        QSignalSpy finished(panel, &widgets::GeometryOptimiserPanel::optimisationFinished);
        QVERIFY(panel->run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        const widgets::RotorLayoutView* view = w.rotorEditor()->layoutView();
        QVERIFY(view->preview() && *view->preview() == panel->result()->optimum.airframe);
        QVERIFY(savePicture(w.rotorEditor()->grab(), QStringLiteral("rotor_editor_optimised_preview.png")));
        QCOMPARE(panel->apply(), QString());
        QVERIFY(!view->preview());
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    void wrenchModelMenuIsAnUndoableEdit() {
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(w.openProject(w.defaultProjectPath()));
        QAction* four = w.wrenchModelAction(WrenchModel::Planar4D);
        QAction* six = w.wrenchModelAction(WrenchModel::Full6D);
        QVERIFY(four && six && four->isChecked() && !six->isChecked());
        six->trigger();
        QCOMPARE(w.document()->wrenchModel(), WrenchModel::Full6D);
        QVERIFY(six->isChecked() && w.isWindowModified());
        QCOMPARE(w.document()->undoStack()->count(), 1);
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->wrenchModel(), WrenchModel::Planar4D);
        QVERIFY(four->isChecked() && !w.isWindowModified());
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    void openErrorKeepsProject() {
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(w.openProject(projectPath("hexa-ppnnpn.json")));
        w.document()->flipSpin(0);
        const std::string name = w.document()->airframe().name;
        QVERIFY(!w.openProject(dataPath("negative-mass.json")));
        QVERIFY2(w.lastMessage().contains("negative-mass.json") && w.lastMessage().contains("mass"),
                 qPrintable(w.lastMessage()));
        QCOMPARE(w.document()->airframe().name, name);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(!w.recentFiles().contains(dataPath("negative-mass.json")));
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    // With no argument the studio opens an untitled project from the bundled
    // template; the sample file is never the save target, recent files do not list it, and Save
    // starts outside the samples' folder.
    void templateIsUntitledAndNeverTheSaveTarget() {
        QSettings().remove("recentFiles");
        MainWindow w(sourceTreeFile("/projects"));
        QFile sample(w.defaultProjectPath());
        QVERIFY(sample.open(QIODevice::ReadOnly));
        const QByteArray before = sample.readAll();
        sample.close();
        w.newFromTemplate();
        QVERIFY(w.document()->filePath().isEmpty());
        QCOMPARE(w.document()->airframe().name, std::string("Octocopter PPNNPPNN"));
        QCOMPARE(w.document()->airframe().rotorCount(), 8);
        QVERIFY(w.document()->project().mission && w.document()->project().planner);  // the whole template
        QVERIFY(!w.isWindowModified());
        QVERIFY2(!w.windowTitle().contains(".json"), qPrintable(w.windowTitle()));
        QVERIFY(!w.recentFiles().contains(w.defaultProjectPath()));
        const QString projectsDir = QDir(sourceTreeFile("/projects")).canonicalPath();
        QVERIFY2(!QDir(w.defaultSaveDirectory()).canonicalPath().startsWith(projectsDir),
                 qPrintable(w.defaultSaveDirectory()));
        w.document()->flipSpin(0);
        QVERIFY(w.isWindowModified());
        QTemporaryDir dir;
        const QString mine = dir.filePath("mine.json");
        QVERIFY(w.saveAs(mine));
        QCOMPARE(w.document()->filePath(), QFileInfo(mine).absoluteFilePath());
        QVERIFY(sample.open(QIODevice::ReadOnly));
        QCOMPARE(sample.readAll(), before);
    }

    // A parse error names line and column (not the JSON library's code); a refused
    // edit goes to the status bar with 1-based names, never into a dialog.
    void refusalsAreHumanAndNeverModal() {
        MainWindow w(sourceTreeFile("/projects"));
        w.newFromTemplate();
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(!w.openProject(dataPath("not-json.json")));
        QVERIFY2(w.lastMessage().contains("not-json.json: not valid JSON: line 1, column "),
                 qPrintable(w.lastMessage()));
        QVERIFY2(!w.lastMessage().contains("json.exception"), qPrintable(w.lastMessage()));
        for (QMessageBox* box : w.findChildren<QMessageBox*>()) box->close();
        Rotor r = w.document()->airframe().rotors[0];
        r.thrustCoefficient = -1;
        QVERIFY(!w.document()->editRotor(0, r, "b").accepted());
        QVERIFY2(
            w.statusBar()->currentMessage().startsWith("Refused: M1 thrust coefficient "
                                                       "(airframe.rotors[0].thrust_coefficient): must be positive"),
            qPrintable(w.statusBar()->currentMessage()));
        for (QMessageBox* box : w.findChildren<QMessageBox*>()) QVERIFY(!box->isVisible());
        QVERIFY(!w.findChild<QLabel*>("statusSummary")->isVisible());  // the message has the room
    }

    // A message shown before the window was (the project opened at start-up) is not drawn over the
    // status summary: QStatusBar hid the summary only when it was already visible.
    void startUpMessageIsNotDrawnOverTheSummary() {
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(w.openProject(projectPath("quad-pnpn.json")));
        QVERIFY(w.statusBar()->currentMessage().startsWith("Opened "));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.statusBar()->currentMessage().startsWith("Opened "));
        QVERIFY(!w.findChild<QLabel*>("statusSummary")->isVisible());
        w.statusBar()->clearMessage();
        QTRY_VERIFY(w.findChild<QLabel*>("statusSummary")->isVisible());
    }

    // On a 1280 x 800 screen (this test's Xvfb) the first window fits the screen,
    // every column of the rotor table and of the fault matrix is shown whole, and in the mission
    // layout the planner's Run comparison button is on screen.
    void firstWindowFitsTheScreen() {
        QSettings().remove("mainWindow/geometry");
        QSettings().remove("mainWindow/state");
        MainWindow w(sourceTreeFile("/projects"));
        w.newFromTemplate();
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const QRect screen = w.screen()->availableGeometry();
        qInfo("screen %dx%d, window %dx%d (frame %dx%d)", screen.width(), screen.height(), w.width(), w.height(),
              w.frameGeometry().width(), w.frameGeometry().height());
        QVERIFY(w.width() <= screen.width());
        // Room for a title bar (32 px): the window, and the smallest the docks let it be, fit the
        // screen's free area (the docks' minimum height used to make it 991 px high here).
        QVERIFY(w.height() + 32 <= screen.height());
        qInfo("window minimum %dx%d", w.minimumSizeHint().width(), w.minimumSizeHint().height());
        QVERIFY(w.minimumSizeHint().height() + 32 <= screen.height());
        QVERIFY(w.minimumSizeHint().width() <= screen.width());
        QVERIFY(waitForAnalysis(*w.document()));
        auto allColumnsShown = [](QTableView* t) {
            QCoreApplication::processEvents();
            const QHeaderView* h = t->horizontalHeader();
            for (int c = 0; c < h->count(); ++c) {
                if (h->isSectionHidden(c)) return false;
                const int right = h->sectionViewportPosition(c) + h->sectionSize(c);
                if (h->sectionViewportPosition(c) < 0 || right > t->viewport()->width() + 1) {
                    qWarning("column %d (%s) ends at %d, the viewport is %d wide", c,
                             qPrintable(t->model()->headerData(c, Qt::Horizontal).toString()), right,
                             t->viewport()->width());
                    return false;
                }
            }
            return true;
        };
        // The layout is applied once the window has its size.
        QTRY_VERIFY(allColumnsShown(w.findChild<RotorEditor*>()->table()));
        QTRY_VERIFY(allColumnsShown(w.findChild<FaultMatrixView*>()->table()));
        QVERIFY(savePicture(w.grab(), "main-window-1280x800-design.png"));
        w.showMissionLayout();
        auto* run = w.findChild<QPushButton*>("runComparison");
        QVERIFY(run);
        QTRY_VERIFY(run->isVisible());
        const QRect inWindow(run->mapTo(&w, QPoint(0, 0)), run->size());
        QVERIFY2(w.rect().contains(inWindow),
                 qPrintable(QStringLiteral("button at %1,%2").arg(inWindow.x()).arg(inWindow.y())));
        // Not scrolled out of its dock either: the button's own area is visible.
        QVERIFY(!run->visibleRegion().isEmpty());
        QVERIFY(savePicture(w.grab(), "main-window-1280x800.png"));
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    void folderAsProjectIsNamedAsSuch() {
        MainWindow w(sourceTreeFile("/projects"));
        w.newFromTemplate();
        QVERIFY(!w.openProject(sourceTreeFile("/projects")));
        QVERIFY2(w.lastMessage().contains("is a folder, not a project file"), qPrintable(w.lastMessage()));
        QCOMPARE(w.document()->airframe().rotorCount(), 8);
    }

    void closeWithUnsavedChangesAsks() {
        QTemporaryDir dir;
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.document()->setRotorCapacity(3, 0.5);
        int asked = 0;
        w.setUnsavedChangesQuestion([&] {
            ++asked;
            return QMessageBox::Cancel;
        });
        QVERIFY(!w.close());
        QCOMPARE(asked, 1);
        QVERIFY(w.isVisible());
        // Save As, then closing does not ask.
        QVERIFY(w.saveAs(dir.filePath("saved.json")));
        QVERIFY(!w.isWindowModified());
        QVERIFY(w.windowTitle().contains("saved.json"));
        QCOMPARE(w.recentFiles().front(), dir.filePath("saved.json"));
        QVERIFY(w.close());
        QCOMPARE(asked, 1);
    }

    // Once, the mission work was cramped at 1280 x 800: beside the rotor editor's minimum height the
    // planner's settings had a scroll box about 60 px high and one result row showed, and F7 gave the
    // bottom docks no more height. In the mission layout the editor steps aside, the planner dock
    // takes most of the window's height and its settings have room; F6 brings the editor back.
    void missionLayoutGivesTheBottomDocksTheHeight() {
        for (const QSize size : {QSize(1280, 800), QSize(1600, 1000)}) {
            MainWindow w(sourceTreeFile("/projects"));
            w.openProject(w.defaultProjectPath());
            w.resize(size);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            w.showMissionLayout();
            QDockWidget* planner = w.dock("plannerDock");
            auto* settings = planner->findChild<QScrollArea*>("plannerSettingsScroll");
            QVERIFY(settings);
            QTRY_VERIFY(planner->isVisible() && planner->height() >= 0.7 * w.height());
            qInfo("%dx%d: planner dock %d px high, settings box %d px", size.width(), size.height(), planner->height(),
                  settings->viewport()->height());
            QVERIFY2(settings->viewport()->height() >= 150,
                     qPrintable(QStringLiteral("settings box %1 px").arg(settings->viewport()->height())));
            QVERIFY(!w.rotorEditor()->isVisible());
            QVERIFY(
                savePicture(w.grab(), QStringLiteral("mission-layout-%1x%2.png").arg(size.width()).arg(size.height())));
            w.resetLayout();
            QTRY_VERIFY(w.rotorEditor()->isVisible());
            QVERIFY(w.rotorEditor()->height() >= 300);
        }
    }

    void faultRowSelectionUpdatesEveryView() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(waitForAnalysis(*w.document()));
        QCoreApplication::processEvents();  // repaint after the analysis
        const QImage layoutBefore = w.rotorEditor()->layoutView()->grab().toImage();
        const QImage setBefore = w.admissibleSetView()->grabImage();
        QTableView* t = w.faultMatrix()->table();
        const QModelIndex m12 = w.faultMatrix()->proxy()->mapFromSource(w.faultMatrix()->model()->index(9, 0));
        t->scrollTo(m12);
        QTest::mouseClick(t->viewport(), Qt::LeftButton, Qt::NoModifier, t->visualRect(m12).center());
        QCOMPARE(w.document()->currentFault().name(), std::string("M12"));
        QVERIFY(waitForAnalysis(*w.document()));
        QTRY_VERIFY(w.rotorEditor()->layoutView()->grab().toImage() != layoutBefore);
        QTRY_VERIFY(w.admissibleSetView()->grabImage() != setBefore);
        QVERIFY(w.statusBar()->findChildren<QLabel*>().size() > 0);
        w.document()->setCurrentFault(FaultCase{});
    }

    // The "done when": flip a spin, drag a rotor, select a double fault; everything follows
    // the engine; undo brings everything back.
    void newUserScenario() {
        MainWindow w(sourceTreeFile("/projects"));
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
        QVERIFY(w.openProject(w.defaultProjectPath()));
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        studio::Document* doc = w.document();
        QVERIFY(waitForAnalysis(*doc));
        QCoreApplication::processEvents();  // repaint after the analysis
        const Airframe original = doc->airframe();
        const QString summaryBefore = w.faultMatrix()->summaryLabel()->text();
        const QImage setBefore = w.admissibleSetView()->grabImage();
        const QImage hoverBefore = w.hoverSectionView()->grab().toImage();

        RotorLayoutView* layout = w.rotorEditor()->layoutView();
        QTest::mouseDClick(layout->viewport(), Qt::LeftButton, Qt::NoModifier, layout->viewPositionOfRotor(0));
        QCOMPARE(doc->undoStack()->count(), 1);
        const QPoint from = layout->viewPositionOfRotor(2);
        QTest::mousePress(layout->viewport(), Qt::LeftButton, Qt::NoModifier, from);
        for (int k = 1; k <= 5; ++k) {
            QMouseEvent move(QEvent::MouseMove, QPointF(from + QPoint(0, 5 * k)),
                             QPointF(layout->viewport()->mapToGlobal(from + QPoint(0, 5 * k))), Qt::NoButton,
                             Qt::LeftButton, Qt::NoModifier);
            QApplication::sendEvent(layout->viewport(), &move);
        }
        QTest::mouseRelease(layout->viewport(), Qt::LeftButton, Qt::NoModifier, from + QPoint(0, 25));
        QCOMPARE(doc->undoStack()->count(), 2);
        QVERIFY(doc->airframe().rotors[2].position_m.x() < original.rotors[2].position_m.x());  // dragged down = aft

        QVERIFY(waitForAnalysis(*doc));
        QTableView* t = w.faultMatrix()->table();
        const QModelIndex m12 = w.faultMatrix()->proxy()->mapFromSource(w.faultMatrix()->model()->index(9, 0));
        t->scrollTo(m12);
        QTest::mouseClick(t->viewport(), Qt::LeftButton, Qt::NoModifier, t->visualRect(m12).center());
        QCOMPARE(doc->currentFault().name(), std::string("M12"));
        QVERIFY(waitForAnalysis(*doc));
        const FaultTable engine = analyzeFaultTable(doc->airframe(), enumerateFaultCases(8, 2));
        for (std::size_t i = 0; i < engine.cases.size(); ++i) {
            QCOMPARE(doc->faultTable()->table.cases[i].hoverClass, engine.cases[i].hoverClass);
            QCOMPARE(w.faultMatrix()
                         ->model()
                         ->index(int(i), FaultTableModel::Class)
                         .data(Qt::BackgroundRole)
                         .value<QBrush>()
                         .color(),
                     w.faultMatrix()->model()->index(int(i), 0).data(Qt::BackgroundRole).value<QBrush>().color());
        }
        for (const OrderSummary& s : engine.summary)
            QVERIFY(w.faultMatrix()->summaryLabel()->text().contains(QStringLiteral("%1 controllable (%2 %)")
                                                                         .arg(s.controllable)
                                                                         .arg(s.percent(s.controllable), 0, 'f', 1)));
        QCOMPARE(doc->sections()->fault.name(), std::string("M12"));
        QVERIFY(doc->sections()->airframe == doc->airframe());
        QTRY_VERIFY(w.hoverSectionView()->grab().toImage() != hoverBefore);

        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QVERIFY(doc->airframe() == original);
        QVERIFY(!w.isWindowModified());
        doc->setCurrentFault(FaultCase{});
        QVERIFY(waitForAnalysis(*doc));
        QCOMPARE(w.faultMatrix()->summaryLabel()->text().section("\nAnalysed", 0, 0),
                 summaryBefore.section("\nAnalysed", 0, 0));
        QTRY_COMPARE(w.hoverSectionView()->grab().toImage(), hoverBefore);
        QTRY_COMPARE(w.admissibleSetView()->grabImage(), setBefore);
    }

    void newFromPresetReplacesProject() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.document()->flipSpin(0);
        int asked = 0;
        w.setUnsavedChangesQuestion([&] {
            ++asked;
            return QMessageBox::Discard;
        });
        w.newFromPreset("quad-pnpn");
        QCOMPARE(asked, 1);
        QCOMPARE(w.document()->airframe().rotorCount(), 4);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QVERIFY(!w.isWindowModified());
        QVERIFY(w.document()->filePath().isEmpty());
        QVERIFY(waitForAnalysis(*w.document()));
        QCOMPARE(w.faultMatrix()->model()->rowCount(), 1 + 4 + 6);
    }

    // Once, the admissible-set view's legend covered the top of the set and the tau_x title
    // touched the view's bottom edge. In the window at 1280 x 800 and at 1600 x 1000, the set's
    // bounds projected to the display lie in the scene's viewport, apart from the legend and the
    // title (a band of their own above the scene), and every axis title and tick label drawn lies
    // inside the scene's viewport; the legend's text has the same pixel size at both sizes.
    void admissibleSetLegendAndAxisTitlesClearOfTheSet() {
        int textPx[2] = {0, 0};
        const QSize sizes[2] = {QSize(1280, 800), QSize(1600, 1000)};
        for (int s = 0; s < 2; ++s) {
            MainWindow w(sourceTreeFile("/projects"));
            w.openProject(w.defaultProjectPath());
            w.resize(sizes[s]);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            w.document()->setCurrentFault(parseFaultSpec("3", 8));
            QVERIFY(waitForAnalysis(*w.document()));
            QTRY_VERIFY(w.document()->sections() && w.document()->sections()->fault.order() == 1);
            AdmissibleSetView* view = w.admissibleSetView();
            QTRY_VERIFY(view->band()->legendTexts().size() == 3);
            QImage image = view->grabImage();
            const QString where = QStringLiteral("window %1x%2, view %3x%4")
                                      .arg(sizes[s].width())
                                      .arg(sizes[s].height())
                                      .arg(view->vtkView()->width())
                                      .arg(view->vtkView()->height());
            qInfo("%s", qPrintable(where));
            vtkRenderer* renderer = view->vtkView()->renderer();
            const SceneBand* band = view->band();
            const QRectF scene(band->sceneViewport());
            QCOMPARE(scene.width(), double(view->vtkView()->width()));
            QVERIFY(scene.height() > 0.6 * view->vtkView()->height());  // the band takes little of it
            // The set's bounds (the axes' box, in display units) projected: the 8 corners' hull box.
            double b[6];
            view->axes()->GetBounds(b);
            double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
            for (int c = 0; c < 8; ++c) {
                renderer->SetWorldPoint(b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)], 1.0);
                renderer->WorldToDisplay();
                const double* d = renderer->GetDisplayPoint();
                x0 = std::min(x0, d[0]), x1 = std::max(x1, d[0]), y0 = std::min(y0, d[1]), y1 = std::max(y1, d[1]);
            }
            const QRectF footprint(QPointF(x0, y0), QPointF(x1, y1));
            const auto text = [](const QRectF& r) {
                return QStringLiteral("(%1, %2)-(%3, %4)").arg(r.left()).arg(r.top()).arg(r.right()).arg(r.bottom());
            };
            const bool big = footprint.width() > 100 && footprint.height() > 100;
            QVERIFY2(scene.contains(footprint), qPrintable(where + ": set " + text(footprint) + " in " + text(scene)));
            const QRectF legend(band->legendBox()), title(band->titleBox());
            QVERIFY(!legend.isEmpty() && !title.isEmpty());
            QVERIFY2(!legend.intersects(footprint),
                     qPrintable(where + ": legend " + text(legend) + " on the set " + text(footprint)));
            QVERIFY2(!title.intersects(footprint), qPrintable(where + ": title " + text(title)));
            const QRectF window(0, 0, view->vtkView()->width(), view->vtkView()->height());
            QVERIFY2(window.contains(legend), qPrintable(where + ": legend " + text(legend)));
            QVERIFY2(window.contains(title), qPrintable(where + ": title " + text(title)));
            const std::vector<QRectF> titles = view->axes()->titleBoxes(renderer);
            {  // for a person to look at: the measured boxes drawn on the view (display y runs up)
                QPainter p(&image);
                const double H = image.height();
                auto draw = [&](const QRectF& r, const QColor& c) {
                    p.setPen(c);
                    p.drawRect(QRectF(r.left(), H - r.bottom(), r.width(), r.height()));
                };
                draw(footprint, Qt::blue);
                draw(legend, Qt::darkGreen);
                for (const QRectF& t : titles) draw(t, Qt::red);
                for (const QRectF& l : view->axes()->labelBoxes(renderer)) draw(l, Qt::magenta);
            }
            QVERIFY(savePicture(
                image, QStringLiteral("admissible-set-%1x%2.png").arg(sizes[s].width()).arg(sizes[s].height())));
            QCOMPARE(static_cast<int>(titles.size()), 3);
            for (const QRectF& t : titles)
                QVERIFY2(t.width() > 10 && scene.contains(t),
                         qPrintable(where + ": axis title " + text(t) + " outside " + text(scene)));
            const std::vector<QRectF> labels = view->axes()->labelBoxes(renderer);
            QVERIFY(labels.size() >= 6);
            for (const QRectF& l : labels)
                QVERIFY2(scene.contains(l), qPrintable(where + ": tick label " + text(l) + " outside " + text(scene)));
            textPx[s] = band->legendTextPx();
            for (const QString& entry : band->legendTexts()) QVERIFY(!entry.trimmed().isEmpty());
            QVERIFY2(big, qPrintable(where + ": set only " + text(footprint)));
            w.document()->setCurrentFault(FaultCase{});
        }
        QVERIFY(textPx[0] >= 10);
        QCOMPARE(textPx[1], textPx[0]);
    }

    // Once, the hexacopter's T axis read "0 5 10 15 20 25 30 35" run together as "20253035" (VTK
    // chose the ticks from the range alone). In the window at both sizes, for the three airframes and
    // a fault each: every axis has at least two labels, at round values (multiples of the labelled
    // step) that VTK drew where the studio put them, and no two labels of one axis touch.
    void admissibleSetTickLabelsApartAndRound_data() {
        QTest::addColumn<QString>("project");
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QSize>("size");
        for (const QSize size : {QSize(1280, 800), QSize(1600, 1000)})
            for (const auto& [project, fault] :
                 {std::pair{"hexa-pnpnpn.json", "3,6"}, std::pair{"hexa-pnpnpn.json", ""},
                  std::pair{"octo-ppnnppnn.json", "1,2"}, std::pair{"quad-pnpn.json", ""}})
                QTest::addRow("%s %s %dx%d", project, *fault ? fault : "healthy", size.width(), size.height())
                    << QString::fromLatin1(project) << QString::fromLatin1(fault) << size;
    }
    void admissibleSetTickLabelsApartAndRound() {
        QFETCH(QString, project);
        QFETCH(QString, fault);
        QFETCH(QSize, size);
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(sourceTreeFile(qPrintable("/projects/" + project)));
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        studio::Document* doc = w.document();
        if (!fault.isEmpty()) doc->setCurrentFault(parseFaultSpec(fault.toStdString(), doc->airframe().rotorCount()));
        QVERIFY(waitForAnalysis(*doc));
        QTRY_VERIFY(doc->sections() && doc->sections()->fault.order() == (fault.isEmpty() ? 0 : 1 + fault.count(',')));
        AdmissibleSetView* view = w.admissibleSetView();
        QImage image = view->grabImage();
        vtkRenderer* renderer = view->vtkView()->renderer();
        StudioCubeAxes* axes = view->axes();
        drawTickLabelBoxes(image, axes, renderer);
        QVERIFY(savePicture(image, QStringLiteral("admissible-set-ticks-%1-%2-%3x%4.png")
                                       .arg(QFileInfo(project).baseName(), fault.isEmpty() ? "healthy" : fault)
                                       .arg(size.width())
                                       .arg(size.height())));
        const QString problems = tickLabelProblems(axes, renderer);
        QVERIFY2(problems.isEmpty(), qPrintable(problems));
    }

    // Once, at 1280 x 800 the Simulation dock was lower than its plots' minimum (504 px) and the
    // body-rates plot could not be reached. Every plot can be scrolled into view, whole, inside the
    // window, at a readable height.
    void simulationPlotsReachableAt1280x800() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.showMissionLayout();
        QDockWidget* dock = w.findChild<QDockWidget*>("simulationDock");
        QVERIFY(dock);
        dock->raise();
        SimulationPanel* panel = w.simulationPanel();
        QTRY_VERIFY(panel->isVisible() && panel->plotScroll()->viewport()->height() > 0);
        qInfo("dock %dx%d, plot column viewport %dx%d", dock->width(), dock->height(),
              panel->plotScroll()->viewport()->width(), panel->plotScroll()->viewport()->height());
        // The part of a widget that its ancestors up to the window leave uncut, in its own coordinates.
        auto shownPart = [&w](QWidget* widget) {
            QRect r = widget->rect();
            QPoint offset;
            for (QWidget* x = widget; x != &w && x->parentWidget(); x = x->parentWidget()) {
                offset += x->pos();
                r &= x->parentWidget()->rect().translated(-offset);
            }
            return r;
        };
        for (int k = 0; k < SimulationPanel::kPlotCount; ++k) {
            QChartView* plot = panel->chartView(k);
            if (plot->isHidden()) continue;  // the air's plots, for a flight in the air only
            // (scrolled again while the window's first layout settles)
            const bool shown = QTest::qWaitFor(
                [&] {
                    // (ensureWidgetVisible only brings a graphics view's input-method point into view)
                    const QPoint c = plot->mapTo(panel->plotScroll()->widget(), plot->rect().center());
                    panel->plotScroll()->ensureVisible(c.x(), c.y(), plot->width() / 2 + 1, plot->height() / 2 + 1);
                    return shownPart(plot) == plot->rect();
                },
                5000);
            const QString what = QStringLiteral("plot %1 (%2x%3)").arg(k).arg(plot->width()).arg(plot->height());
            QVERIFY2(plot->height() >= 180, qPrintable(what));
            QVERIFY2(plot->width() >= 220, qPrintable(what));
            const QRect seen = shownPart(plot);
            Q_UNUSED(shown);  // the message below says what was seen
            QVERIFY2(seen == plot->rect(), qPrintable(what + QStringLiteral(": not wholly shown, only (%1, %2) %3x%4")
                                                                 .arg(seen.x())
                                                                 .arg(seen.y())
                                                                 .arg(seen.width())
                                                                 .arg(seen.height())));
            const QRect inWindow(plot->mapTo(&w, QPoint(0, 0)), plot->size());
            QVERIFY2(w.rect().contains(inWindow), qPrintable(what + ": outside the window"));
        }
        QVERIFY(savePicture(w.grab(), "main-window-1280x800-simulation.png"));  // scrolled to the body rates

        // On a 1600 x 1000 screen in the mission layout the five plots share the column: all shown at once.
        w.resize(1600, 1000);
        w.showMissionLayout();
        dock->raise();
        auto allShown = [&] {
            for (int k = 0; k < SimulationPanel::kPlotCount; ++k) {
                QChartView* plot = panel->chartView(k);
                if (plot->isHidden()) continue;
                if (shownPart(plot) != plot->rect() || plot->height() < SimulationPanel::kPlotFitHeight) return false;
            }
            return true;
        };
        QTRY_VERIFY(allShown());
        qInfo("1600x1000: plot column viewport %dx%d, plot height %d", panel->plotScroll()->viewport()->width(),
              panel->plotScroll()->viewport()->height(), panel->chartView(0)->height());
        QVERIFY(savePicture(w.grab(), "main-window-1600x1000-simulation.png"));
    }

    // Once, scrolling the planner settings turned "RSP* max rounds" from 10 to 8 on the way. The wheel
    // over a spin box without the keyboard focus scrolls the settings box and leaves the value; once
    // the box has the focus, the wheel steps it.
    void wheelOverUnfocusedSpinBoxScrollsInsteadOfEditing() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.showMissionLayout();
        w.dock("plannerDock")->raise();
        auto* rounds = w.findChild<QSpinBox*>("rspStarMaxRounds");
        QVERIFY(rounds);
        QTRY_VERIFY(rounds->isVisible());
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        w.findChild<QPushButton*>("runComparison")->setFocus();
        QVERIFY(!rounds->hasFocus());
        const int before = rounds->value();
        auto wheel = [](QWidget* target, int steps) { spontaneousWheel(target, 120 * steps); };
        QScrollArea* box = nullptr;
        for (QWidget* p = rounds->parentWidget(); p && !box; p = p->parentWidget()) box = qobject_cast<QScrollArea*>(p);
        QVERIFY(box);
        box->verticalScrollBar()->setValue(0);
        wheel(rounds, -2);
        QCOMPARE(rounds->value(), before);
        QVERIFY(!rounds->hasFocus());
        if (box->verticalScrollBar()->maximum() > 0) QVERIFY(box->verticalScrollBar()->value() > 0);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        rounds->setFocus();
        QTRY_VERIFY(rounds->hasFocus());
        wheel(rounds, -1);
        QCOMPARE(rounds->value(), before - 1);
    }

    // Once, the wheel over the waypoint table, at the end of its rows, scrolled the Mission dock's page
    // and its toolbar out of view. The table keeps the wheel; the page stays where it was.
    void wheelOverWaypointTableKeepsThePage() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QDockWidget* dock = w.dock("missionDock");
        dock->raise();
        // A short dock, so that the page scrolls (its contents are taller than the dock); in the design
        // layout, where the rotor editor takes the rest of the height.
        w.resizeDocks({dock}, {200}, Qt::Vertical);
        auto* table = w.findChild<QTableView*>("waypointTable");
        QVERIFY(table);
        QTRY_VERIFY(table->isVisible());
        auto* page = qobject_cast<QScrollArea*>(dock->widget());
        QVERIFY(page);
        QTRY_VERIFY(page->verticalScrollBar()->maximum() > 0);
        QTRY_VERIFY(table->verticalScrollBar()->maximum() > 0);
        table->verticalScrollBar()->setValue(table->verticalScrollBar()->maximum());
        page->verticalScrollBar()->setValue(0);
        spontaneousWheel(table->viewport(), -360);
        QCOMPARE(page->verticalScrollBar()->value(), 0);
        QCOMPARE(table->verticalScrollBar()->value(), table->verticalScrollBar()->maximum());
    }

    // Once, clicking a campaign cell added an "Add fault event" undo step (the flown case's events were
    // written into the project's simulation block) and so marked the campaign stale. Showing a flown case
    // changes nothing of the project.
    void flownCampaignCaseIsNoEdit() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const Project before = w.document()->project();
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = QStringLiteral("RIP");
        run->faults = {{12.5, 2, 0.0}, {12.5, 5, 0.0}};
        w.document()->setSimulation(run);
        emit w.campaignPanel()->caseFlown(0);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QVERIFY(!w.document()->isModified());
        QVERIFY(w.document()->project().simulation == before.simulation);
        QTRY_VERIFY(w.simulationPanel()->isVisible());
    }

    // Once, the Campaign dock's status line was cut to "stale: the": a word-wrapped label got the height
    // of its text at its minimum width, not at the dock's. At both window sizes and in both layouts,
    // every word-wrapped label of every dock is as high as its text needs at its width.
    void wrappedLabelsShowEveryLine_data() {
        QTest::addColumn<QSize>("size");
        QTest::addColumn<bool>("mission");
        for (const QSize size : {QSize(1280, 800), QSize(1600, 1000)})
            for (const bool mission : {false, true})
                QTest::addRow("%dx%d %s", size.width(), size.height(), mission ? "mission" : "design")
                    << size << mission;
    }
    void wrappedLabelsShowEveryLine() {
        QFETCH(QSize, size);
        QFETCH(bool, mission);
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(showDefaultProjectAt(w, size, mission));
        QVERIFY(waitForAnalysis(*w.document()));
        // The status of a stale campaign, as long as it gets (the dock's longest line).
        auto* campaignStatus = w.findChild<QLabel*>("campaignStatus");
        QVERIFY(campaignStatus);
        campaignStatus->setText(
            "Stored campaign: 3 plans x 16 modes x 5 fault times = 240 flights, allocation exact, detection "
            "rls; degraded beyond 0.5 m; stale: the airframe, mission, planner, simulation block or design "
            "changed since it was flown");
        for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
            dock->raise();
            QTRY_VERIFY(dock->widget()->isVisible());
            QApplication::processEvents();
            QString cut;
            const bool whole = QTest::qWaitFor(
                [&] {
                    cut.clear();
                    for (QLabel* label : dock->findChildren<QLabel*>()) {
                        if (!label->isVisible() || !label->wordWrap() || label->text().isEmpty()) continue;
                        const int needed = label->heightForWidth(label->width());
                        if (label->height() + 1 < needed)
                            cut += QStringLiteral("'%1' %2x%3 needs %4 px; ")
                                       .arg(label->text().left(40))
                                       .arg(label->width())
                                       .arg(label->height())
                                       .arg(needed);
                    }
                    return cut.isEmpty();
                },
                2000);
            QVERIFY2(whole, qPrintable(dock->objectName() + ": " + cut));
        }
    }

    // Once, the bottom tabs read "Fault ma…", "Simulat…", "Campa…" at 1600 x 1000: every tab's text is whole
    // (a group too narrow for them scrolls), in both layouts and at both sizes.
    void dockTabsShowWholeNames_data() { wrappedLabelsShowEveryLine_data(); }
    void dockTabsShowWholeNames() {
        QFETCH(QSize, size);
        QFETCH(bool, mission);
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(showDefaultProjectAt(w, size, mission));
        int tabs = 0;
        for (QTabBar* bar : w.findChildren<QTabBar*>(Qt::FindDirectChildrenOnly)) {
            if (!bar->isVisible()) continue;
            const int pad = bar->style()->pixelMetric(QStyle::PM_TabBarTabHSpace, nullptr, bar);
            for (int i = 0; i < bar->count(); ++i, ++tabs) {
                const int needed = bar->fontMetrics().horizontalAdvance(bar->tabText(i)) + pad;
                QVERIFY2(bar->tabRect(i).width() + 1 >= needed,
                         qPrintable(QStringLiteral("tab '%1' %2 px wide, its text needs %3")
                                        .arg(bar->tabText(i))
                                        .arg(bar->tabRect(i).width())
                                        .arg(needed)));
            }
        }
        QVERIFY(tabs >= 14);  // ten beside the fault matrix, two beside each set view
        // The short names fit the bottom group without scrolling at 1600 x 1000.
        if (size.width() >= 1600 && !mission)
            for (QTabBar* bar : w.findChildren<QTabBar*>(Qt::FindDirectChildrenOnly))
                if (bar->isVisible() && bar->count() >= 10)
                    QVERIFY2(bar->tabRect(bar->count() - 1).right() <= bar->width(),
                             qPrintable(QStringLiteral("the last tab ends at %1 of %2 px")
                                            .arg(bar->tabRect(bar->count() - 1).right())
                                            .arg(bar->width())));
    }

    // Once, the Campaign dock's settings were cut at the right ("0.500", "Clea") by a scroll area that
    // never scrolls sideways: in every dock, such an area's content is no wider than its viewport.
    void noSidewaysCutInDocks_data() { wrappedLabelsShowEveryLine_data(); }
    void noSidewaysCutInDocks() {
        QFETCH(QSize, size);
        QFETCH(bool, mission);
        MainWindow w(sourceTreeFile("/projects"));
        QVERIFY(showDefaultProjectAt(w, size, mission));
        int checked = 0;
        for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
            dock->raise();
            QTRY_VERIFY(dock->widget()->isVisible());
            QApplication::processEvents();
            for (QScrollArea* area : dock->findChildren<QScrollArea*>()) {
                if (!area->isVisible() || !area->widget() || !area->widgetResizable() ||
                    area->horizontalScrollBarPolicy() != Qt::ScrollBarAlwaysOff)
                    continue;
                ++checked;
                QTRY_VERIFY2(area->widget()->width() <= area->viewport()->width(),
                             qPrintable(QStringLiteral("%1: content %2 px wide in a viewport of %3")
                                            .arg(dock->objectName())
                                            .arg(area->widget()->width())
                                            .arg(area->viewport()->width())));
            }
        }
        QVERIFY(checked >= 3);
    }

    // Once, the dock kept "Admissible set (τz = 0)" while the view showed the section T = 30 N.
    void admissibleSetDockNamesItsSection() {
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(waitForAnalysis(*w.document()));
        QDockWidget* dock = w.dock("admissibleSetDock");
        QCOMPARE(dock->windowTitle(), QString("Admissible set (τz = 0 N m)"));
        QVERIFY(w.admissibleSetView()->setSection(0, 30.0).isEmpty());
        QCOMPARE(dock->windowTitle(), QString("Admissible set (T = 30 N)"));
        QVERIFY(w.admissibleSetView()->setSection(3, 0.0).isEmpty());
        QCOMPARE(dock->windowTitle(), QString("Admissible set (τz = 0 N m)"));
    }

    // A new user gets a welcome above the editor (what the studio does, three things to try, the user
    // guide); dismissed, it stays away in the next window. It takes little of a 1280 x 800 window.
    void welcomeShowsOnceUntilDismissed() {
        QSettings().remove("welcome/dismissed");
        {
            MainWindow w(sourceTreeFile("/projects"));
            w.newFromTemplate();
            w.resize(1280, 800);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QWidget* welcome = w.welcomePanel();
            QTRY_VERIFY(welcome->isVisible());
            const QString text = w.findChild<QLabel*>("welcomeText")->text();
            for (const char* part : {"fault matrix", "Run comparison", "Simulation", "user guide"})
                QVERIFY2(text.contains(QLatin1String(part)), part);
            auto* label = w.findChild<QLabel*>("welcomeText");
            QVERIFY(label->height() + 1 >= label->heightForWidth(label->width()));  // every line shown
            QVERIFY2(welcome->height() <= 110, qPrintable(QString::number(welcome->height())));
            QVERIFY(savePicture(w.grab(), "main-window-1280x800-welcome.png"));
            QTest::mouseClick(w.findChild<QPushButton*>("welcomeDismiss"), Qt::LeftButton);
            QVERIFY(!welcome->isVisible());
        }
        MainWindow again(sourceTreeFile("/projects"));
        again.newFromTemplate();
        again.show();
        QVERIFY(QTest::qWaitForWindowExposed(&again));
        QVERIFY(!again.welcomePanel()->isVisible());
        QSettings().remove("welcome/dismissed");
    }

    void screenshotsAreWritten() {
        QTemporaryDir dir;
        MainWindow w(sourceTreeFile("/projects"));
        w.openProject(w.defaultProjectPath());
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(waitForAnalysis(*w.document()));
        const QStringList files = w.saveScreenshots(dir.path());
        QCOMPARE(files.size(), 5);
        for (const QString& f : files) {
            QImage img(f);
            QVERIFY2(!img.isNull() && img.width() > 100, qPrintable(f));
        }
    }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
