// Rotor layout editor and rotor table driven through QTest mouse events: a drag moves the rotor
// in the Document as one undo step and the fault table follows exactly as the engine says;
// double-click flips a spin; table edits are commands; bad values are refused.
#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>

#include "core/analysis/controllability.h"
#include "core/analysis/faults.h"
#include "core/project/project.h"
#include "studio/document.h"
#include "tests/test_paths.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/rotor_editor.h"
#include "widgets/airframe/rotor_layout_view.h"
#include "widgets/airframe/rotor_table_model.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {
void sendMouse(QWidget* w, QEvent::Type type, QPoint pos, Qt::MouseButton button, Qt::MouseButtons buttons) {
    QMouseEvent e(type, QPointF(pos), QPointF(w->mapToGlobal(pos)), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &e);
}

void checkTableMatchesEngine(const studio::Document& doc) {
    const FaultTable expected = analyzeFaultTable(doc.airframe(), enumerateFaultCases(doc.airframe().rotorCount(), 2));
    const FaultTable& shown = doc.faultTable()->table;
    QCOMPARE(shown.cases.size(), expected.cases.size());
    for (std::size_t i = 0; i < expected.cases.size(); ++i) {
        QCOMPARE(shown.cases[i].hoverClass, expected.cases[i].hoverClass);
        QCOMPARE(shown.cases[i].margin, expected.cases[i].margin);
    }
}
}  // namespace

