// `mavrisk plan` end to end, and the project file's mission / planner blocks.
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/project/project.h"
#include "tests/cli_runner.h"
#include "tests/sanitizers.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace mavrisk;
using nlohmann::json;

namespace {

const QString kProject = sourceTreeFile("/projects/octo-ppnnppnn.json");

using test_cli::Run;
Run runCli(const QStringList& args) { return test_cli::runCli(QStringList{"plan"} + args, {.timeout_ms = 120000}); }

}  // namespace

class TestPlanCli : public QObject {
    Q_OBJECT
private slots:
    void sampleProjectCarriesTheBlocks() {
        const Project p = loadProject(kProject.toStdString());
        QVERIFY(p.mission && p.mission->generator);
        QCOMPARE(static_cast<int>(p.mission->mission.waypoints.size()), 21);
        QVERIFY(p.planner);
        QCOMPARE(p.planner->settings.samples, 210);
        const Project back = projectFromJsonText(projectToJsonText(p));
        QCOMPARE(planning::missionToJson(*back.mission), planning::missionToJson(*p.mission));
        QCOMPARE(planning::plannerToJson(*back.planner), planning::plannerToJson(*p.planner));
    }

    void badPlannerBlockNamesTheField() {
        std::ifstream in(kProject.toStdString());
        json j = json::parse(in);
        j["planner"]["modes"] = {"M1", "M19"};
        try {
            (void)projectFromJsonText(j.dump(), "x.json");
            QFAIL("no error");
        } catch (const ValidationError& e) {
            QVERIFY2(QString(e.what()).contains("planner.modes[1]"), e.what());
        }
    }

