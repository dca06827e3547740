// `mavrisk contingency` end to end: the documented JSON and CSV of a small tree, the summary, and
// refusals that name the option and write nothing.
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace test_paths;
using nlohmann::json;

namespace {

const QString kModerate = sourceTreeFile("/projects/octo-viviani-3m.json");

using test_cli::Run;
Run runCli(const QStringList& args) {
    return test_cli::runCli(QStringList{"contingency"} + args, {.timeout_ms = 300000});
}

}  // namespace

class TestContingencyCli : public QObject {
    Q_OBJECT
private slots:
    void smallTreeHasTheDocumentedFields() {
        QTemporaryDir dir;
        const QString csv = dir.filePath("cells.csv");
        const Run r = runCli({kModerate, "--planners", "RIP", "--modes", "M1,M6", "--step", "6", "--detection", "ideal",
                              "--branches", "stop", "--json", "-", "--csv", csv});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        QCOMPARE(j.at("format").get<std::string>(), std::string("mavrisk-contingency"));
        QCOMPARE(j.at("trees").size(), std::size_t(1));
        const json& t = j.at("trees")[0];
        QCOMPARE(t.at("planner").get<std::string>(), std::string("RIP"));
        QCOMPARE(t.at("detection").get<std::string>(), std::string("ideal"));
        QCOMPARE(t.at("detection_delay").get<double>(), 0.0);
        QCOMPARE(t.at("continue_pace").get<std::string>(), std::string("minimum"));
        QCOMPARE(t.at("stop_stretch").get<double>(), 1.0);
        const double T = t.at("plan_duration").get<double>();
        const std::size_t perMode = static_cast<std::size_t>(std::ceil(T / 6.0 - 1e-9));
        QCOMPARE(t.at("cells").size(), 2 * perMode);
        int withBranch = 0;
        for (const json& c : t.at("cells")) {
            QVERIFY(c.at("detection_time").get<double>() == c.at("fault_time").get<double>());
            const std::string kind = c.at("branch").get<std::string>();
            QVERIFY(kind == "stop" || kind == "none");
            if (kind == "none") {
                QVERIFY(!c.at("reason").get<std::string>().empty());
                continue;
            }
            ++withBranch;
            QVERIFY(c.at("min_margin").get<double>() >= -1e-6);
            const json& s = c.at("samples");
            QCOMPARE(s.at("t").size(), s.at("q").size());
            QCOMPARE(s.at("t").size(), s.at("wrench").size());
            QCOMPARE(s.at("t").back().get<double>(), c.at("duration").get<double>());
            QCOMPARE(c.at("end").size(), std::size_t(4));
        }
        QCOMPARE(t.at("counts").at("stop").get<int>(), withBranch);
        QCOMPARE(t.at("contingency_ready").get<bool>(), withBranch == int(t.at("cells").size()));
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
        QCOMPARE(lines.size(), int(t.at("cells").size()) + 1);
        QVERIFY(lines[0].startsWith("planner,mode,fault_time_s,detection_time_s,branch"));
    }

    // --keep-ready-plan on simulate: recorded in the plan block, each switch says whether it kept
    // the plan; the bundled project's linearised RSP leaves M3's set ahead of 8 s, so it branches.
    // Without a contingency mode the option is refused by name, on simulate and campaign.
    void keepReadyPlanIsRecordedAndNeedsAContingencyMode() {
        QTemporaryDir dir;
        const Run r = test_cli::runCli({"simulate", kModerate, "--plan", "RSP", "--fault", "3@8", "--detection",
                                        "ideal", "--contingency", "online", "--keep-ready-plan", "--json", "-"},
                                       {.timeout_ms = 300000});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        QCOMPARE(j.at("plan").at("keep_ready_plan").get<bool>(), true);
        QCOMPARE(j.at("switches").size(), std::size_t(1));
        QCOMPARE(j.at("switches")[0].at("kept").get<bool>(), false);
        QVERIFY(j.at("switches")[0].at("branch").get<std::string>().find("online") == 0);
        const QString out = dir.filePath("never.json");
        for (const QStringList& args :
             {QStringList{"simulate", kModerate, "--plan", "RSP", "--keep-ready-plan", "--json", out},
              QStringList{"campaign", kModerate, "--planners", "RSP", "--keep-ready-plan", "--json", out}}) {
            const Run bad = test_cli::runCli(args);
            QVERIFY2(bad.exitCode == 2, qPrintable(args.join(' ') + ": " + QString::fromUtf8(bad.err)));
            QVERIFY2(bad.err.contains("--keep-ready-plan needs --contingency"), bad.err.constData());
            QVERIFY(!QFile::exists(out));
        }
    }

    void badInputNamesTheOptionAndWritesNothing() {
        QTemporaryDir dir;
        const QString out = dir.filePath("never.json");
        struct Case {
            QStringList args;
            const char* message;
            int exitCode;
        };
        const QList<Case> cases = {
            {{"--step", "0"}, "--step", 1},
            {{"--step", "x"}, "--step", 2},
            {{"--detection-delay", "-1"}, "--detection-delay", 1},
            {{"--detection", "delay:-2"}, "--detection", 1},
            {{"--modes", "M99"}, "--modes", 1},
            {{"--planners", "RCP M9"}, "--planners", 1},
            {{"--branches", "sideways"}, "--branches", 1},
            {{"--continue-pace", "fast"}, "--continue-pace", 1},
            {{"--stop-stretch", "0.5"}, "--stop-stretch", 1},
            {{"--modes", "M1", "--all-single"}, "excludes", 2},
        };
        for (const Case& c : cases) {
            const Run r = runCli(QStringList{kModerate, "--json", out} + c.args);
            QVERIFY2(r.exitCode == c.exitCode, qPrintable(c.args.join(' ') + ": " + QString::number(r.exitCode) + " " +
                                                          QString::fromUtf8(r.err)));
            QVERIFY2(r.err.contains(c.message), r.err.constData());
            QVERIFY(!QFile::exists(out));
        }
        // A project without a mission block has no plan to branch from.
        const QString bare = dir.filePath("bare.json");
        QVERIFY(test_cli::runCli({"preset", "quad-pnpn", "-o", bare}).exitCode == 0);
        const Run r = runCli({bare, "--json", out});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("mission"), r.err.constData());
        QVERIFY(!QFile::exists(out));
    }
};

QTEST_GUILESS_MAIN(TestContingencyCli)
#include "test_contingency_cli.moc"
