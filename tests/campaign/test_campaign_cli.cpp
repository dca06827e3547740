// `mavrisk campaign` and `campaign merge`: the built executable on the moderate sample project, the
// Slurm scripts' shard / merge logic run locally (bash, no Slurm), every bad-input case of docs/cli.md.
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace test_paths;

namespace {

using test_cli::Run;
Run run(const QString& program, const QStringList& args, const QProcessEnvironment& env = {},
        const QString& workingDirectory = {}) {
    return test_cli::runProgram(program, args, {.environment = env, .workingDirectory = workingDirectory});
}
Run mavrisk(const QStringList& args) { return test_cli::runCli(args); }

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

const QString kModerate = sourceTreeFile("/projects/octo-moderate.json");
const QString kScripts = sourceTreeFile("/scripts");
// 2 plans x 2 modes x 2 times = 8 flights of a 10 s plan.
const QStringList kSmall = {"--planners", "RIP,RCP M3", "--times", "2"};

}  // namespace

class TestCampaignCli : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString project_;  // the moderate project with a stored design over M1, M3 at 10 s

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        project_ = dir_.filePath("moderate.json");
        const Run r = mavrisk({"plan", kModerate, "--modes", "M1,M3", "--time", "10", "--save-results", project_});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    }

    void helpDescribesTheCommand() {
        const Run r = mavrisk({"campaign", "--help"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith("Usage: mavrisk campaign PROJECT"));
        QVERIFY(r.outText().contains("mavrisk campaign merge PART.json|PART.jsonl... -o FILE.json"));
        QVERIFY(mavrisk({"--help"}).out.contains("campaign"));
    }

    // One run, then the same campaign as three shards through the Slurm task script (run by bash
    // with the array variables set by hand) and the merge job script: the same bytes.
    void scriptsShardAndMergeByteForByte() {
        const QString one = dir_.filePath("one.json"), csv = dir_.filePath("one.csv");
        const Run r = mavrisk(QStringList{"campaign", project_} + kSmall + QStringList{"--json", one, "--csv", csv});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.outText().contains("Campaign: 8 flights") && r.outText().contains("RCP M3"), qPrintable(r.out));
        const QJsonObject o = QJsonDocument::fromJson(readAll(one)).object();
        QCOMPARE(o["format"].toString(), QString("mavrisk-campaign"));
        QCOMPARE(o["total_flights"].toInt(), 8);
        QVERIFY(!o.contains("shard"));
        QCOMPARE(o["flights"].toArray().size(), 8);
        QCOMPARE(o["plans"].toArray().at(1).toObject()["planner"].toString(), QString("RCP M3"));
        QCOMPARE(QString::fromUtf8(readAll(csv)).count('\n'), 9);  // header + 8 flights

        const QString out = dir_.filePath("parts");
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("PROJECT", project_);
        env.insert("OUT", out);
        env.insert("SHARDS", "3");
        env.insert("MAVRISK", cliExecutable());
        env.insert("CAMPAIGN_ARGS", "--planners \"RIP,RCP M3\" --times 2");
        for (int i = 0; i < 3; ++i) {
            env.insert("SLURM_ARRAY_TASK_ID", QString::number(i));
            const Run shard = run("bash", {kScripts + "/campaign-shard.sh"}, env);
            QVERIFY2(shard.exitCode == 0, qPrintable(shard.err));
            QVERIFY(QFile::exists(out + QString("/part-%1.jsonl").arg(i)));
        }
        // The shard's flights streamed as JSON lines: the header, then indices 1, 4, 7.
        const QList<QByteArray> part1 = readAll(out + "/part-1.jsonl").split('\n');
        QCOMPARE(part1.size(), 5);  // 4 lines and the empty text after the last newline
        const QJsonObject header = QJsonDocument::fromJson(part1[0]).object();
        QCOMPARE(header["format"].toString(), QString("mavrisk-campaign-flights"));
        QCOMPARE(header["shard"].toObject()["index"].toInt(), 1);
        for (int k = 0; k < 3; ++k)
            QCOMPARE(QJsonDocument::fromJson(part1[k + 1]).object()["index"].toInt(), 1 + 3 * k);
        const Run merge = run("bash", {kScripts + "/campaign-merge.sh"}, env);
        QVERIFY2(merge.exitCode == 0, qPrintable(merge.err));
        QCOMPARE(readAll(out + "/campaign.json"), readAll(one));
        QCOMPARE(readAll(out + "/campaign.csv"), readAll(csv));

        // The merge refuses a missing shard, a duplicated one and parts of other inputs, writing nothing.
        const QString merged = dir_.filePath("merged.json");
        const auto refused = [&](const QStringList& parts, const QString& what) {
            const Run m = mavrisk(QStringList{"campaign", "merge"} + parts + QStringList{"-o", merged});
            QVERIFY2(m.exitCode == 1 && m.errText().contains(what) && m.err.count('\n') == 1, qPrintable(m.err));
            QVERIFY(!QFile::exists(merged));
        };
        refused({out + "/part-0.jsonl", out + "/part-2.jsonl"}, "shard 1/3 is missing");
        refused({out + "/part-0.jsonl", out + "/part-1.jsonl", out + "/part-1.jsonl", out + "/part-2.jsonl"},
                "shard 1/3 is given twice");
        const QString seeded = dir_.filePath("seed2.json");
        QCOMPARE(mavrisk(QStringList{"campaign", project_} + kSmall +
                         QStringList{"--seed", "2", "--shard", "1/3", "--json", seeded})
                     .exitCode,
                 0);
        refused({out + "/part-0.jsonl", seeded, out + "/part-2.jsonl"}, "inputs.seed:");
        refused({out + "/part-0.jsonl", dir_.filePath("absent.json")}, "absent.json: cannot be opened");

        // An output naming one of the parts, in any spelling, is refused before anything is read or
        // written: the part stays as it was.
        const QByteArray part0 = readAll(out + "/part-0.jsonl");
        QVERIFY(QFile::link(out + "/part-0.jsonl", out + "/link-0.json"));
        const QStringList parts = {"part-0.jsonl", "part-1.jsonl", "part-2.jsonl"};
        for (const QStringList& target :
             {QStringList{"-o", "part-0.jsonl"}, QStringList{"-o", "./part-0.jsonl"},
              QStringList{"-o", out + "/part-0.jsonl"}, QStringList{"-o", "link-0.json"},
              QStringList{"-o", "../parts/part-0.jsonl"}, QStringList{"-o", "m.json", "--csv", "part-2.jsonl"}}) {
            const Run m = run(cliExecutable(), QStringList{"campaign", "merge"} + parts + target, {}, out);
            QVERIFY2(m.exitCode == 1 && m.err.count('\n') == 1, qPrintable(target.join(' ') + ": " + m.err));
            QVERIFY2(m.errText().contains("is an input of this command") || m.errText().contains("is a symbolic link"),
                     qPrintable(m.err));
            QCOMPARE(readAll(out + "/part-0.jsonl"), part0);
            QVERIFY(!QFile::exists(out + "/m.json"));
        }
        QVERIFY(QFileInfo(out + "/link-0.json").isSymLink());
        QVERIFY(QFile::remove(out + "/link-0.json"));
    }

    // Flights streamed as they finish: the JSON-lines file (a header line, one line per flight), the
    // CSV streamed beside it, the JSON at the end; the same bytes as the run that keeps its flights.
    void streamedFlightsAreTheSameBytes() {
        const QStringList campaign = QStringList{"campaign", project_, "--times", "3", "--jobs", "2"};
        const QString kept = dir_.filePath("kept"), streamed = dir_.filePath("streamed");
        const Run a = mavrisk(campaign + QStringList{"--json", kept + ".json", "--csv", kept + ".csv"});
        QVERIFY2(a.exitCode == 0, a.err.constData());
        const Run b = mavrisk(campaign + QStringList{"--json", streamed + ".json", "--csv", streamed + ".csv",
                                                     "--jsonl", streamed + ".jsonl"});
        QVERIFY2(b.exitCode == 0, b.err.constData());
        QCOMPARE(readAll(streamed + ".json"), readAll(kept + ".json"));
        QCOMPARE(readAll(streamed + ".csv"), readAll(kept + ".csv"));
        const QList<QByteArray> lines = readAll(streamed + ".jsonl").split('\n');
        const QJsonArray flights = QJsonDocument::fromJson(readAll(kept + ".json")).object()["flights"].toArray();
        QCOMPARE(lines.size(), flights.size() + 2);  // header, the flights, the empty text after the last newline
        for (int k = 0; k < flights.size(); ++k)
            QCOMPARE(QJsonDocument::fromJson(lines[k + 1]).object(), flights[k].toObject());
        // The summary keeps the aggregates and leaves the flights out.
        const Run c = mavrisk(campaign + QStringList{"--json", streamed + "-summary.json", "--flights", "summary",
                                                     "--jsonl", streamed + "-2.jsonl"});
        QVERIFY2(c.exitCode == 0, c.err.constData());
        const QJsonObject summary = QJsonDocument::fromJson(readAll(streamed + "-summary.json")).object();
        QVERIFY(!summary.contains("flights"));
        QCOMPARE(summary["plans"], QJsonDocument::fromJson(readAll(kept + ".json")).object()["plans"]);
        QCOMPARE(readAll(streamed + "-2.jsonl"), readAll(streamed + ".jsonl"));
        // The streamed file merges as a part (a whole campaign).
        const Run m = mavrisk({"campaign", "merge", streamed + ".jsonl", "-o", streamed + "-merged.json"});
        QVERIFY2(m.exitCode == 0, m.err.constData());
        QCOMPARE(readAll(streamed + "-merged.json"), readAll(kept + ".json"));
    }

    // A shard killed with SIGKILL in the middle of its run goes on with --resume from its complete
    // lines (a partial last line is dropped) and ends with the files of the run that was never
    // killed; a file of another campaign is refused and left as it was.
    void killedShardResumesByteForByte() {
        const QStringList campaign = {"campaign", project_, "--times", "6", "--jobs", "1", "--shard", "1/2"};
        const QString whole = dir_.filePath("whole"), killed = dir_.filePath("killed");
        const Run a = mavrisk(
            campaign + QStringList{"--json", whole + ".json", "--csv", whole + ".csv", "--jsonl", whole + ".jsonl"});
        QVERIFY2(a.exitCode == 0, a.err.constData());
        const int flights = readAll(whole + ".jsonl").count('\n') - 1;
        QCOMPARE(flights, 36);  // 6 plans x 2 modes x 6 times / 2 shards

        const QStringList killedArgs =
            campaign + QStringList{"--json", killed + ".json", "--csv", killed + ".csv", "--jsonl", killed + ".jsonl"};
        QProcess p;
        p.start(test_paths::cliExecutable(), killedArgs);
        QVERIFY(p.waitForStarted());
        QTRY_VERIFY_WITH_TIMEOUT(readAll(killed + ".jsonl").count('\n') >= 8, 120000);
        ::kill(static_cast<pid_t>(p.processId()), SIGKILL);
        QVERIFY(p.waitForFinished(30000));
        const QByteArray cut = readAll(killed + ".jsonl");
        const int linesWritten = cut.count('\n');
        QVERIFY2(linesWritten < flights + 1, "the run ended before it was killed: nothing to resume");
        QVERIFY(!QFile::exists(killed + ".json"));  // the JSON comes at the end only
        // A writer killed in the middle of a line leaves it without its newline.
        {
            QFile f(killed + ".jsonl");
            QVERIFY(f.open(QIODevice::Append));
            f.write("{\"index\":1");
        }
        const QByteArray before = readAll(killed + ".jsonl");
        const Run other = mavrisk(campaign + QStringList{"--seed", "2", "--jsonl", killed + ".jsonl", "--resume"});
        QCOMPARE(other.exitCode, 1);
        QVERIFY2(other.errText().contains("was written by another campaign (inputs.seed differs)") &&
                     other.err.count('\n') == 1,
                 other.err.constData());
        QCOMPARE(readAll(killed + ".jsonl"), before);

        const Run resumed = mavrisk(killedArgs + QStringList{"--resume"});
        QVERIFY2(resumed.exitCode == 0, resumed.err.constData());
        QCOMPARE(readAll(killed + ".jsonl"), readAll(whole + ".jsonl"));
        QCOMPARE(readAll(killed + ".csv"), readAll(whole + ".csv"));
        QCOMPARE(readAll(killed + ".json"), readAll(whole + ".json"));
        // Resuming a finished file flies nothing and writes the same again.
        const Run again = mavrisk(killedArgs + QStringList{"--resume"});
        QVERIFY2(again.exitCode == 0, again.err.constData());
        QCOMPARE(readAll(killed + ".jsonl"), readAll(whole + ".jsonl"));

        // An unfinished part is refused by the merge, naming the first missing flight.
        const QString unfinished = dir_.filePath("unfinished.jsonl");
        {
            QFile f(unfinished);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(cut.left(cut.indexOf('\n', cut.indexOf('\n') + 1) + 1));  // the header and one flight
        }
        const Run m = mavrisk({"campaign", "merge", unfinished, "-o", dir_.filePath("never.json")});
        QCOMPARE(m.exitCode, 1);
        QVERIFY2(m.errText().contains("missing"), m.err.constData());
        QVERIFY(!QFile::exists(dir_.filePath("never.json")));
    }

    void streamingOptionsAreChecked() {
        const Run resumeAlone = mavrisk({"campaign", project_, "--resume"});
        QCOMPARE(resumeAlone.exitCode, 2);
        QVERIFY2(resumeAlone.errText().contains("--resume needs --jsonl FILE"), resumeAlone.err.constData());
        const Run flights = mavrisk({"campaign", project_, "--flights", "some"});
        QCOMPARE(flights.exitCode, 2);
        QVERIFY2(flights.errText().contains("--flights must be all or summary, got 'some'"), flights.err.constData());
        const Run twoStdout = mavrisk({"campaign", project_, "--jsonl", "-", "--json", "-"});
        QCOMPARE(twoStdout.exitCode, 2);
        QVERIFY2(twoStdout.errText().contains("only one of --json, --csv and --jsonl"), twoStdout.err.constData());
    }

    // Integers of a part are read as written: beyond their range they are refused naming the field,
    // never wrapped (4294967297 is not version 1, 4294967297/4294967298 is not shard 1/2).
    void mergeRefusesIntegersBeyondTheirRange_data() {
        QTest::addColumn<QString>("from");
        QTest::addColumn<QString>("to");
        QTest::addColumn<QString>("message");
        QTest::newRow("version") << "\"version\": 1\n}"
                                 << "\"version\": 4294967297\n}"
                                 << "version: must be 1, got 4294967297";
        QTest::newRow("shard") << "\"count\": 2,\n    \"index\": 1"
                               << "\"count\": 4294967298,\n    \"index\": 4294967297"
                               << "shard.count: must be an integer between 1 and 999999999, got 4294967298";
        QTest::newRow("times") << "\"times\": 2\n"
                               << "\"times\": 4294967298\n"
                               << "inputs.times: must be an integer between 1 and 100000000, got 4294967298";
        QTest::newRow("fractional times") << "\"times\": 2\n"
                                          << "\"times\": 2.5\n"
                                          << "inputs.times: must be an integer between 1 and 100000000, got 2.5";
        QTest::newRow("rotor")
            << "\"rotor\": 3\n"
            << "\"rotor\": 4294967299\n"
            << "inputs.modes[1].faults[0].rotor: must be an integer between 1 and 24, got 4294967299";
    }
    void mergeRefusesIntegersBeyondTheirRange() {
        QFETCH(QString, from);
        QFETCH(QString, to);
        QFETCH(QString, message);
        QStringList parts;
        for (int i = 0; i < 2; ++i) {
            const QString part = dir_.filePath(QString("wrap-%1.json").arg(i));
            if (!QFile::exists(part)) {
                const Run r = mavrisk(QStringList{"campaign", project_} + kSmall +
                                      QStringList{"--shard", QString("%1/2").arg(i), "--json", part});
                QVERIFY2(r.exitCode == 0, qPrintable(r.err));
            }
            parts << part;
        }
        // The edit goes into shard 1; shard 0 is as written (a wrapped shard 4294967296/4294967298 would
        // read as 0/2 and merge with it).
        QByteArray text = readAll(parts[1]);
        QVERIFY2(text.contains(from.toUtf8()), text.left(4000).constData());
        text.replace(from.toUtf8(), to.toUtf8());
        const QString edited = dir_.filePath("wrap-edited.json");
        QFile f(edited);
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(text);
        f.close();
        const QString merged = dir_.filePath("wrap-merged.json");
        const Run m = mavrisk({"campaign", "merge", parts[0], edited, "-o", merged});
        QVERIFY2(m.exitCode == 1, qPrintable(m.err));
        QVERIFY2(m.errText().contains("wrap-edited.json: " + message), qPrintable(m.err));
        QCOMPARE(m.err.count('\n'), 1);
        QVERIFY(!QFile::exists(merged));
    }

    void badInput_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("code");
        QTest::addColumn<QString>("message");
        QTest::newRow("K = 0") << QStringList{"--times", "0"} << 2 << "--times needs a whole number >= 1, got '0'";
        QTest::newRow("K < 0") << QStringList{"--times", "-3"} << 2 << "--times needs a whole number";
        QTest::newRow("N = 0") << QStringList{"--samples", "0"} << 2 << "--samples needs a whole number";
        QTest::newRow("N < 0") << QStringList{"--samples", "-1"} << 2 << "--samples needs a whole number";
        QTest::newRow("shard 3/2") << QStringList{"--shard", "3/2"} << 2 << "--shard needs i/N";
        QTest::newRow("shard 0/0") << QStringList{"--shard", "0/0"} << 2 << "got '0/0'";
        QTest::newRow("shard -1/4") << QStringList{"--shard", "-1/4"} << 2 << "got '-1/4'";
        QTest::newRow("shard a/b") << QStringList{"--shard", "a/b"} << 2 << "got 'a/b'";
        QTest::newRow("unknown plan") << QStringList{"--planners", "RIP,RCP M7"} << 1
                                      << "--planners: no planner \"RCP M7\"";
        QTest::newRow("rotor out of range") << QStringList{"--modes", "M1,M9"} << 1 << "--modes";
        QTest::newRow("no mission") << QStringList{"NO-MISSION"} << 1 << "mission: the project has no mission";
        QTest::newRow("wind") << QStringList{"--wind", "0,0,51"} << 1 << "--wind: must be at most 50 m/s";
        QTest::newRow("turbulence without seed")
            << QStringList{"--turbulence", "severe"} << 1 << "--turbulence-seed: is required with turbulence";
        QTest::newRow("negative wind speed")
            << QStringList{"--wind-speeds", "-1"} << 1 << "--wind-speeds: must be in [0, 50] m/s, got -1";
        QTest::newRow("wind speed above 50")
            << QStringList{"--wind-speeds", "0,51"} << 1 << "--wind-speeds: must be in [0, 50] m/s, got 51";
        QTest::newRow("wind speed twice")
            << QStringList{"--wind-speeds", "5,0,5"} << 1 << "--wind-speeds: repeats 5 (values must be distinct)";
        QTest::newRow("wind speeds not numbers")
            << QStringList{"--wind-speeds", "calm"} << 1 << "--wind-speeds: needs a comma-separated list of numbers";
        QTest::newRow("direction 360") << QStringList{"--wind-speeds", "5", "--wind-directions", "0,360"} << 1
                                       << "--wind-directions: must be in [0, 360) deg, got 360";
        QTest::newRow("direction negative") << QStringList{"--wind-speeds", "5", "--wind-directions", "-10"} << 1
                                            << "--wind-directions: must be in [0, 360) deg, got -10";
        QTest::newRow("direction twice") << QStringList{"--wind-speeds", "5", "--wind-directions", "90,90"} << 1
                                         << "--wind-directions: repeats 90";
        QTest::newRow("unknown turbulence level")
            << QStringList{"--wind-speeds", "5", "--turbulence-levels", "none,gale"} << 1
            << "--turbulence-levels: must be none, light, moderate or severe, got \"gale\"";
        QTest::newRow("turbulence level twice")
            << QStringList{"--wind-speeds", "5", "--turbulence-levels", "light,light"} << 1
            << "--turbulence-levels: repeats light";
        QTest::newRow("sweep with one turbulence")
            << QStringList{"--wind-speeds", "5", "--turbulence-levels", "light", "--turbulence", "light"} << 1
            << "--turbulence: excludes --turbulence-levels";
        QTest::newRow("sweep with a steady wind")
            << QStringList{"--wind-speeds", "5", "--wind", "1,0,0"} << 1 << "--wind: excludes --wind-speeds";
        QTest::newRow("directions without speeds")
            << QStringList{"--wind-directions", "90"} << 1 << "--wind-speeds: is needed with the other wind dimensions";
        QTest::newRow("Monte Carlo speed list") << QStringList{"--samples", "4", "--wind-speeds", "0,10"} << 1
                                                << "--wind-speeds: needs LOW:HIGH with Monte Carlo";
        QTest::newRow("Monte Carlo speed range reversed") << QStringList{"--samples", "4", "--wind-speeds", "10:2"} << 1
                                                          << "--wind-speeds: needs low <= high, got [10, 2]";
        QTest::newRow("Monte Carlo direction range")
            << QStringList{"--samples", "4", "--wind-speeds", "0:10", "--wind-directions", "0:400"} << 1
            << "--wind-directions: must be in [0, 360] deg, got 400";
        QTest::newRow("speed bins 0") << QStringList{"--samples",         "4", "--wind-speeds", "0:10",
                                                     "--wind-speed-bins", "0"}
                                      << 1 << "--wind-speed-bins: must be a whole number 1..100, got '0'";
        QTest::newRow("speed bins on a grid") << QStringList{"--wind-speeds", "0,10", "--wind-speed-bins", "2"} << 2
                                              << "--wind-speed-bins needs --samples";
    }

    // The same small campaign in a steady wind with light turbulence: the air is recorded with the
    // result and read back, and it changes the flights.
    void fliesInWind() {
        const QString calm = dir_.filePath("calm.json"), windy = dir_.filePath("windy.json");
        QCOMPARE(mavrisk(QStringList{"campaign", project_} + kSmall + QStringList{"--json", calm}).exitCode, 0);
        const Run r =
            mavrisk(QStringList{"campaign", project_} + kSmall +
                    QStringList{"--wind", "8,0,0", "--turbulence", "light", "--turbulence-seed", "3", "--json", windy});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject c = QJsonDocument::fromJson(readAll(calm)).object();
        const QJsonObject w = QJsonDocument::fromJson(readAll(windy)).object();
        const QJsonObject simulation = w["inputs"].toObject()["simulation"].toObject();
        QVERIFY(simulation["aerodynamics"].toBool());
        QCOMPARE(simulation["wind"].toArray().at(0).toDouble(), 8.0);
        QCOMPARE(simulation["turbulence"].toObject()["seed"].toInt(), 3);
        QVERIFY(!c["inputs"].toObject()["simulation"].toObject().contains("aerodynamics"));
        const double calmError = c["flights"].toArray().at(0).toObject()["max_error_after"].toDouble();
        const double windyError = w["flights"].toArray().at(0).toObject()["max_error_after"].toDouble();
        QVERIFY2(calmError != windyError, qPrintable(QString("%1 %2").arg(calmError).arg(windyError)));
    }
    // Wind as campaign dimensions: the summary's per-wind table, the JSON's inputs.wind, plans[].winds
    // (the recount of flights[]) and the flights' winds, the CSV's wind columns.
    void sweepsWindInTextJsonAndCsv() {
        const QString json = dir_.filePath("sweep.json"), csv = dir_.filePath("sweep.csv");
        const QStringList sweep = {"--wind-speeds",       "0,6",       "--wind-directions", "90",
                                   "--turbulence-levels", "none,light"};
        const Run text = mavrisk(QStringList{"campaign", project_} + kSmall + sweep + QStringList{"--jobs", "2"});
        QVERIFY2(text.exitCode == 0, qPrintable(text.err));
        QVERIFY2(text.outText().contains("2 plans x 2 modes x 2 fault times x 4 winds"), qPrintable(text.out));
        QVERIFY(text.outText().contains("Survival per wind condition"));
        const Run r = mavrisk(QStringList{"campaign", project_} + kSmall + sweep +
                              QStringList{"--jobs", "2", "--json", json, "--csv", csv});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject j = QJsonDocument::fromJson(readAll(json)).object();
        const QJsonObject wind = j["inputs"].toObject()["wind"].toObject();
        QCOMPARE(wind["speeds"].toArray().size(), 2);
        QCOMPARE(wind["speeds"].toArray().at(1).toDouble(), 6.0);
        QCOMPARE(wind["directions"].toArray().at(0).toDouble(), 90.0);
        QCOMPARE(wind["turbulence"].toArray().at(1).toString(), QString("light"));
        const QJsonArray flights = j["flights"].toArray();
        QCOMPARE(flights.size(), 32);
        const QJsonArray plans = j["plans"].toArray();
        for (int p = 0; p < plans.size(); ++p) {
            const QJsonArray winds = plans[p].toObject()["winds"].toArray();
            QCOMPARE(winds.size(), 4);
            for (int w = 0; w < 4; ++w) {
                const QJsonObject c = winds[w].toObject();
                QCOMPARE(c["wind_speed_low"].toDouble(), w < 2 ? 0.0 : 6.0);
                QCOMPARE(c["wind_speed_high"].toDouble(), c["wind_speed_low"].toDouble());
                QCOMPARE(c["turbulence"].toString(), QString(w % 2 ? "light" : "none"));
                int n = 0, survived = 0;
                for (const QJsonValue& v : flights) {
                    const QJsonObject f = v.toObject();
                    if (f["planner"] != plans[p].toObject()["planner"] ||
                        f["wind_speed"].toDouble() != c["wind_speed_low"].toDouble() ||
                        f["turbulence"] != c["turbulence"])
                        continue;
                    ++n;
                    survived += f["outcome"].toString() == "survived";
                    QCOMPARE(f["wind_direction"].toDouble(), 90.0);
                    QCOMPARE(f["turbulence_seed"].isNull(), w % 2 == 0);
                }
                QCOMPARE(c["flights"].toInt(), n);
                QCOMPARE(n, 4);
                QCOMPARE(c["survived"].toInt(), survived);
            }
        }
        const QList<QByteArray> rows = readAll(csv).split('\n');
        QVERIFY2(rows[0].endsWith(",wind_speed [m/s],wind_direction [deg],turbulence,turbulence_seed"),
                 rows[0].constData());
        QCOMPARE(rows.size(), 1 + 32 + 1);  // header, flights, the final newline
        QVERIFY2(rows[32].contains(",6,90,light,") && !rows[32].endsWith(","), rows[32].constData());
        QVERIFY2(rows[1].endsWith(",0,90,none,"), rows[1].constData());
    }

    void badInput() {
        QFETCH(QStringList, args);
        QFETCH(int, code);
        QFETCH(QString, message);
        const QString json = dir_.filePath("bad.json");
        QStringList all{"campaign"};
        if (args == QStringList{"NO-MISSION"})
            all << sourceTreeFile("/projects/quad-pnpn.json");
        else
            all << project_ << args;
        all << "--json" << json;
        const Run r = mavrisk(all);
        QCOMPARE(r.exitCode, code);
        QVERIFY2(r.errText().contains(message), qPrintable(r.err));
        QCOMPARE(r.err.count('\n'), 1);
        QVERIFY(!QFile::exists(json));
    }
};

QTEST_GUILESS_MAIN(TestCampaignCli)
#include "test_campaign_cli.moc"
