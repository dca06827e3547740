// Fault audit panel: the audit runs in the background, every number shown is the engine's, the selected case's
// reasons are shown, and an edit of the airframe or the fault order recomputes it.
#include <QLabel>
#include <QSignalSpy>
#include <QTableView>
#include <QTextBrowser>
#include <QtTest>
#include <cmath>

#include "core/analysis/fault_audit.h"
#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/fault_audit_panel.h"
#include "widgets/common/table_model.h"

using namespace mavrisk;
using namespace mavrisk::widgets;

namespace {

// The PNPNPN hexacopter with rotor 2 moved 5.6 mm: M14 is near-singular (roll and yaw rows 1.30 deg apart).
Project surveyedHexa() {
    Project p;
    p.airframe = makeSymmetricAirframe(findPreset("hexa-pnpnpn")->spec);
    p.airframe.rotors[1].position_m.y() += 0.0056024;
    p.name = p.airframe.name = "Surveyed hexacopter";
    return p;
}

QVariant shown(const TableModel* model, int row, int column, int role = Qt::DisplayRole) {
    return model->data(model->index(row, column), role);
}

}  // namespace

class TestFaultAuditPanel : public QObject {
    Q_OBJECT
private slots:
    void showsTheEnginesAudit() {
        studio::Document doc;
        doc.newProject(surveyedHexa());
        FaultAuditPanel panel(&doc);
        panel.resize(1400, 500);
        QTRY_VERIFY_WITH_TIMEOUT(panel.audit() && !panel.isRunning(), 20000);

        FaultAuditSettings settings;
        settings.maxOrder = doc.maxFaultOrder();
        const FaultAudit engine = auditFaults(doc.airframe(), settings);
        const TableModel* model = panel.model();
        QCOMPARE(model->rowCount(), int(engine.cases.size()));
        QCOMPARE(model->columnCount(), 15);
        for (int row = 0; row < model->rowCount(); ++row) {
            const FaultAuditCase& c = engine.cases[row];
            QCOMPARE(shown(model, row, 0).toString(), QString::fromStdString(c.fault.name()));
            QCOMPARE(shown(model, row, 1, Qt::UserRole).toDouble(), double(c.allocation.rotorsLeft));
            QCOMPARE(shown(model, row, 2, Qt::UserRole).toDouble(), double(c.allocation.rank));
            if (std::isfinite(c.allocation.conditionNumber))
                QCOMPARE(shown(model, row, 3, Qt::UserRole).toDouble(), c.allocation.conditionNumber);
            else
                QCOMPARE(shown(model, row, 3).toString(), QStringLiteral("inf"));
            QCOMPARE(shown(model, row, 4).toString(),
                     c.allocation.nearSingular ? QStringLiteral("yes") : QStringLiteral("no"));
            QCOMPARE(shown(model, row, 5, Qt::UserRole).toDouble(), c.allocation.gainGrowth);
            QCOMPARE(shown(model, row, 7, Qt::UserRole).toDouble(), c.allocation.closestRowAngle_deg);
            QCOMPARE(shown(model, row, 8).toString(), QString::fromLatin1(hoverClassName(c.hoverClass)));
            QCOMPARE(shown(model, row, 9, Qt::UserRole).toDouble(), c.margin);
            QCOMPARE(shown(model, row, 10, Qt::UserRole).toDouble(), 100 * c.hoverThrustRatio);
            if (c.yaw) QCOMPARE(shown(model, row, 11, Qt::UserRole).toDouble(), 100 * c.yaw->authorityFraction);
            QCOMPARE(shown(model, row, 12, Qt::ToolTipRole).toString(), QString::fromStdString(c.px4.reason));
            QCOMPARE(shown(model, row, 14).toString(),
                     c.ardupilot.thrustMarginOk ? QStringLiteral("ok") : QStringLiteral("short"));
        }
        // M14 as PX4's allocator fix describes it (roll and yaw rows 1.3 deg apart), as a person reads it.
        const int m14 = 9;  // healthy, M1..M6, M12, M13, M14
        QCOMPARE(shown(model, m14, 0).toString(), QStringLiteral("M14"));
        QCOMPARE(shown(model, m14, 3).toString(), QStringLiteral("153"));
        QCOMPARE(shown(model, m14, 4).toString(), QStringLiteral("yes"));
        QCOMPARE(shown(model, m14, 6).toString(), QStringLiteral("roll/yaw"));
        QCOMPARE(shown(model, m14, 7).toString(), QStringLiteral("1.30"));
        QVERIFY(panel.statusLabel()->text().contains(QStringLiteral("2 near-singular")));

        // Selecting a case shows its reasons.
        panel.table()->selectRow(1);
        QVERIFY(panel.reasons()->toPlainText().contains(
            QStringLiteral("stopping rotor 4 as well (M14) leaves a near-singular")));
        QVERIFY(panel.reasons()->toPlainText().contains(QString::fromStdString(engine.cases[1].ardupilot.reason)));
        testing::savePicture(panel.grab(), QStringLiteral("fault-audit-panel.png"));
    }

    void recomputesOnEditAndOrder() {
        studio::Document doc;
        doc.openFile(testing::projectPath("hexa-ppnnpn.json"));
        FaultAuditPanel panel(&doc);
        QTRY_VERIFY_WITH_TIMEOUT(panel.audit() && !panel.isRunning(), 20000);
        QCOMPARE(panel.model()->rowCount(), 1 + 6 + 15);

        QSignalSpy updated(&panel, &FaultAuditPanel::auditUpdated);
        doc.setMaxFaultOrder(1);
        QTRY_VERIFY_WITH_TIMEOUT(updated.count() >= 1 && !panel.isRunning(), 20000);
        QCOMPARE(panel.model()->rowCount(), 7);

        // Heavier by a kilogram: the hover thrust ratio shown follows the edited airframe.
        Airframe heavier = doc.airframe();
        heavier.mass_kg += 1;
        updated.clear();
        doc.editAirframe(heavier, QStringLiteral("mass"));
        QTRY_VERIFY_WITH_TIMEOUT(updated.count() >= 1 && !panel.isRunning(), 20000);
        FaultAuditSettings one;
        one.maxOrder = 1;
        const FaultAudit engine = auditFaults(heavier, one);
        QCOMPARE(shown(panel.model(), 1, 10, Qt::UserRole).toDouble(), 100 * engine.cases[1].hoverThrustRatio);
        QVERIFY(!engine.cases[1].ardupilot.thrustMarginOk);  // 2.54 kg on six rotors: 76 % after a loss
        QCOMPARE(shown(panel.model(), 1, 14).toString(), QStringLiteral("short"));
    }
};

QTEST_MAIN(TestFaultAuditPanel)
#include "test_fault_audit_panel.moc"
