// Multi-field dialogs are one undo command and refuse bad input with the engine's message;
// the symmetric-frame dialog builds the paper's frames; the About text names every library.
#include <QLabel>
#include <QLineEdit>
#include <QTest>

#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/airframe_dialogs.h"
#include "widgets/common/version_info.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

class TestDialogs : public QObject {
    Q_OBJECT
private slots:
    // Once, the dialog cut long project and airframe names; both fields show the whole name.
    void propertiesDialogShowsWholeNames() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        Project p = doc.project();
        p.name = "octocopter ppnnppnn, moderate Viviani mission, wind study";
        p.airframe.name = "octo-ppnnppnn (paper Fig. 3, arm 0.211 m, 1.8 kg)";
        QVERIFY(doc.editProject(p, "Long names").message().isEmpty());
        AirframePropertiesDialog dialog(&doc);
        dialog.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dialog));
        for (const char* name : {"name", "airframe"}) {
            QLineEdit* edit = dialog.field(QLatin1String(name));
            QVERIFY(edit);
            edit->setCursorPosition(0);
            const int needed = edit->fontMetrics().horizontalAdvance(edit->text());
            QVERIFY2(
                edit->width() >= needed + 8,
                qPrintable(QStringLiteral("%1: %2 px for %3 px of text").arg(name).arg(edit->width()).arg(needed)));
        }
    }

    void propertiesDialogIsOneCommand() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        const Project before = doc.project();
        AirframePropertiesDialog dialog(&doc);
        dialog.field("name")->setText("Heavy octo");
        dialog.field("mass")->setText("2.5");
        dialog.field("gravity")->setText("9.80665");
        dialog.field("izz")->setText("0.08");
        dialog.accept();
        QCOMPARE(dialog.result(), QDialog::Accepted);
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.project().name, std::string("Heavy octo"));
        QCOMPARE(doc.airframe().mass_kg, 2.5);
        QCOMPARE(doc.airframe().gravity_mps2, 9.80665);
        QCOMPARE(doc.airframe().inertia_kgm2.z(), 0.08);
        doc.undoStack()->undo();
        QVERIFY(doc.airframe() == before.airframe);
        QCOMPARE(doc.project().name, before.name);
    }

    void propertiesDialogEditsTheAerodynamicCoefficients() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        const Project before = doc.project();
        AirframePropertiesDialog dialog(&doc);
        // The fields show the project's coefficients.
        QCOMPARE(dialog.field("kdrag")->text(),
                 QString::number(before.airframe.aerodynamics.rotorDragCoefficient, 'g', 10));
        QCOMPARE(dialog.field("cdz")->text(),
                 QString::number(before.airframe.aerodynamics.bodyDragCoefficient.z(), 'g', 10));
        dialog.field("cdx")->setText("1.05");
        dialog.field("areay")->setText("0.062");
        dialog.field("kdrag")->setText("8.06e-5");
        dialog.field("kroll")->setText("1e-6");
        dialog.field("radius")->setText("0.127");
        dialog.accept();
        QCOMPARE(dialog.result(), QDialog::Accepted);
        QCOMPARE(doc.undoStack()->count(), 1);
        const AerodynamicCoefficients& c = doc.airframe().aerodynamics;
        QCOMPARE(c.bodyDragCoefficient.x(), 1.05);
        QCOMPARE(c.referenceArea_m2.y(), 0.062);
        QCOMPARE(c.rotorDragCoefficient, 8.06e-5);
        QCOMPARE(c.rollingMomentCoefficient, 1e-6);
        QCOMPARE(c.rotorRadius_m, 0.127);
        QCOMPARE(c.bodyDragCoefficient.y(), before.airframe.aerodynamics.bodyDragCoefficient.y());  // untouched
        doc.undoStack()->undo();
        QVERIFY(doc.airframe() == before.airframe);
        doc.undoStack()->redo();
        QCOMPARE(doc.airframe().aerodynamics.rotorRadius_m, 0.127);
    }

    void propertiesDialogRefusesBadInput_data() {
        QTest::addColumn<QString>("field");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("expected");
        QTest::newRow("negative mass") << "mass"
                                       << "-1"
                                       << "mass";
        QTest::newRow("zero gravity") << "gravity"
                                      << "0"
                                      << "gravity";
        QTest::newRow("not a number") << "ixx"
                                      << "heavy"
                                      << "not a number";
        QTest::newRow("negative body drag") << "cdy"
                                            << "-0.5"
                                            << "airframe.aerodynamics.body_drag_coefficient[1]";
        QTest::newRow("area beyond range") << "areaz"
                                           << "1000"
                                           << "airframe.aerodynamics.reference_area[2]";
        QTest::newRow("rotor drag not a number") << "kdrag"
                                                 << "lots"
                                                 << "aerodynamics.rotor_drag_coefficient";
    }
    void propertiesDialogRefusesBadInput() {
        QFETCH(QString, field);
        QFETCH(QString, text);
        QFETCH(QString, expected);
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        AirframePropertiesDialog dialog(&doc);
        dialog.show();
        dialog.field(field)->setText(text);
        dialog.accept();
        QVERIFY(dialog.isVisible());  // stays open
        QCOMPARE(doc.undoStack()->count(), 0);
        bool found = false;
        for (QLabel* l : dialog.findChildren<QLabel*>())
            found = found || (l->text().startsWith("Refused") && l->text().contains(expected));
        QVERIFY(found);
    }

    void symmetricFrameDialog() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        SymmetricFrameDialog dialog(doc.airframe());
        QCOMPARE(dialog.field("spins")->text(), QStringLiteral("PPNNPPNN"));
        QCOMPARE(dialog.field("count")->text(), QStringLiteral("8"));
        dialog.field("count")->setText("6");
        dialog.field("spins")->setText("ppnnpn");
        dialog.field("arm")->setText("0.25");
        const SymmetricFrameSpec spec = dialog.spec();
        QCOMPARE(spec.spins, std::string("PPNNPN"));
        QVERIFY(doc.applySymmetricFrame(spec).accepted());
        QCOMPARE(doc.airframe().rotorCount(), 6);
        QCOMPARE(doc.undoStack()->count(), 1);
        // Rotor 2 (k = 1) at 60 degrees from +y towards +x: (l sin a, l cos a).
        QVERIFY(std::abs(doc.airframe().rotors[1].position_m.x() - 0.25 * std::sin(M_PI / 3)) < 1e-12);
        QCOMPARE(doc.airframe().rotors[2].spin, Spin::CW);
        // A spin string of the wrong length is refused by the dialog.
        dialog.field("spins")->setText("PPN");
        dialog.show();
        dialog.accept();
        QVERIFY(dialog.isVisible());
    }

    void aboutNamesEveryLibrary() {
        const LibraryVersions v = libraryVersions();
        for (const QString& s : {v.qt, v.vtk, v.cgal, v.nlopt, v.eigen}) QVERIFY(!s.isEmpty() && s.at(0).isDigit());
        const QString html = aboutHtml();
        for (const char* name : {"Qt", "VTK", "CGAL", "NLopt", "Eigen"}) QVERIFY(html.contains(QLatin1String(name)));
    }
};

QTEST_MAIN(TestDialogs)
#include "test_dialogs.moc"
