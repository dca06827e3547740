// Mission editor: generators through the editor equal the core generators, cell edits are one
// undoable command restored bit for bit, bad input is refused with a message naming the field
// and changes nothing, CSV import / export round trip.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <numbers>

#include "core/planning/mission_generators.h"
#include "core/project/project.h"
#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/mission/mission_editor.h"
#include "widgets/mission/waypoint_table_model.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

nlohmann::json missionJson(const studio::Document& doc) {
    return doc.project().mission ? planning::missionToJson(*doc.project().mission) : nlohmann::json();
}

template <typename T>
T* child(QWidget& w, const char* name) {
    T* c = w.findChild<T*>(QLatin1String(name));
    if (!c) qFatal("no child %s", name);
    return c;
}

void typeInto(QLineEdit* edit, const QString& text) {
    edit->setText(text);
    emit edit->editingFinished();
}

}  // namespace

class TestMissionEditor : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void generatorsThroughTheEditorEqualTheCore_data() {
        QTest::addColumn<int>("generator");
        QTest::addColumn<QString>("command");
        QTest::newRow("Viviani") << int(MissionEditor::Viviani) << "Generate Viviani mission (15 waypoints)";
        QTest::newRow("circle") << int(MissionEditor::Circle) << "Generate circle mission (15 waypoints)";
        QTest::newRow("Gerono") << int(MissionEditor::FigureEightGerono)
                                << "Generate figure-eight (Gerono) mission (15 waypoints)";
        QTest::newRow("Bernoulli") << int(MissionEditor::FigureEightBernoulli)
                                   << "Generate figure-eight (Bernoulli) mission (15 waypoints)";
    }
    void generatorsThroughTheEditorEqualTheCore() {
        QFETCH(int, generator);
        QFETCH(QString, command);
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        const int commands = doc.undoStack()->count();
        planning::Mission expected;
        editor.setGenerator(static_cast<MissionEditor::Generator>(generator));
        if (generator == MissionEditor::Viviani) {
            child<QDoubleSpinBox>(editor, "vivianiRadius")->setValue(12.5);
            child<QDoubleSpinBox>(editor, "vivianiBaseHeight")->setValue(30);
            child<QDoubleSpinBox>(editor, "vivianiYaw")->setValue(45);
            child<QSpinBox>(editor, "vivianiCount")->setValue(15);
            child<QComboBox>(editor, "vivianiSpacing")->setCurrentIndex(1);
            planning::VivianiMissionSettings vs;
            vs.curve.radius_m = 12.5;
            vs.curve.baseHeight_m = 30;
            vs.curve.yaw_rad = 45 / (180 / std::numbers::pi);
            vs.curve.duration_s = 20;
            vs.waypointCount = 15;
            vs.uniformInArcLength = false;
            expected = planning::makeVivianiMission(vs);
        } else if (generator == MissionEditor::Circle) {
            child<QDoubleSpinBox>(editor, "circleCentreX")->setValue(4);
            child<QDoubleSpinBox>(editor, "circleRadius")->setValue(8);
            child<QDoubleSpinBox>(editor, "circleHeight")->setValue(15);
            child<QSpinBox>(editor, "circleCount")->setValue(15);
            planning::CircleMissionSettings cs;
            cs.centre_m = {4, 0};
            cs.radius_m = 8;
            cs.height_m = 15;
            cs.waypointCount = 15;
            expected = planning::makeCircleMission(cs);
        } else {
            child<QDoubleSpinBox>(editor, "eightSize")->setValue(6);
            child<QDoubleSpinBox>(editor, "eightHeight")->setValue(9);
            child<QSpinBox>(editor, "eightCount")->setValue(15);
            planning::FigureEightMissionSettings es;
            es.kind = generator == MissionEditor::FigureEightGerono ? planning::LemniscateKind::Gerono
                                                                    : planning::LemniscateKind::Bernoulli;
            es.size_m = 6;
            es.height_m = 9;
            es.waypointCount = 15;
            expected = planning::makeFigureEightMission(es);
        }
        QTest::mouseClick(child<QPushButton>(editor, "generateButton"), Qt::LeftButton);
        QVERIFY2(editor.message().isEmpty(), qPrintable(editor.message()));
        QVERIFY(doc.project().mission);
        QVERIFY(doc.project().mission->mission.waypoints == expected.waypoints);
        QCOMPARE(*doc.project().mission->mission.duration_s, 20.0);
        QCOMPARE(doc.project().mission->generator.has_value(), generator == MissionEditor::Viviani);
        // One command, named after the generator; the table shows the new waypoints.
        QCOMPARE(doc.undoStack()->count(), commands + 1);
        QCOMPARE(doc.undoStack()->undoText(), command);
        QCOMPARE(editor.waypointModel()->rowCount(), 15);
        QCOMPARE(editor.waypointModel()->index(3, WaypointTableModel::X).data(Qt::UserRole).toDouble(),
                 expected.waypoints[3].q[0]);
        if (generator == MissionEditor::Viviani) QVERIFY(savePicture(editor.grab(), "mission_editor_generate.png"));
    }

    // Once, a generated waypoint at the origin showed y = "-0.000" (rounding of a sine).
    void coordinatesNearZeroShowAsZero() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        WaypointTableModel* model = editor.waypointModel();
        QVERIFY(model->setData(model->index(3, WaypointTableModel::Y), "-2.4e-16", Qt::EditRole));
        QCOMPARE(model->index(3, WaypointTableModel::Y).data().toString(), QStringLiteral("0.000"));
        QCOMPARE(model->index(3, WaypointTableModel::Y).data(Qt::UserRole).toDouble(), -2.4e-16);
        QVERIFY(model->setData(model->index(3, WaypointTableModel::Psi), "-0.001", Qt::EditRole));
        QCOMPARE(model->index(3, WaypointTableModel::Psi).data().toString(), QStringLiteral("0.00"));
    }

    void cellEditIsOneCommandAndUndoRestoresBitForBit() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        const Project original = doc.project();
        WaypointTableModel* model = editor.waypointModel();
        QVERIFY(model->setData(model->index(3, WaypointTableModel::X), "12.5", Qt::EditRole));
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.undoStack()->undoText(), QString("Edit waypoint 4, x [m]"));
        QCOMPARE(doc.project().mission->mission.waypoints[3].q[0], 12.5);
        QVERIFY(!doc.project().mission->generator);  // edited: no longer the generator's output
        // psi is typed in degrees and stored in radians.
        QVERIFY(model->setData(model->index(5, WaypointTableModel::Psi), "90", Qt::EditRole));
        QCOMPARE(doc.project().mission->mission.waypoints[5].q[3], 90 / (180 / std::numbers::pi));
        QVERIFY(model->setData(model->index(5, WaypointTableModel::Weight), "0.25", Qt::EditRole));
        const Project edited = doc.project();
        QCOMPARE(doc.undoStack()->count(), 3);
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QVERIFY(doc.project().mission->mission.waypoints == original.mission->mission.waypoints);
        QVERIFY(planning::missionToJson(*doc.project().mission) == planning::missionToJson(*original.mission));
        // The editor follows undo.
        QCOMPARE(model->index(3, WaypointTableModel::X).data(Qt::UserRole).toDouble(),
                 original.mission->mission.waypoints[3].q[0]);
        while (doc.undoStack()->canRedo()) doc.undoStack()->redo();
        QVERIFY(doc.project().mission->mission.waypoints == edited.mission->mission.waypoints);
        QCOMPARE(model->index(5, WaypointTableModel::Weight).data(Qt::UserRole).toDouble(), 0.25);
        editor.resize(640, 480);
        QVERIFY(savePicture(editor.grab(), "mission_editor_table.png"));
        auto* tabs = editor.findChild<QTabWidget*>();
        QVERIFY(tabs);
        tabs->setCurrentIndex(1);
        QVERIFY(savePicture(editor.grab(), "mission_editor_generator.png"));
        tabs->setCurrentIndex(2);
        QVERIFY(savePicture(editor.grab(), "mission_editor_timing.png"));
    }

    void editingThroughTheTableViewIsOneCommand() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        // Qt once warned "closeEditor called with an editor that does not belong to this
        // view" after every committed cell (the model was reset under the open editor).
        static QStringList warnings;
        warnings.clear();
        const QtMessageHandler previous =
            qInstallMessageHandler([](QtMsgType, const QMessageLogContext&, const QString& m) { warnings << m; });
        QTableView* view = editor.waypointView();
        const QModelIndex index = editor.waypointModel()->index(2, WaypointTableModel::Y);
        view->setCurrentIndex(index);
        view->edit(index);
        auto* line = view->viewport()->findChild<QLineEdit*>();
        QVERIFY(line);
        line->selectAll();
        QTest::keyClicks(line, "7.25");
        QTest::keyClick(line, Qt::Key_Return);
        // The delegate commits on Return through a queued call.
        QTRY_COMPARE(doc.project().mission->mission.waypoints[2].q[1], 7.25);
        QCOMPARE(doc.undoStack()->count(), 1);
        // A bad value typed into the cell: refused, message shown, nothing changed.
        view->edit(index);
        line = view->viewport()->findChild<QLineEdit*>();
        QVERIFY(line);
        line->selectAll();
        QTest::keyClicks(line, "nan");
        QTest::keyClick(line, Qt::Key_Return);
        QTRY_VERIFY(!editor.message().isEmpty());
        QCOMPARE(doc.project().mission->mission.waypoints[2].q[1], 7.25);
        QCOMPARE(doc.undoStack()->count(), 1);
        QVERIFY2(editor.message().startsWith("waypoint 3, y [m]: 'nan'"), qPrintable(editor.message()));
        QCoreApplication::processEvents();  // the view's queued editor handling
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        qInstallMessageHandler(previous);
        QVERIFY2(warnings.filter("closeEditor").isEmpty(), qPrintable(warnings.join('\n')));
        QCOMPARE(index.data(Qt::DisplayRole).toString(), QString("7.250"));
    }

    void rowOperationsAndBoundsAreUndoable() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        const auto before = doc.project().mission->mission;
        QVERIFY(editor.addWaypointAfter(0).isEmpty());
        QCOMPARE(doc.project().mission->mission.waypoints.size(), before.waypoints.size() + 1);
        QCOMPARE(doc.project().mission->mission.waypoints[1].q,
                 Eigen::Vector4d(0.5 * (before.waypoints[0].q + before.waypoints[1].q)));
        QVERIFY(editor.moveWaypoint(1, 1).isEmpty());
        QCOMPARE(doc.project().mission->mission.waypoints[1].q, before.waypoints[1].q);
        QVERIFY(editor.removeWaypoint(2).isEmpty());
        QVERIFY(doc.project().mission->mission.waypoints == before.waypoints);
        QCOMPARE(doc.undoStack()->count(), 3);
        // A bound: z >= 0 [m]; empty again removes it.
        auto* bounds = child<QTableWidget>(editor, "missionBounds");
        bounds->item(2, 0)->setText("0");
        QCOMPARE(doc.project().mission->mission.bounds.qMin[2], 0.0);
        bounds->item(2, 0)->setText("");
        QVERIFY(std::isinf(doc.project().mission->mission.bounds.qMin[2]));
        QCOMPARE(doc.undoStack()->count(), 5);
        // Planner samples through the editor.
        typeInto(child<QLineEdit>(editor, "plannerSamples"), "300");
        QCOMPARE(doc.project().planner->settings.samples, 300);
        QCOMPARE(doc.undoStack()->undoText(), QString("Set planner samples N = 300"));
        doc.undoStack()->undo();
        QCOMPARE(doc.project().planner->settings.samples, 210);
        QCOMPARE(child<QLineEdit>(editor, "plannerSamples")->text(), QString("210"));
    }

    void badInputIsRefusedWithAMessage_data() {
        QTest::addColumn<QString>("what");
        QTest::addColumn<QString>("field");
        QTest::addColumn<QString>("path");  // EditError::field, the engine's 0-based path
        QTest::newRow("fewer than 2 waypoints (remove)") << "remove"
                                                         << "mission.waypoints: needs at least 2 waypoints"
                                                         << "mission.waypoints";
        QTest::newRow("fewer than 2 waypoints (generator)") << "generate1"
                                                            << "mission.generator.waypoints: needs at least 2"
                                                            << "mission.generator.waypoints";
        QTest::newRow("NaN in a cell") << "nan"
                                       << "waypoint 2, y [m]: 'nan' is not finite"
                                       << "mission.waypoints[1].q[1]";
        QTest::newRow("text in a cell") << "text"
                                        << "waypoint 2, z [m]: 'abc' is not a number"
                                        << "mission.waypoints[1].q[2]";
        QTest::newRow("weight 1.5") << "weight"
                                    << "waypoint 2 weight (mission.waypoints[1].weight): must be in [0, 1]"
                                    << "mission.waypoints[1].weight";
        QTest::newRow("mission time 0")
            << "time0"
            << "mission.duration: the mission time must be a positive number of seconds, got '0'"
            << "mission.duration";
        QTest::newRow("mission time -3") << "time-3"
                                         << "mission.duration: the mission time must be a positive"
                                         << "mission.duration";
        QTest::newRow("samples 3") << "samples"
                                   << "planner.samples"
                                   << "planner.samples";
        QTest::newRow("bound NaN") << "bound"
                                   << "mission.bounds.q_max of x: 'nan' is not a finite number"
                                   << "mission.bounds.q_max[0]";
        QTest::newRow("waypoint outside bounds")
            << "outside"
            << "waypoint 1 z (mission.waypoints[0].q[2]): lies outside the mission bounds"
            << "mission.waypoints[0].q[2]";
    }
    void badInputIsRefusedWithAMessage() {
        QFETCH(QString, what);
        QFETCH(QString, field);
        QFETCH(QString, path);
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        WaypointTableModel* model = editor.waypointModel();
        if (what == "remove") {
            // Down to 2 waypoints (accepted), then one more (refused).
            planning::MissionBlock two = *doc.project().mission;
            two.generator.reset();
            two.mission.waypoints.resize(2);
            QVERIFY(doc.editMission(two, "two").accepted());
        }
        const nlohmann::json before = missionJson(doc);
        const nlohmann::json plannerBefore = planning::plannerToJson(*doc.project().planner);
        const int commands = doc.undoStack()->count();
        QSignalSpy rejected(&doc, &studio::Document::editRejected);
        if (what == "remove") {
            QVERIFY(!editor.removeWaypoint(0).isEmpty());
        } else if (what == "generate1") {
            child<QSpinBox>(editor, "vivianiCount")->setValue(1);
            QTest::mouseClick(child<QPushButton>(editor, "generateButton"), Qt::LeftButton);
        } else if (what == "nan") {
            QVERIFY(!model->setData(model->index(1, WaypointTableModel::Y), "nan", Qt::EditRole));
        } else if (what == "text") {
            QVERIFY(!model->setData(model->index(1, WaypointTableModel::Z), "abc", Qt::EditRole));
        } else if (what == "weight") {
            QVERIFY(!model->setData(model->index(1, WaypointTableModel::Weight), "1.5", Qt::EditRole));
        } else if (what == "time0") {
            typeInto(child<QLineEdit>(editor, "missionTime"), "0");
        } else if (what == "time-3") {
            typeInto(child<QLineEdit>(editor, "missionTime"), "-3");
        } else if (what == "samples") {
            typeInto(child<QLineEdit>(editor, "plannerSamples"), "3");
        } else if (what == "bound") {
            child<QTableWidget>(editor, "missionBounds")->item(0, 1)->setText("nan");
        } else if (what == "outside") {
            child<QTableWidget>(editor, "missionBounds")->item(2, 1)->setText("10");  // z <= 10 m, waypoints at 50 m
        }
        QVERIFY2(editor.message().startsWith(field), qPrintable(editor.message()));
        QVERIFY(editor.findChild<QLabel*>("missionMessage")->isVisibleTo(&editor));
        // One way to refuse: text, NaN and a weight of 1.5 all reach the window the
        // same way (the document's editRejected: the status bar), none in a dialog.
        // Once, as a struct: the engine's path of the field (for the CLI's and the file's names) and
        // the message shown.
        QCOMPARE(rejected.count(), 1);
        const studio::EditError refusal = rejected.last().at(0).value<studio::EditError>();
        QCOMPARE(refusal.message, editor.message());
        QCOMPARE(QString::fromStdString(refusal.field), path);
        QVERIFY(missionJson(doc) == before);
        QVERIFY(planning::plannerToJson(*doc.project().planner) == plannerBefore);
        QCOMPARE(doc.undoStack()->count(), commands);
        // The fields show the project's values again.
        QCOMPARE(child<QLineEdit>(editor, "missionTime")->text(), QString("20"));
        if (what == "time0") QVERIFY(savePicture(editor.grab(), "mission_editor_refused.png"));
        // The next accepted edit clears the message.
        QVERIFY(model->setData(model->index(0, WaypointTableModel::Weight), "0.5", Qt::EditRole));
        QVERIFY(editor.message().isEmpty());
    }

    void waypointTimesCanBeGivenAndEdited() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        WaypointTableModel* model = editor.waypointModel();
        // One time alone is refused (all or none) ...
        QVERIFY(!model->setData(model->index(3, WaypointTableModel::Time), "3", Qt::EditRole));
        QVERIFY(editor.message().contains("time"));
        // ... so times are first spread uniformly (one command), then edited one by one.
        QVERIFY(editor.setUniformTimes(true).isEmpty());
        QCOMPARE(*doc.project().mission->mission.waypoints[10].time_s, 10.0);
        QCOMPARE(*doc.project().mission->mission.waypoints[20].time_s, 20.0);
        QVERIFY(model->setData(model->index(3, WaypointTableModel::Time), "3.5", Qt::EditRole));
        QCOMPARE(*doc.project().mission->mission.waypoints[3].time_s, 3.5);
        // Not increasing: refused with the field.
        QVERIFY(!model->setData(model->index(3, WaypointTableModel::Time), "5", Qt::EditRole));
        QVERIFY2(editor.message().startsWith("waypoint 5 time (mission.waypoints[4].time): must be later"),
                 qPrintable(editor.message()));
        QVERIFY(editor.setUniformTimes(false).isEmpty());
        QVERIFY(!doc.project().mission->mission.waypoints[3].time_s);
        QCOMPARE(doc.undoStack()->count(), 3);
    }

    void missionTimeIsOneCommand() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        typeInto(child<QLineEdit>(editor, "missionTime"), "25");
        QCOMPARE(*doc.project().mission->mission.duration_s, 25.0);
        QCOMPARE(doc.project().mission->generator->curve.duration_s, 25.0);
        QCOMPARE(doc.undoStack()->count(), 1);
        typeInto(child<QLineEdit>(editor, "missionTime"), "25");  // unchanged: no command
        QCOMPARE(doc.undoStack()->count(), 1);
        doc.undoStack()->undo();
        QCOMPARE(child<QLineEdit>(editor, "missionTime")->text(), QString("20"));
    }

    void csvImportRoundTrip() {
        QTemporaryDir dir;
        const QString path = dir.filePath("waypoints.csv");
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        MissionEditor editor(&doc);
        WaypointTableModel* model = editor.waypointModel();
        QVERIFY(model->setData(model->index(2, WaypointTableModel::Weight), "0.3", Qt::EditRole));
        QVERIFY(model->setData(model->index(4, WaypointTableModel::Psi), "-30", Qt::EditRole));
        const planning::Mission exported = doc.project().mission->mission;
        QVERIFY(editor.exportCsv(path).isEmpty());
        editor.setGenerator(MissionEditor::Circle);
        QVERIFY(editor.generate().isEmpty());
        QVERIFY(doc.project().mission->mission.waypoints != exported.waypoints);
        const int commands = doc.undoStack()->count();
        QVERIFY2(editor.importCsv(path).isEmpty(), qPrintable(editor.message()));
        QCOMPARE(doc.undoStack()->count(), commands + 1);
        QCOMPARE(doc.undoStack()->undoText(), QString("Import 21 waypoints from waypoints.csv"));
        QVERIFY(doc.project().mission->mission.waypoints == exported.waypoints);

        // A bad file: the message names line and column; nothing changes.
        const QString bad = dir.filePath("bad.csv");
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("x,y,z\n0,0,1\n1,0,1\n2,0,abc\n");
        f.close();
        const nlohmann::json before = missionJson(doc);
        QCOMPARE(editor.importCsv(bad), QString("bad.csv line 4, column z: 'abc' is not a number"));
        QCOMPARE(editor.message(), QString("bad.csv line 4, column z: 'abc' is not a number"));
        QVERIFY(missionJson(doc) == before);
        QCOMPARE(doc.undoStack()->count(), commands + 1);
    }

    void projectWithoutMissionShowsTheDefault() {
        studio::Document doc;
        Project p = loadProject(projectPath("octo-ppnnppnn.json").toStdString());
        p.mission.reset();
        doc.newProject(p);
        MissionEditor editor(&doc);
        QVERIFY(editor.notice().contains("no mission"));
        QCOMPARE(editor.waypointModel()->rowCount(), 21);
        QVERIFY(editor.waypointModel()->mission().waypoints == planning::makeVivianiMission().waypoints);
        // An edit stores the shown mission in the project; undo removes it again.
        WaypointTableModel* model = editor.waypointModel();
        QVERIFY(model->setData(model->index(0, WaypointTableModel::Z), "51", Qt::EditRole));
        QVERIFY(doc.project().mission);
        QCOMPARE(doc.project().mission->mission.waypoints[0].q[2], 51.0);
        QVERIFY(editor.notice().isEmpty());
        doc.undoStack()->undo();
        QVERIFY(!doc.project().mission);
        QVERIFY(editor.notice().contains("no mission"));
    }
};

QTEST_MAIN(TestMissionEditor)
#include "test_mission_editor.moc"