class TestRotorEditor : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void dragMovesRotorAsOneUndoStep() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorEditor editor(&doc);
        editor.resize(900, 600);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        QVERIFY(waitForAnalysis(doc));
        const FaultTable before = doc.faultTable()->table;
        RotorLayoutView* view = editor.layoutView();
        QWidget* vp = view->viewport();
        const QPoint start = view->viewPositionOfRotor(2);  // M3 on +x (screen up)
        QCOMPARE(view->rotorAt(start), 2);
        sendMouse(vp, QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
        QPoint p = start;
        for (int k = 1; k <= 6; ++k) {
            p = start + QPoint(-6 * k, 4 * k);  // towards +y (left) and -x (down)
            sendMouse(vp, QEvent::MouseMove, p, Qt::NoButton, Qt::LeftButton);
        }
        // (the view refits after the release, so map the pointer while it is still down)
        const Eigen::Vector2d expected = RotorLayoutView::bodyFromScene(view->mapToScene(p));
        sendMouse(vp, QEvent::MouseButtonRelease, p, Qt::LeftButton, Qt::NoButton);
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.airframe().rotors[2].position_m.x(), expected.x());
        QCOMPARE(doc.airframe().rotors[2].position_m.y(), expected.y());
        QVERIFY(doc.airframe().rotors[2].position_m.y() > 0.0);  // moved to the left = +y
        QVERIFY(doc.isModified());
        QVERIFY(waitForAnalysis(doc));
        checkTableMatchesEngine(doc);
        // Undo restores the table too.
        doc.undoStack()->undo();
        QVERIFY(waitForAnalysis(doc));
        for (std::size_t i = 0; i < before.cases.size(); ++i)
            QCOMPARE(doc.faultTable()->table.cases[i].margin, before.cases[i].margin);
    }

    void snappingRoundsRadiusAndAngle() {
        studio::Document doc;
        doc.openFile(projectPath("quad-pnpn.json"));
        RotorEditor editor(&doc);
        editor.resize(700, 600);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        RotorLayoutView* view = editor.layoutView();
        view->setSnapping(true);
        const QPoint start = view->viewPositionOfRotor(0);
        sendMouse(view->viewport(), QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
        const QPoint end = start + QPoint(-23, 17);
        sendMouse(view->viewport(), QEvent::MouseMove, end, Qt::NoButton, Qt::LeftButton);
        sendMouse(view->viewport(), QEvent::MouseButtonRelease, end, Qt::LeftButton, Qt::NoButton);
        const Eigen::Vector3d p = doc.airframe().rotors[0].position_m;
        const double radius = p.head<2>().norm(), angleDeg = std::atan2(p.x(), p.y()) * 180 / M_PI;
        QVERIFY(std::abs(radius / 0.01 - std::round(radius / 0.01)) < 1e-9);
        QVERIFY(std::abs(angleDeg / 15 - std::round(angleDeg / 15)) < 1e-9);
    }

    void doubleClickFlipsSpinAndTableFollows() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorEditor editor(&doc);
        editor.resize(900, 600);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        RotorLayoutView* view = editor.layoutView();
        const Spin before = doc.airframe().rotors[0].spin;
        QTest::mouseDClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, view->viewPositionOfRotor(0));
        QVERIFY(doc.airframe().rotors[0].spin != before);
        QCOMPARE(editor.model()->index(0, RotorTableModel::SpinColumn).data().toString(),
                 QString::fromLatin1(spinName(doc.airframe().rotors[0].spin)));
        QVERIFY(waitForAnalysis(doc));
        checkTableMatchesEngine(doc);
        doc.undoStack()->undo();
        QCOMPARE(doc.airframe().rotors[0].spin, before);
    }

    void clickSelectsRotorInTable() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorEditor editor(&doc);
        editor.resize(900, 600);
        editor.show();
        QVERIFY(QTest::qWaitForWindowExposed(&editor));
        QTest::mouseClick(editor.layoutView()->viewport(), Qt::LeftButton, Qt::NoModifier,
                          editor.layoutView()->viewPositionOfRotor(5));
        QCOMPARE(editor.layoutView()->selectedRotor(), 5);
        const QModelIndexList rows = editor.table()->selectionModel()->selectedRows();
        QCOMPARE(rows.size(), 1);
        QCOMPARE(rows.front().row(), 5);
        QCOMPARE(doc.undoStack()->count(), 0);  // a click is not an edit
        editor.table()->selectRow(2);
        QCOMPARE(editor.layoutView()->selectedRotor(), 2);
    }

    void tableEditsAreCommandsAndBadValuesRefused() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorTableModel model(&doc);
        QSignalSpy rejected(&doc, &studio::Document::editRejected);
        QVERIFY(!model.setData(model.index(2, RotorTableModel::B), "0", Qt::EditRole));
        QVERIFY(!model.setData(model.index(2, RotorTableModel::OmegaMax), "fast", Qt::EditRole));
        QVERIFY(!model.setData(model.index(2, RotorTableModel::SpinColumn), "sideways", Qt::EditRole));
        QVERIFY(!model.setData(model.index(2, RotorTableModel::Capacity), "150", Qt::EditRole));
        QCOMPARE(rejected.count(), 4);
        // Each refusal names its field by the engine's path: b = 0 by the document's validation,
        // the rest by the table's own check of the text.
        const char* const fields[] = {"airframe.rotors[2].thrust_coefficient", "airframe.rotors[2].omega_max",
                                      "airframe.rotors[2].spin", "airframe.rotors[2].capacity"};
        for (int k = 0; k < 4; ++k) {
            const studio::EditError e = rejected.at(k).at(0).value<studio::EditError>();
            QCOMPARE(QString::fromStdString(e.field), QString::fromLatin1(fields[k]));
            QVERIFY2(e.message.startsWith(QStringLiteral("M3 ")), qPrintable(e.message));
        }
        QCOMPARE(rejected.at(0).at(0).value<studio::EditError>().fieldName, QStringLiteral("M3 thrust coefficient"));
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(model.setData(model.index(2, RotorTableModel::B), "9e-6", Qt::EditRole));
        QVERIFY(model.setData(model.index(2, RotorTableModel::SpinColumn), "p", Qt::EditRole));
        QVERIFY(model.setData(model.index(2, RotorTableModel::Capacity), "50", Qt::EditRole));
        QVERIFY(model.setData(model.index(2, RotorTableModel::X), "0.25", Qt::EditRole));
        QCOMPARE(doc.undoStack()->count(), 4);
        QCOMPARE(doc.airframe().rotors[2].thrustCoefficient, 9e-6);
        QCOMPARE(doc.airframe().rotors[2].spin, Spin::CCW);
        QCOMPARE(doc.airframe().rotors[2].capacity, 0.5);
        QCOMPARE(doc.airframe().rotors[2].position_m.x(), 0.25);
        QCOMPARE(model.index(2, RotorTableModel::X).data().toString(), QStringLiteral("0.2500"));
    }

    // Once, a rotor on the y axis showed x = "-0.0000" (the cosine's rounding, -1.8e-17).
    void positionsNearZeroShowAsZero() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorTableModel model(&doc);
        QVERIFY(model.setData(model.index(2, RotorTableModel::X), "-1.8e-17", Qt::EditRole));
        QVERIFY(model.setData(model.index(2, RotorTableModel::Y), "-0.00004", Qt::EditRole));
        QCOMPARE(doc.airframe().rotors[2].position_m.x(), -1.8e-17);
        QCOMPARE(model.index(2, RotorTableModel::X).data().toString(), QStringLiteral("0.0000"));
        QCOMPARE(model.index(2, RotorTableModel::Y).data().toString(), QStringLiteral("0.0000"));
        QVERIFY(model.setData(model.index(2, RotorTableModel::Y), "-0.00006", Qt::EditRole));
        QCOMPARE(model.index(2, RotorTableModel::Y).data().toString(), QStringLiteral("-0.0001"));
    }

    void failedRotorsOfCurrentFaultShown() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        RotorTableModel model(&doc);
        doc.setCurrentFault(parseFaultSpec("3,7", 8));
        QVERIFY(model.index(2, RotorTableModel::Capacity).data().toString().contains("fault"));
        QVERIFY(model.index(6, RotorTableModel::Name).data(Qt::FontRole).value<QFont>().strikeOut());
        QVERIFY(!model.index(0, RotorTableModel::Name).data(Qt::FontRole).value<QFont>().strikeOut());
    }

    // Once, the fault caption ("Fault case M6: crossed rotors failed") ran across M3. At the sizes the
    // window gives the view (1280 x 800 and 1600 x 1000, and a square), the texts at the top lie in
    // the view, clear of every rotor's disc and text, for every bundled project and single fault.
    void headerTextsClearOfTheRotors() {
        const QStringList files = QDir(sourceTreeFile("/projects")).entryList({"*.json"});
        for (const QSize size : {QSize(392, 330), QSize(452, 403), QSize(520, 520)})
            for (const QString& file : files) {
                studio::Document doc;
                doc.openFile(sourceTreeFile("/projects/") + file);
                RotorLayoutView view(&doc);
                view.resize(size);
                view.show();
                QVERIFY(QTest::qWaitForWindowExposed(&view));
                const int n = doc.airframe().rotorCount();
                for (int failed = 1; failed <= n; ++failed) {
                    doc.setCurrentFault(parseFaultSpec(std::to_string(failed), n));
                    const QString where =
                        QStringLiteral("%1 %2x%3, M%4").arg(file).arg(size.width()).arg(size.height()).arg(failed);
                    const auto header = view.headerLines();
                    QVERIFY2(header.size() >= 2 && header.back().text.startsWith("Fault case"), qPrintable(where));
                    if (failed == 6 && size.width() == 392)
                        QVERIFY(
                            savePicture(view.grab(), QFileInfo(file).baseName() + QStringLiteral("-M6-caption.png")));
                    for (const auto& line : header) {
                        QVERIFY2(view.viewport()->rect().contains(line.box), qPrintable(where + ": " + line.text));
                        for (const QRectF& disc : view.rotorDiscs())
                            QVERIFY2(!view.mapFromScene(disc).boundingRect().intersects(line.box),
                                     qPrintable(where + ": '" + line.text + "' on a rotor"));
                        for (const auto& label : view.paintedLabels())
                            QVERIFY2(!view.mapFromScene(label.rect).boundingRect().intersects(line.box),
                                     qPrintable(where + ": '" + line.text + "' on '" + label.text + "'"));
                    }
                }
            }
    }

    // The body axes' labels ("x forward", "y left") never cover a rotor's number or its tag ("N", "P",
    // "failed"), a rotor's disc or an arm, and stay in view: every bundled project, healthy and with
    // each rotor failed in turn (the hexacopter's "x forward" sat on the front rotor's "failed", then
    // across M3's arm).
    // A coaxial stack (same x, y, lower z) shows both discs: the lower rotor as a ring around the
    // upper one, each with its number and spin, both hit by a click where they are drawn.
    void coaxialRotorsShowBothDiscs() {
        Project p = loadProject(sourceTreePath("/projects/quad-pnpn.json"));
        for (int i = 0; i < 4; ++i) {
            Rotor lower = p.airframe.rotors[i];
            lower.position_m.z() = -0.06;
            lower.spin = lower.spin == Spin::CW ? Spin::CCW : Spin::CW;
            lower.coaxialEfficiency = 0.8;
            p.airframe.rotors.push_back(lower);
        }
        QTemporaryDir dir;
        const QString file = dir.filePath("coaxial.json");
        QFile out(file);
        QVERIFY(out.open(QIODevice::WriteOnly));
        out.write(QByteArray::fromStdString(projectToJsonText(p)));
        out.close();
        studio::Document doc;
        doc.openFile(file);
        QCOMPARE(doc.airframe().rotorCount(), 8);
        RotorLayoutView view(&doc);
        view.resize(520, 520);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(savePicture(view.grab(), QStringLiteral("coaxial-quad-layout.png")));
        const std::vector<QRectF> discs = view.rotorDiscs();
        for (int i = 0; i < 4; ++i) {
            QCOMPARE(discs[i + 4].center(), discs[i].center());
            QVERIFY(discs[i + 4].width() > 1.3 * discs[i].width());  // the ring shows around the upper disc
            const QPoint centre = view.viewPositionOfRotor(i);
            QCOMPARE(view.rotorAt(centre), i);  // the upper rotor at the centre
            const QPointF ringPoint(discs[i].center().x(), (discs[i].top() + discs[i + 4].top()) / 2);
            QCOMPARE(view.rotorAt(view.mapFromScene(ringPoint)), i + 4);  // the lower one on its ring
        }
        const auto labels = view.paintedLabels();
        QCOMPARE(static_cast<int>(labels.size()), 2 * 8 + 2);
        for (std::size_t i = 0; i < labels.size(); ++i)
            for (std::size_t j = i + 1; j < labels.size(); ++j)
                QVERIFY2(!labels[i].rect.intersects(labels[j].rect),
                         qPrintable(QStringLiteral("'%1' overlaps '%2'").arg(labels[i].text, labels[j].text)));
    }

    void axisLabelsClearOfRotorLabels() {
        const QStringList files = QDir(sourceTreeFile("/projects")).entryList({"*.json"});
        QVERIFY(files.size() >= 7);
        for (const QString& file : files) {
            studio::Document doc;
            doc.openFile(sourceTreeFile("/projects/") + file);
            RotorLayoutView view(&doc);
            view.resize(520, 520);
            view.show();
            QVERIFY(QTest::qWaitForWindowExposed(&view));
            const int n = doc.airframe().rotorCount();
            for (int failed = 0; failed <= n; ++failed) {  // 0: healthy, else rotor `failed` (1-based)
                doc.setCurrentFault(failed == 0 ? FaultCase{} : parseFaultSpec(std::to_string(failed), n));
                const QString where = QStringLiteral("%1, fault %2").arg(file).arg(failed);
                const auto labels = view.paintedLabels();
                QCOMPARE(static_cast<int>(labels.size()), 2 * n + 2);
                if (failed == 1)
                    QVERIFY(savePicture(view.grab(), QFileInfo(file).baseName() + QStringLiteral("-M1-layout.png")));
                int axisLabels = 0;
                for (std::size_t i = 0; i < labels.size(); ++i) {
                    QVERIFY2(labels[i].rect.width() > 0 && labels[i].rect.height() > 0, qPrintable(where));
                    if (failed > 0 && labels[i].rotor == failed - 1 &&
                        labels[i].text != QStringLiteral("M%1").arg(failed))
                        QCOMPARE(labels[i].text, QStringLiteral("failed"));
                    for (std::size_t j = i + 1; j < labels.size(); ++j)
                        QVERIFY2(
                            !labels[i].rect.intersects(labels[j].rect),
                            qPrintable(
                                QStringLiteral("%1: '%2' overlaps '%3'").arg(where, labels[i].text, labels[j].text)));
                    if (labels[i].rotor >= 0) continue;
                    ++axisLabels;
                    for (const QRectF& disc : view.rotorDiscs())
                        QVERIFY2(!labels[i].rect.intersects(disc),
                                 qPrintable(QStringLiteral("%1: '%2' on a rotor").arg(where, labels[i].text)));
                    for (const QLineF& arm : view.arms())  // points every 0.25 px along its centre line
                        for (int k = 0, steps = int(arm.length() * 4) + 1; k <= steps; ++k)
                            QVERIFY2(!labels[i].rect.contains(arm.pointAt(double(k) / steps)),
                                     qPrintable(QStringLiteral("%1: '%2' on an arm").arg(where, labels[i].text)));
                    const QRect shown = view.mapFromScene(labels[i].rect).boundingRect();
                    QVERIFY2(view.viewport()->rect().contains(shown),
                             qPrintable(QStringLiteral("%1: '%2' out of view").arg(where, labels[i].text)));
                }
                QCOMPARE(axisLabels, 2);
            }
        }
    }
};

QTEST_MAIN(TestRotorEditor)
#include "test_rotor_editor.moc"
