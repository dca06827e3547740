// mavrisk optimize through the binary: the JSON fields, --write-project read back and analysed,
// thread-count independence, and bad input named in one line with nothing written.
#include <QtTest>
#include <cmath>

#include "core/analysis/controllability.h"
#include "core/optimise/geometry_optimiser.h"
#include "core/project/project.h"
#include "tests/cli_runner.h"
#include "tests/sanitizers.h"
#include "tests/test_paths.h"

using namespace test_paths;
using namespace Qt::StringLiterals;

namespace {

using test_cli::Run;
Run cli(const QStringList& args) { return test_cli::runCli(QStringList{"optimize"} + args, {.timeout_ms = 120000}); }

QString project(const char* id) { return sourceTreeFile("/projects/") + id + ".json"; }

QByteArray readFile(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

}  // namespace

class TestOptimizeCli : public QObject {
    Q_OBJECT
private slots:
    void jsonAndProjectOfTheTiltedHexacopter() {
        QTemporaryDir dir;
        const QString json = dir.filePath("o.json"), written = dir.filePath("tilted.json");
        const Run r = cli({project("hexa-pnpnpn"), "--vary", "dihedral", "--bounds", "dihedral=-45:45", "--starts", "4",
                           "--json", json, "--write-project", written});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.outText().contains(u"optimum written to"_s));
        const QJsonObject j = QJsonDocument::fromJson(readFile(json)).object();
        QCOMPARE(j["format"].toString(), u"mavrisk-geometry-optimisation"_s);
        QCOMPARE(j["method"].toString(), u"LN_COBYLA"_s);
        QCOMPARE(j["settings"].toObject()["objective"].toString(), u"worst-single"_s);
        QCOMPARE(j["settings"].toObject()["wrench"].toString(), u"4d"_s);
        const QJsonObject variable = j["variables"].toArray()[0].toObject();
        QCOMPARE(variable["kind"].toString(), u"dihedral"_s);
        QCOMPARE(variable["rotors"].toArray().size(), 6);
        const double tilt = variable["value"].toDouble();
        QVERIFY(std::abs(tilt) > 33 && std::abs(tilt) < 35.5);
        const QJsonArray starts = j["starts"].toArray();
        QCOMPARE(starts.size(), 4);
        int evaluations = 0;
        for (const QJsonValue& s : starts) {
            const QJsonObject o = s.toObject();
            QCOMPARE(o["history"].toArray().size(), o["evaluations"].toInt());
            QCOMPARE(o["best_history"].toArray().size(), o["evaluations"].toInt());
            evaluations += o["evaluations"].toInt();
        }
        QCOMPARE(j["evaluations"].toInt(), evaluations);
        const QJsonObject optimum = j["optimum"].toObject(), start = j["start_layout"].toObject();
        QVERIFY(optimum["fault_tolerant"].toBool());
        QVERIFY(!start["fault_tolerant"].toBool());
        QVERIFY(optimum["worst_margin"].toDouble() > 0.0090);
        QCOMPARE(j["comparison"].toObject()["worst_margin_gain"].toDouble(),
                 optimum["worst_margin"].toDouble() - start["worst_margin"].toDouble());
        QCOMPARE(optimum["cases"].toArray().size(), 7);  // healthy and the six single faults
        QCOMPARE(optimum["rotors"].toArray()[0].toObject()["dihedral_deg"].toDouble(), tilt);
        // The written project is the optimum: every single fault controllable when analysed afresh.
        const mavrisk::Project p = mavrisk::loadProject(written.toStdString());
        const mavrisk::FaultTable t = mavrisk::analyzeFaultTable(p.airframe, mavrisk::enumerateFaultCases(6, 1),
                                                                 mavrisk::ControllabilitySettings{});
        QCOMPARE(t.summary[1].controllable, 6);
        QVERIFY(std::abs(mavrisk::optimise::rotorGeometries(p.airframe)[3].dihedral_deg - tilt) < 1e-9);
    }

    void threadCountDoesNotChangeTheOutput() {
        MAVRISK_RELEASE_RUN_ONLY("two runs of the command the other functions run, to compare their output");
        const QStringList args{project("octo-ppnnppnn"),
                               "--vary",
                               "cant,dihedral",
                               "--symmetry",
                               "alternating",
                               "--wrench",
                               "6d",
                               "--starts",
                               "4",
                               "--json",
                               "-"};
        const Run one = cli(args + QStringList{"--jobs", "1"});
        const Run two = cli(args + QStringList{"--jobs", "2"});
        QCOMPARE(one.exitCode, 0);
        QCOMPARE(two.exitCode, 0);
        QCOMPARE(one.out, two.out);
    }

    void badInputNamedAndNothingWritten() {
        QTemporaryDir dir;
        const QString json = dir.filePath("o.json");
        // A 7-rotor project from the layout search (no bundled one has 7 rotors).
        const QString seven = dir.filePath("seven.json");
        QCOMPARE(test_cli::runCli({"search", "--rotors", "7", "--spins", "PNPNPNN", "--write-project", seven}).exitCode,
                 0);
        struct Case {
            QStringList args;
            int exit;
            QString start;
        };
        const QList<Case> cases = {
            {{project("hexa-pnpnpn"), "--vary", "cant", "--bounds", "cant=20:-20"},
             1,
             u"--bounds cant: lower 20 is not below upper -20"_s},
            {{seven, "--vary", "cant", "--symmetry", "alternating"},
             1,
             u"--symmetry: alternating needs an even rotor count"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--prop-diameter", "0.3"},
             1,
             u"--prop-diameter: 0.3 m, but rotors 1 and 2 of the start layout are 0.211 m apart"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant,twist"}, 1, u"--vary: unknown variable 'twist'"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--symmetry", "diagonal"},
             1,
             u"--symmetry: unknown symmetry 'diagonal'"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--objective", "worst-order:9"}, 1, u"--objective:"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--full-actuation"}, 1, u"--full-actuation:"_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--objective", "min-power"}, 2, u""_s},
            {{project("hexa-pnpnpn")}, 2, u""_s},
            {{project("hexa-pnpnpn"), "--vary", "cant", "--twist"}, 2, u""_s},
        };
        for (const Case& c : cases) {
            const Run r = cli(c.args + QStringList{"--json", json});
            QCOMPARE(r.exitCode, c.exit);
            const QString err = r.errText().trimmed();
            QVERIFY2(!err.contains('\n'), qPrintable(err));
            QVERIFY2(err.contains(c.start), qPrintable(err));
            QVERIFY(!QFile::exists(json));
        }
    }
};

QTEST_GUILESS_MAIN(TestOptimizeCli)
#include "test_optimize_cli.moc"