    void jsonHasTheDocumentedFields() {
        const Run r = runCli({kProject, "--modes", "M1", "--json", "-"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        QVERIFY(j.contains("steps") && j.contains("mission_time") && j.contains("comparison_time"));
        QStringList names;
        for (const json& p : j.at("planners")) {
            names << QString::fromStdString(p.at("name").get<std::string>());
            for (const char* k : {"time", "t_min", "feasible", "e_R", "e_psi", "violations", "samples"})
                QVERIFY2(p.contains(k), k);
            QCOMPARE(static_cast<int>(p.at("samples").size()), 210);
            const json& s0 = p.at("samples")[0];
            QCOMPARE(static_cast<int>(s0.at("q").size()), 4);
            QCOMPARE(static_cast<int>(s0.at("wrench").size()), 4);
            QVERIFY(p.at("violations").contains("M1"));
            QVERIFY(p.at("violations").at("M1").contains("pairs") && p.at("violations").at("M1").contains("samples"));
        }
        QCOMPARE(names, (QStringList{"RIP", "RCP M1", "RSP", "RSP*"}));
        QVERIFY(j.at("planners")[0].at("t_min").is_number());
        QVERIFY(j.at("planners")[0].at("violations").at("M1").at("pairs").get<int>() > 0);
        QCOMPARE(j.at("planners")[1].at("violations").at("M1").at("pairs").get<int>(), 0);
    }

    void savedResultsAreTheSameComparison() {
        MAVRISK_RELEASE_RUN_ONLY(
            "the comparison of jsonHasTheDocumentedFields, then the store round trip of test_plan_design_store");
        QTemporaryDir dir;
        const QString target = dir.filePath("planned.json");
        const Run saved = runCli({kProject, "--modes", "M1,M3", "--save-results", target});
        QVERIFY2(saved.exitCode == 0, saved.err.constData());
        const Run printed = runCli({kProject, "--modes", "M1,M3", "--json", "-"});
        const json j = json::parse(printed.out.toStdString());
        const Project p = loadProject(target.toStdString());
        QVERIFY(p.design);
        QVERIFY(designIsCurrent(p));  // the planner block names the planned modes
        QCOMPARE(p.planner->modes, (std::vector<std::string>{"M1", "M3"}));
        const auto& runs = p.design->result.atComparison;
        QCOMPARE(runs.size(), j.at("planners").size());
        for (std::size_t i = 0; i < runs.size(); ++i) {
            QCOMPARE(runs[i].name, j.at("planners")[i].at("name").get<std::string>());
            QCOMPARE(runs[i].plan.eR_m, j.at("planners")[i].at("e_R").get<double>());
            QCOMPARE(runs[i].violations[1].pairs, j.at("planners")[i].at("violations").at("M3").at("pairs").get<int>());
        }
        QCOMPARE(*p.design->result.rip.tMin_s, j.at("at_minimum_time")[0].at("t_min").get<double>());
        // The source project is untouched.
        QVERIFY(!loadProject(kProject.toStdString()).design);
    }

    void fixedTimeAndPlannerChoice() {
        const Run r = runCli({kProject, "--modes", "M1", "--planner", "rip", "--time", "20", "--json", "-"});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        QCOMPARE(static_cast<int>(j.at("planners").size()), 1);
        QCOMPARE(j.at("planners")[0].at("time").get<double>(), 20.0);
        QVERIFY(j.at("planners")[0].at("t_min").is_null());
    }

    // --both-models runs the design on the other wrench model too; the side-by-side rows
    // are each design's own planner values (the exact one checked against a separate exact run).
    void bothModelsSideBySide() {
        MAVRISK_RELEASE_RUN_ONLY(
            "the exact-wrench planner runs in test_plan_flat_wrench, the comparison in jsonHasTheDocumentedFields");
        const QString moderate = sourceTreeFile("/projects/octo-viviani-3m.json");
        const QStringList common{moderate, "--modes", "M1", "--time", "19", "--json", "-"};
        const Run both = runCli(common + QStringList{"--both-models"});
        QVERIFY2(both.exitCode == 0, both.err.constData());
        const Run exact = runCli(common + QStringList{"--wrench-model", "exact"});
        QVERIFY2(exact.exitCode == 0, exact.err.constData());
        const json j = json::parse(both.out.toStdString());
        const json e = json::parse(exact.out.toStdString());
        QCOMPARE(j.at("wrench_model").get<std::string>(), std::string("linearised"));  // the primary
        const json& c = j.at("wrench_model_comparison");
        QCOMPARE(c.at("linearised").at("comparison_time").get<double>(), 19.0);
        QCOMPARE(c.at("exact").at("comparison_time").get<double>(), 19.0);
        QCOMPARE(c.at("planners").size(), j.at("planners").size());
        for (std::size_t i = 0; i < c.at("planners").size(); ++i) {
            const json& row = c.at("planners")[i];
            QCOMPARE(row.at("name"), j.at("planners")[i].at("name"));
            QCOMPARE(row.at("name"), e.at("planners")[i].at("name"));
            QCOMPARE(row.at("worst_margin").at("linearised_plan"), j.at("planners")[i].at("worst_margin"));
            QCOMPARE(row.at("worst_margin").at("exact_plan"), e.at("planners")[i].at("worst_margin"));
            QVERIFY(row.at("t_min").at("linearised").is_null());  // fixed time: nothing searched
            QVERIFY(row.at("time_cost").is_null());
        }
        // Not in the JSON without the option; the text output prints the table.
        QVERIFY(!json::parse(runCli(common).out.toStdString()).contains("wrench_model_comparison"));
        const Run text = runCli({moderate, "--modes", "M1", "--time", "19", "--both-models"});
        QVERIFY(text.out.contains("Both wrench models\n"));
        QVERIFY(text.out.contains("(the paper's; compared at 19.00 s)"));
        QVERIFY(text.out.contains("(flight-ready; at 19.00 s)"));
    }

    // The fixed-time result saved into the project itself loads back (it once stored a
    // minimum-time block of duration 0), and no other output may replace the project.
    void fixedTimeResultSavedIntoTheProjectLoads() {
        QTemporaryDir dir;
        const QString p = dir.filePath("p.json");
        QVERIFY(QFile::copy(kProject, p));
        const Run r = runCli({p, "--modes", "M1", "--time", "10", "--save-results", p});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const Project loaded = loadProject(p.toStdString());
        QVERIFY(loaded.design);
        QVERIFY(designIsCurrent(loaded));
        QCOMPARE(loaded.design->result.rip.plan.duration_s, 10.0);
        QVERIFY(!loaded.design->result.rip.searched);
        const Run again = runCli({p, "--modes", "M1", "--time", "10", "--json", p});
        QCOMPARE(again.exitCode, 1);
        QVERIFY2(again.err.contains("--json: '" + p.toUtf8() + "' is an input of this command"), again.err.constData());
        QVERIFY(loadProject(p.toStdString()).design);
    }

    void tablesFolderHoldsThePrintedTablesWithTheJsonNumbers() {
        QTemporaryDir dir;
        const QString tables = dir.filePath("tables");  // created by the command
        const Run r = runCli({kProject, "--modes", "M1,M2", "--time", "18", "--json", "-", "--tables", tables});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        for (const char* id : {"planner_violations", "planner_readiness", "rsp_comparison", "design_steps"}) {
            QVERIFY2(QFile::exists(tables + "/" + id + ".csv"), id);
            QVERIFY2(QFile::exists(tables + "/" + id + ".json"), id);
        }
        QVERIFY(!QFile::exists(tables + "/planner_minimum_times.csv"));  // fixed time: no searches
        std::ifstream in((tables + "/planner_violations.json").toStdString());
        const json v = json::parse(in);
        QCOMPARE(v.at("columns")[4].get<std::string>(), std::string("M1"));
        QCOMPARE(v.at("rows").size(), j.at("planners").size());
        for (std::size_t i = 0; i < v.at("rows").size(); ++i) {
            const json& row = v.at("rows")[i];
            const json& planner = j.at("planners")[i];
            QCOMPARE(row[0].get<std::string>(), planner.at("name").get<std::string>());
            QCOMPARE(row[2].get<double>(), planner.at("e_R").get<double>());
            QCOMPARE(row[4].get<int>(), planner.at("violations").at("M1").at("pairs").get<int>());
            QCOMPARE(row[5].get<int>(), planner.at("violations").at("M2").at("pairs").get<int>());
        }
        QFile csv(tables + "/planner_violations.csv");
        QVERIFY(csv.open(QIODevice::ReadOnly));
        QCOMPARE(csv.readLine().trimmed(), QByteArray("planner,feasible,e_R [m],e_ψ [rad],M1,M2"));
        // A folder that cannot be made: one line naming the option, exit 1.
        QFile blocker(dir.filePath("file"));
        QVERIFY(blocker.open(QIODevice::WriteOnly));
        blocker.close();
        const Run bad = runCli({kProject, "--modes", "M1", "--time", "18", "--tables", dir.filePath("file")});
        QCOMPARE(bad.exitCode, 1);
        QVERIFY2(bad.err.contains("--tables"), bad.err.constData());
    }

    void tablesAndCsv() {
        const Run t = runCli({kProject, "--modes", "M1", "--time", "18"});
        QVERIFY2(t.exitCode == 0, t.err.constData());
        QVERIFY(t.out.contains("At comparison time (Tables 9, 11, 13)"));
        QVERIFY(t.out.contains("All planners at the comparison time T = 18.00 s"));
        QVERIFY(t.out.contains("Fault readiness"));
        const Run c = runCli({kProject, "--modes", "M1", "--time", "18", "--csv", "-"});
        QCOMPARE(c.exitCode, 0);
        const QList<QByteArray> lines = c.out.trimmed().split('\n');
        QCOMPARE(lines[0], QByteArray("planner,time,t,x,y,z,psi,T,tau_x,tau_y,tau_z,margin_M1"));
        QCOMPARE(lines.size(), 1 + 4 * 210);
    }

    void planInTheAir() {
        const QString moderate = sourceTreeFile("/projects/octo-moderate.json");
        const QStringList common{moderate, "--modes",        "M1",   "--planner", "rip", "--time",
                                 "24",     "--wrench-model", "exact"};
        const Run vac = runCli(common + QStringList{"--json", "-"});
        QVERIFY2(vac.exitCode == 0, vac.err.constData());
        const Run air = runCli(common + QStringList{"--aerodynamics", "on", "--design-wind", "5,0,0", "--design-wind",
                                                    "0,-5,0", "--json", "-"});
        QVERIFY2(air.exitCode == 0, air.err.constData());
        const json jv = json::parse(vac.out.toStdString()), ja = json::parse(air.out.toStdString());
        QVERIFY(!jv.contains("aerodynamics"));
        QCOMPARE(ja.at("aerodynamics").at("air_density").get<double>(), 1.225);
        QCOMPARE(ja.at("aerodynamics").at("design_winds"), json::parse("[[5.0, 0.0, 0.0], [0.0, -5.0, 0.0]]"));
        QVERIFY(QString::fromStdString(ja.at("steps")[0].get<std::string>()).contains("with drag (air density 1.225"));
        // The air changes the exact wrench the plan is certified on (rotor drag at 5 m/s: ~1 N of a
        // ~25 N thrust, so the tilt and the torques move).
        const json& sv = jv.at("planners")[0].at("samples");
        const json& sa = ja.at("planners")[0].at("samples");
        QCOMPARE(sv.size(), sa.size());
        double largest = 0;
        for (std::size_t k = 0; k < sv.size(); ++k)
            for (int i = 0; i < 4; ++i)
                largest = std::max(largest, std::abs(sv[k].at("wrench_exact")[i].get<double>() -
                                                     sa[k].at("wrench_exact")[i].get<double>()));
        QVERIFY2(largest > 1e-3, qPrintable(QString::number(largest)));
        // Stored: the planner block and the stored design say it was planned in the air.
        QTemporaryDir dir;
        const QString saved = dir.filePath("air.json");
        const Run s = runCli(common + QStringList{"--design-wind", "0,3,0", "--save-results", saved});
        QVERIFY2(s.exitCode == 0, s.err.constData());
        std::ifstream in(saved.toStdString());
        const json p = json::parse(in);
        QCOMPARE(p.at("planner").at("aerodynamics"), json(true));
        QCOMPARE(p.at("planner").at("design_winds"), json::parse("[[0.0, 3.0, 0.0]]"));
        QCOMPARE(p.at("results").at("design").at("result").at("aerodynamics").at("design_winds"),
                 json::parse("[[0.0, 3.0, 0.0]]"));
        const Project loaded = loadProject(saved.toStdString());
        QVERIFY(loaded.design);
        QVERIFY(loaded.design->result.aerodynamics.enabled);
        QCOMPARE(loaded.design->result.aerodynamics.designWinds_mps.size(), std::size_t(1));
    }

    void badAirExitsOneAndWritesNothing_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("planner");  // a planner block edit: key=value (JSON)
        QTest::addColumn<QString>("message");
        QTest::newRow("aerodynamics maybe") << QStringList{"--aerodynamics", "maybe"} << ""
                                            << "--aerodynamics: must be on or off, got 'maybe'";
        QTest::newRow("wind above 50") << QStringList{"--design-wind", "40,40,0"} << ""
                                       << "--design-wind: must be at most 50 m/s in magnitude";
        QTest::newRow("wind NaN") << QStringList{"--design-wind", "nan,0,0"} << ""
                                  << "--design-wind: needs three numbers VX,VY,VZ";
        QTest::newRow("wind two numbers") << QStringList{"--design-wind", "1,2"} << ""
                                          << "--design-wind: needs three numbers VX,VY,VZ";
        QTest::newRow("off with a wind") << QStringList{"--aerodynamics", "off", "--design-wind", "1,0,0"} << ""
                                         << "--aerodynamics: off is the vacuum: it excludes --design-wind";
        QTest::newRow("negative density") << QStringList{} << "air_density=-1"
                                          << "planner.air_density: must be between 0.01 and 2 kg/m^3, got -1";
        QTest::newRow("block wind above 50") << QStringList{} << "design_winds=[[0, 0, 70]]"
                                             << "planner.design_winds[0]: must be at most 50 m/s";
        QTest::newRow("block wind not a list") << QStringList{} << "design_winds=[1, 2, 3]"
                                               << "planner.design_winds[0]";
    }
    void badAirExitsOneAndWritesNothing() {
        QFETCH(QStringList, args);
        QFETCH(QString, planner);
        QFETCH(QString, message);
        QTemporaryDir dir;
        QString project = sourceTreeFile("/projects/octo-moderate.json");
        if (!planner.isEmpty()) {
            std::ifstream in(project.toStdString());
            json j = json::parse(in);
            const QStringList kv = planner.split('=');
            j["planner"]["aerodynamics"] = true;
            j["planner"][kv[0].toStdString()] = json::parse(kv[1].toStdString());
            project = dir.filePath("p.json");
            std::ofstream(project.toStdString()) << j.dump();
        }
        const QString out = dir.filePath("out.json");
        const Run r =
            runCli(QStringList{project, "--modes", "M1", "--planner", "rip", "--time", "24", "--json", out} + args);
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(message.toUtf8()), r.err.constData());
        QCOMPARE(r.err.trimmed().count('\n'), 0);
        QVERIFY(!QFile::exists(out));
    }

    void usageErrors_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("code");
        QTest::newRow("no project") << QStringList{} << 2;
        QTest::newRow("bad planner") << QStringList{kProject, "--planner", "fast"} << 2;
        QTest::newRow("bad time") << QStringList{kProject, "--time", "-3"} << 2;
        QTest::newRow("time and min-time") << QStringList{kProject, "--time", "3", "--min-time"} << 2;
        QTest::newRow("bad mode") << QStringList{kProject, "--modes", "M9"} << 1;
        QTest::newRow("missing file") << QStringList{"/nonexistent.json"} << 1;
    }
    void usageErrors() {
        QFETCH(QStringList, args);
        QFETCH(int, code);
        const Run r = runCli(args);
        QCOMPARE(r.exitCode, code);
        QVERIFY(!r.err.isEmpty());
    }
};

QTEST_APPLESS_MAIN(TestPlanCli)
#include "test_plan_cli.moc"
