// mavrisk audit through the real executable: the JSON holds the engine's numbers, the table flags the
// near-singular hexacopter, and bad input is one line, exit 1 or 2, nothing written.
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/analysis/fault_audit.h"
#include "core/project/project.h"
#include "tests/cli_runner.h"

using namespace mavrisk;
using namespace test_cli;

namespace {

// The PNPNPN hexacopter with rotor 2 moved 5.6 mm to the left: with rotors 1 and 4 stopped the roll and yaw
// rows are 1.30 deg apart.
Project surveyedHexa() {
    Project p;
    p.airframe = makeSymmetricAirframe(findPreset("hexa-pnpnpn")->spec);
    p.airframe.rotors[1].position_m.y() += 0.0056024;
    p.name = p.airframe.name = "Surveyed hexacopter";
    return p;
}

}  // namespace

class TestAuditCli : public QObject {
    Q_OBJECT
private:
    QTemporaryDir dir_;
    QString project_;

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        project_ = dir_.filePath("hexa.json");
        saveProject(surveyedHexa(), project_.toStdString());
    }

    void jsonIsTheEnginesAudit() {
        const Run r = runCli({"audit", project_, "--json", "-"});
        QCOMPARE(r.exitCode, 0);
        const nlohmann::json j = nlohmann::json::parse(r.out.toStdString());
        const FaultAudit audit = auditFaults(surveyedHexa().airframe);
        QCOMPARE(j["cases"].size(), audit.cases.size());
        QCOMPARE(j["settings"]["max_order"].get<int>(), 2);
        QCOMPARE(j["settings"]["condition_limit"].get<double>(), 20.0);
        for (std::size_t i = 0; i < audit.cases.size(); ++i) {
            const FaultAuditCase& c = audit.cases[i];
            const nlohmann::json& k = j["cases"][i];
            QCOMPARE(k["fault"].get<std::string>(), c.fault.name());
            QCOMPARE(k["allocation"]["rank"].get<int>(), c.allocation.rank);
            QCOMPARE(k["allocation"]["near_singular"].get<bool>(), c.allocation.nearSingular);
            if (std::isfinite(c.allocation.conditionNumber))
                QCOMPARE(k["allocation"]["condition_number"].get<double>(), c.allocation.conditionNumber);
            else
                QVERIFY(k["allocation"]["condition_number"].is_null());
            QCOMPARE(k["hover_thrust_ratio"].get<double>(), c.hoverThrustRatio);
            QCOMPARE(k["hover"]["margin"].get<double>(), c.margin);
            QCOMPARE(k["px4"]["reason"].get<std::string>(), c.px4.reason);
            QCOMPARE(k["ardupilot"]["thrust_margin_ok"].get<bool>(), c.ardupilot.thrustMarginOk);
        }
        const nlohmann::json& m14 = j["cases"][7 + 2];  // healthy, M1..M6, M12, M13, M14
        QCOMPARE(m14["fault"].get<std::string>(), std::string("M14"));
        QVERIFY(m14["allocation"]["near_singular"].get<bool>());
        QVERIFY(std::abs(m14["allocation"]["closest_rows"]["angle_deg"].get<double>() - 1.30) < 0.005);
        QCOMPARE(m14["allocation"]["closest_rows"]["rows"], nlohmann::json({"roll", "yaw"}));
        // M36 as well: on the drawing it is rank 3 too, and rotor 2 is among the four left.
        QCOMPARE(j["summary"]["near_singular"], nlohmann::json({"M14", "M36"}));
        QCOMPARE(j["cases"][1]["px4"]["opposite_rotor"].get<int>(), 4);
        QCOMPARE(j["cases"][1]["px4"]["stop_opposite"].get<bool>(), false);
    }

    void tableFlagsTheNearSingularCase() {
        const Run r = runCli({"audit", project_, "--max-order", "2"});
        QCOMPARE(r.exitCode, 0);
        const QStringList lines = r.outText().split('\n');
        QString m14;
        for (const QString& l : lines)
            if (l.startsWith("M14 ")) m14 = l;
        QVERIFY2(m14.contains("153!"), qPrintable(m14));
        QVERIFY2(m14.contains("roll/yaw 1.30"), qPrintable(m14));
        QVERIFY(r.outText().contains("  PX4: CA_FAILURE_MODE 1 removes only the first failed motor"));
        QVERIFY(r.outText().contains("stopping rotor 4 as well (M14) leaves a near-singular allocation"));
    }

    void refusesBadInput() {
        const QString out = dir_.filePath("out.json");
        struct Bad {
            QStringList args;
            int code;
            QString message;
        };
        const QList<Bad> cases = {
            {{"audit", project_, "--max-order", "7", "--json", out},
             1,
             "mavrisk audit: --max-order: 7 exceeds the rotor count 6 of "},
            {{"audit", project_, "--max-order", "two", "--json", out},
             2,
             "mavrisk audit: --max-order needs a whole number >= 0, got 'two'"},
            {{"audit", project_, "--condition-limit", "0.5", "--json", out},
             1,
             "mavrisk audit: --condition-limit: must be at least 1"},
            {{"audit", project_, "--hover-thrust-limit", "1.5", "--json", out},
             1,
             "mavrisk audit: --hover-thrust-limit: must be at most 1"},
            {{"audit", project_, "--json", project_}, 1, "mavrisk audit: --json: "},
            {{"audit", dir_.filePath("missing.json"), "--json", out}, 1, "missing.json"},
        };
        for (const Bad& b : cases) {
            const Run r = runCli(b.args);
            QCOMPARE(r.exitCode, b.code);
            QVERIFY2(r.errText().startsWith(b.message) || (b.code == 1 && r.errText().contains(b.message)),
                     qPrintable(r.errText()));
            QCOMPARE(r.errText().count('\n'), 1);
            QVERIFY(r.out.isEmpty());
            QVERIFY(!QFile::exists(out));
        }
        // The project given as --json was not touched.
        QVERIFY(loadProject(project_.toStdString()).airframe == surveyedHexa().airframe);
    }
};

QTEST_GUILESS_MAIN(TestAuditCli)
#include "test_audit_cli.moc"
