// Main window: default project, title and modified mark, open errors keep the project, recent
// files, close with unsaved changes asks, selecting a fault row updates every view, screenshots.
// GL (the window hosts the VTK view): needs X.
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoView>

#include "core/controllability.h"
#include "studio/document.h"
#include "test_helpers.h"
#include "widgets/airframe/admissible_set_view.h"
#include "widgets/airframe/fault_matrix_view.h"
#include "widgets/airframe/fault_table_model.h"
#include "widgets/airframe/hover_section_view.h"
#include "widgets/airframe/rotor_editor.h"
#include "widgets/airframe/rotor_layout_view.h"
#include "widgets/common/vtk_view.h"
#include "widgets/main_window.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::widgets::testing;

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        if (!VtkView::platformSupportsGl())
            QSKIP("the main window hosts VTK views: needs X (xvfb-run); platform is offscreen");
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void titleShowsNameAndModifiedMark() {
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
                w.dock("undoHistoryDock") && w.dock("layoutSearchDock") && w.dock("campaignDock"));
        QVERIFY(w.layoutSearchPanel());
        QVERIFY(w.campaignPanel());
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
    }

    void wrenchModelMenuIsAnUndoableEdit() {
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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

    // Issue 15 item 2: with no argument the studio opens an untitled project from the bundled
    // template; the sample file is never the save target, recent files do not list it, and Save
    // starts outside the samples' folder.
    void templateIsUntitledAndNeverTheSaveTarget() {
        QSettings().remove("recentFiles");
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
        const QString projectsDir = QDir(MAVRISK_SOURCE_DIR "/projects").canonicalPath();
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

    // Issue 15, item 7: a parse error names line and column (not the JSON library's code); a refused
    // edit goes to the status bar with 1-based names, never into a dialog.
    void refusalsAreHumanAndNeverModal() {
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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

    // Issue 15, item 5: on a 1280 x 800 screen (this test's Xvfb) the first window fits the screen,
    // every column of the rotor table and of the fault matrix is shown whole, and in the mission
    // layout the planner's Run comparison button is on screen.
    void firstWindowFitsTheScreen() {
        QSettings().remove("mainWindow/geometry");
        QSettings().remove("mainWindow/state");
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
        w.newFromTemplate();
        QVERIFY(!w.openProject(QStringLiteral(MAVRISK_SOURCE_DIR "/projects")));
        QVERIFY2(w.lastMessage().contains("is a folder, not a project file"), qPrintable(w.lastMessage()));
        QCOMPARE(w.document()->airframe().rotorCount(), 8);
    }

    void closeWithUnsavedChangesAsks() {
        QTemporaryDir dir;
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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

    void faultRowSelectionUpdatesEveryView() {
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
        w.setUnsavedChangesQuestion([] { return QMessageBox::Discard; });
        QVERIFY(w.openProject(w.defaultProjectPath()));
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Document* doc = w.document();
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
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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

    void screenshotsAreWritten() {
        QTemporaryDir dir;
        MainWindow w(QStringLiteral(MAVRISK_SOURCE_DIR "/projects"));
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
