// mavrisk export / import through the binary: files written, read back, refused, exit codes.
#include <QtTest>

#include "core/analysis/actuation.h"
#include "core/project/project.h"
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace Qt::StringLiterals;

namespace {

using test_cli::Run;
Run cli(const QStringList& args) { return test_cli::runCli(args, {.timeout_ms = 60000}); }

QString project(const char* id) { return sourceTreeFile("/projects/") + id + ".json"; }
QString px4Data(const char* name) { return sourceTreeFile("/tests/core/data/px4/") + name; }

void writeFile(const QString& path, const QByteArray& text) {
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(text);
}

QByteArray readFile(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

double matrixDifference(const QString& a, const QString& b) {
    const mavrisk::ActuationMatrix A = mavrisk::actuationMatrix(mavrisk::loadProject(a.toStdString()).airframe);
    const mavrisk::ActuationMatrix B = mavrisk::actuationMatrix(mavrisk::loadProject(b.toStdString()).airframe);
    return (A - B).cwiseAbs().maxCoeff() / A.cwiseAbs().maxCoeff();
}

}  // namespace

class TestCliExchange : public QObject {
    Q_OBJECT
private slots:
    void px4ExportImportRoundTrip_data() {
        QTest::addColumn<QString>("format");
        QTest::newRow("qgc") << "px4";
        QTest::newRow("script") << "px4-script";
    }
    void px4ExportImportRoundTrip() {
        QFETCH(QString, format);
        QTemporaryDir dir;
        const QString params = dir.filePath("octo.params"), back = dir.filePath("octo.json");
        Run r = cli({"export", format, project("octo-ppnnppnn"), "-o", params});
        QCOMPARE(r.exitCode, 0);
        const QByteArray text = readFile(params);
        QVERIFY(
            text.contains(format == "px4" ? "1\t1\tCA_ROTOR_COUNT\t8\t6\n" : "param set-default CA_ROTOR_COUNT 8\n"));
        r = cli({"import", "px4", params, "-o", back, "--omega-max", "874", "--mass", "1.8", "--inertia",
                 "0.0429,0.0429,0.0748"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.err.isEmpty(), r.err.constData());  // nothing defaulted: no notes
        QVERIFY(matrixDifference(project("octo-ppnnppnn"), back) <= 1e-12);
        const mavrisk::Project p = mavrisk::loadProject(back.toStdString());
        QCOMPARE(p.airframe.name, std::string("octo"));
        QCOMPARE(p.airframe.mass_kg, 1.8);
    }

    void px4ImportOfPx4sOwnAirframeNotesTheDefaults() {
        const Run r = cli({"import", "px4", px4Data("hexa_x.sh"), "-o", "-"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject j = QJsonDocument::fromJson(r.out).object();
        const QJsonArray rotors = j["airframe"].toObject()["rotors"].toArray();
        QCOMPARE(rotors.size(), 6);
        QCOMPARE(rotors[0].toObject()["spin"].toString(), u"CW"_s);
        QCOMPARE(rotors[0].toObject()["position"].toArray()[1].toDouble(), -0.5);  // FRD y 0.5 (right) -> y left -0.5
        QCOMPARE(rotors[0].toObject()["omega_max"].toDouble(), 874.0);
        QCOMPARE(j["airframe"].toObject()["mass"].toDouble(), 1.8);
        QVERIFY(r.err.contains("mavrisk import: note: omega_max not given: 874 rad/s"));
        QVERIFY(r.err.contains("took PX4's defaults"));
    }

    void badPx4FileIsOneLineAndWritesNothing() {
        QTemporaryDir dir;
        const QString bad = dir.filePath("bad.sh"), out = dir.filePath("out.json");
        writeFile(bad,
                  "param set CA_ROTOR_COUNT 2\nparam set CA_ROTOR0_PX 0.2\nparam set CA_ROTOR1_PX -0.2\n"
                  "param set CA_ROTOR2_PX 0.1\n");
        const Run r = cli({"import", "px4", bad, "-o", out});
        QCOMPARE(r.exitCode, 1);
        QCOMPARE(QString::fromUtf8(r.err),
                 "mavrisk import: " + bad + ":4: CA_ROTOR2_PX: names rotor 2 but CA_ROTOR_COUNT is 2 (rotors 0..1)\n");
        QVERIFY(!QFile::exists(out));
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1);  // no temporary file left
    }

    void ardupilotExportImportRoundTrip() {
        QTemporaryDir dir;
        const QString lua = dir.filePath("hexa.lua"), back = dir.filePath("hexa.json");
        Run r = cli({"export", "ardupilot", project("hexa-ppnnpn"), "-o", lua});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(readFile(lua).contains("\nMotorsMatrix:add_motor_raw(1, 0.25, 0.5, 0.5, 2)\n"));
        r = cli({"import", "ardupilot", lua, "-o", back, "--arm-length", "0.211", "--thrust-coefficient", "8.5485e-6",
                 "--drag-coefficient", "1.3678e-7", "--omega-max", "874", "--mass", "1.54", "--inertia",
                 "0.0168,0.0168,0.0308"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.err.startsWith("mavrisk import: note: rotor positions rebuilt on the circle of radius 0.211 m") &&
                     r.err.count('\n') == 1,
                 r.err.constData());  // nothing defaulted
        QVERIFY(matrixDifference(project("hexa-ppnnpn"), back) <= 1e-12);
        QCOMPARE(mavrisk::loadProject(back.toStdString()).airframe.name, std::string("Hexacopter PPNNPN"));
    }

    void badArdupilotScriptIsOneLineAndWritesNothing() {
        QTemporaryDir dir;
        const QString bad = dir.filePath("bad.lua"), out = dir.filePath("out.json");
        writeFile(bad, "MotorsMatrix:add_motor_raw(0, -1, 0, 1, 2)\nMotorsMatrix:add_motor(1, 90, 1, 4)\n");
        const Run r = cli({"import", "ardupilot", bad, "-o", out});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.startsWith(("mavrisk import: " + bad + ":2: MotorsMatrix:add_motor: unknown call").toUtf8()));
        QCOMPARE(r.err.count('\n'), 1);
        QVERIFY(!QFile::exists(out));
        QCOMPARE(cli({"import", "px4", px4Data("quad_x.sh"), "-o", out, "--arm-length", "1"}).exitCode, 2);
    }

    void exportNamesWhatARoundTripLoses() {
        QTemporaryDir dir;
        const QString vtol = dir.filePath("vtol.json");
        mavrisk::Project p = mavrisk::loadProject(project("quad-pnpn").toStdString());
        mavrisk::Rotor pusher = p.airframe.rotors[0];
        pusher.position_m = {-0.3, 0, 0.05};
        pusher.axis = {1, 0, 0};
        pusher.dragCoefficient = 0;
        p.airframe.rotors.push_back(pusher);
        writeFile(vtol, QByteArray::fromStdString(mavrisk::projectToJsonText(p)));
        const Run r = cli({"export", "ardupilot", vtol, "-o", dir.filePath("vtol.lua")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(
            r.err.startsWith("mavrisk export: note: M5 is left out of the motor matrix: its thrust axis (1, 0, 0)"),
            r.err.constData());
        QVERIFY(r.err.contains("mavrisk export: note: not restored by a re-import: the rotor inertia"));
        QCOMPARE(cli({"import", "ardupilot", dir.filePath("vtol.lua"), "-o", dir.filePath("back.json")}).exitCode, 0);
    }

    void coaxialArduPilotFrameImportsAndAnalyses() {
        QTemporaryDir dir;
        const QString out = dir.filePath("octaquad.json");
        Run r = cli({"import", "ardupilot", sourceTreeFile("/tests/core/data/ardupilot/octaquad_x.lua"), "-o", out,
                     "--coaxial-spacing", "0.12"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(
            r.err.contains("stacked 0.12 m apart, the lower-numbered motor on top: M1 above M6, M2 above M5, M3 "
                           "above M8, M4 above M7"));
        const mavrisk::Project p = mavrisk::loadProject(out.toStdString());
        QCOMPARE(p.airframe.rotors[0].position_m.z(), 0.06);
        QCOMPARE(p.airframe.rotors[5].position_m.z(), -0.06);
        r = cli({"analyze", out});
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(cli({"import", "px4", px4Data("octo_cox.sh"), "-o", "-", "--coaxial-spacing", "0.1"}).exitCode, 2);
    }

    // Gazebo (gz-sim) by default, Gazebo Classic byte for byte as before with --gazebo classic.
    void sdfExport() {
        QTemporaryDir dir;
        const QString sdf = dir.filePath("octo.sdf");
        Run r = cli({"export", "sdf", project("octo-pnpnpnpn"), "-o", sdf});
        QCOMPARE(r.exitCode, 0);
        QByteArray text = readFile(sdf);
        QVERIFY(text.contains("<sdf version=\"1.9\">"));
        QCOMPARE(text.count("name=\"gz::sim::systems::MulticopterMotorModel\""), 8);
        QCOMPARE(text.count("<commandSubTopic>command/motor_speed</commandSubTopic>"), 8);
        QCOMPARE(text.count("<collision name="), 9);
        QVERIFY(text.contains("<motorConstant>8.5485e-06</motorConstant>"));
        QVERIFY(text.contains("<turningDirection>cw</turningDirection>"));
        QVERIFY(text.endsWith("</sdf>\n"));
        QCOMPARE(cli({"export", "sdf", project("octo-pnpnpnpn"), "--gazebo", "gz"}).out, text);

        r = cli({"export", "sdf", project("octo-pnpnpnpn"), "--gazebo", "classic", "-o", sdf});
        QCOMPARE(r.exitCode, 0);
        text = readFile(sdf);
        QCOMPARE(text.count("<plugin name=\"rotor_"), 8);
        QCOMPARE(text, readFile(test_paths::sourceTreeFile("/tests/core/data/sdf-classic/octo-pnpnpnpn.sdf")));

        // Bad values: one line naming the option, exit 2, nothing written.
        const QString out = dir.filePath("none.sdf");
        for (const QStringList& args :
             {QStringList{"export", "sdf", project("quad-pnpn"), "--gazebo", "gazebo11", "-o", out},
              QStringList{"export", "px4", project("quad-pnpn"), "--gazebo", "gz", "-o", out}}) {
            r = cli(args);
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.startsWith("mavrisk export: --gazebo "), r.err.constData());
            QCOMPARE(r.err.count('\n'), 1);
            QVERIFY(!QFile::exists(out));
        }
    }

    void outputThatIsTheInputIsRefused() {
        QTemporaryDir dir;
        const QString p = dir.filePath("p.json");
        QVERIFY(QFile::copy(project("quad-pnpn"), p));
        const QByteArray before = readFile(p);
        Run r = cli({"export", "px4", p, "-o", p});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.contains("is the input file"));
        QCOMPARE(readFile(p), before);
        r = cli({"import", "px4", p, "-o", dir.path() + "/./p.json"});
        QCOMPARE(r.exitCode, 1);
        QCOMPARE(readFile(p), before);
    }

    void usageErrors() {
        QCOMPARE(cli({"export", "betaflight", project("quad-pnpn")}).exitCode, 2);
        QCOMPARE(cli({"import", "px4", px4Data("quad_x.sh")}).exitCode, 2);  // no -o
        const Run r = cli({"import", "px4", px4Data("quad_x.sh"), "-o", "-", "--mass", "heavy"});
        QCOMPARE(r.exitCode, 1);
        QCOMPARE(QString::fromUtf8(r.err), u"mavrisk import: --mass: must be a positive number, got 'heavy'\n"_s);
        QCOMPARE(cli({"export", "--help"}).exitCode, 0);
    }
};

QTEST_GUILESS_MAIN(TestCliExchange)
#include "test_cli_exchange.moc"
