// Geometry optimiser panel: an optimisation run in the background with progress, its variables and
// exact analysis equal to the engine's, the preview, Apply as one undoable command, undo restoring
// the airframe, a stale result refused, cancel and bad settings.
#include <QProgressBar>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>

#include "core/optimise/geometry_optimiser.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/geometry_optimiser_panel.h"

using namespace mavrisk;
using namespace mavrisk::widgets;

class TestGeometryOptimiserPanel : public QObject {
    Q_OBJECT
private slots:
    void runShowsTheEnginesOptimumAndApplyIsOneUndoableStep() {
        studio::Document doc;
        doc.openFile(testing::projectPath("hexa-pnpnpn.json"));
        const Airframe before = doc.airframe();
        GeometryOptimiserPanel panel(&doc);
        panel.resize(1300, 440);
        panel.setVaried({optimise::VariableKind::Dihedral});
        panel.setSymmetry(optimise::Symmetry::Alike);
        panel.setStarts(3, 5);
        QSignalSpy finished(&panel, &GeometryOptimiserPanel::optimisationFinished);
        QSignalSpy busy(panel.job(), &studio::JobSignals::busyChanged);
        QVERIFY(panel.run());
        QVERIFY(panel.isRunning());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(!panel.isRunning());
        QVERIFY(busy.count() >= 2);
        QCOMPARE(panel.progressBar()->value(), 1000);

        // The engine's own result for the same settings, computed here on one thread.
        QString problem;
        std::optional<optimise::OptimiseSettings> s = panel.settings(&problem);
        QVERIFY2(s, qPrintable(problem));
        QCOMPARE(s->starts, 3);
        QCOMPARE(s->seed, std::uint64_t(5));
        s->threads = 1;
        const optimise::OptimiseResult direct = optimise::runGeometryOptimisation(before, *s);
        const optimise::OptimiseResult& shown = *panel.result();
        QVERIFY(shown.values == direct.values);
        QCOMPARE(shown.evaluations, direct.evaluations);
        QCOMPARE(panel.table()->rowCount(), 1);
        QCOMPARE(panel.table()->item(0, GeometryOptimiserPanel::Optimum)->data(Qt::UserRole).toDouble(),
                 direct.values[0]);
        QVERIFY(direct.optimum.faultTolerant);  // every single fault controllable at the default 30 deg bound
        QVERIFY(panel.summary().contains(QStringLiteral("Optimum: worst margin 0.00")));
        QVERIFY(panel.summary().contains(QStringLiteral("fault tolerant")));
        QVERIFY(panel.message().contains(QStringLiteral("LN_COBYLA, 3 starts")));
        QVERIFY(panel.preview()->candidate().has_value());
        QVERIFY(*panel.preview()->candidate() == direct.optimum.airframe);
        QVERIFY(panel.previewAirframe() && *panel.previewAirframe() == direct.optimum.airframe);
        QVERIFY(testing::savePicture(panel.grab(), QStringLiteral("geometry_optimiser_panel.png")));

        // Apply: one command, the optimum's airframe; undo restores the project's.
        const int commands = doc.undoStack()->count();
        QSignalSpy applied(&panel, &GeometryOptimiserPanel::geometryApplied);
        QCOMPARE(panel.apply(), QString());
        QCOMPARE(applied.count(), 1);
        QCOMPARE(doc.undoStack()->count(), commands + 1);
        QVERIFY(doc.airframe() == direct.optimum.airframe);
        QVERIFY(!panel.previewAirframe());  // applied: nothing left to compare
        doc.undoStack()->undo();
        QVERIFY(doc.airframe() == before);
        QVERIFY(panel.previewAirframe());

        // A result of another airframe is not applied.
        doc.flipSpin(0);
        QVERIFY(panel.apply().contains(QStringLiteral("changed since the run")));
        QCOMPARE(doc.undoStack()->count(), commands + 1);  // the flip only
    }

    void cancelKeepsThePreviousResult() {
        studio::Document doc;
        doc.openFile(testing::projectPath("octo-pnpnpnpn.json"));
        GeometryOptimiserPanel panel(&doc);
        panel.setVaried({optimise::VariableKind::Cant, optimise::VariableKind::Dihedral});
        panel.setSymmetry(optimise::Symmetry::None);
        panel.setWrenchModel(WrenchModel::Full6D, true);
        panel.setStarts(64);
        QSignalSpy busy(panel.job(), &studio::JobSignals::busyChanged);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(panel.progressBar()->value() > 0, 30000);
        panel.cancel();
        QVERIFY(panel.message().contains(QStringLiteral("cancelled")));
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 30000);
        QVERIFY(!panel.result());
        QVERIFY(panel.apply().contains(QStringLiteral("Run the optimiser first")));
    }

    void badSettingsAreNamed() {
        studio::Document doc;
        doc.openFile(testing::projectPath("hexa-pnpnpn.json"));
        GeometryOptimiserPanel panel(&doc);
        panel.setVaried({});
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith(QStringLiteral("vary:")));
        panel.setVaried({optimise::VariableKind::Cant});
        panel.setPropDiameter(QStringLiteral("0.3"));
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith(QStringLiteral("prop_diameter: 0.3 m")));
        panel.setPropDiameter(QStringLiteral("wide"));
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith(QStringLiteral("Prop diameter: 'wide'")));
        panel.setPropDiameter(QString());
        panel.setWrenchModel(WrenchModel::Planar4D, true);
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith(QStringLiteral("full_actuation:")));
        QVERIFY(!panel.isRunning());
    }
};

QTEST_MAIN(TestGeometryOptimiserPanel)
#include "test_geometry_optimiser_panel.moc"
