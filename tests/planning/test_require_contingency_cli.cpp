// `mavrisk plan --require-contingency`: the documented JSON fields of a small run, refusals that name
// the option and write nothing, and the planner block's require_contingency read back from a file.
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "core/base/errors.h"
#include "core/project/project.h"
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace test_paths;
using nlohmann::json;

namespace {

using test_cli::Run;
Run runPlan(const QStringList& args) { return test_cli::runCli(QStringList{"plan"} + args, {.timeout_ms = 300000}); }

// The moderate mission with 80 samples and the time search from 16 s (its minimum times are near
// 18.5 s), RIP and RSP only: a contingency-ready design of a few trees in seconds.
QString smallProject(const QTemporaryDir& dir) {
    Project p = loadProject(sourceTreePath("/projects/octo-viviani-3m.json"));
    p.planner->settings.samples = 80;
    p.planner->settings.timeSearch.min_s = 16;
    const QString path = dir.filePath("small.json");
    saveProject(p, path.toStdString());
    return path;
}

}  // namespace

class TestRequireContingencyCli : public QObject {
    Q_OBJECT
private slots:
    void smallRunHasTheDocumentedFields() {
        QTemporaryDir dir;
        const QString saved = dir.filePath("saved.json");
        const Run r =
            runPlan({smallProject(dir), "--modes", "M1", "--planner", "rsp", "--require-contingency",
                     "--contingency-step", "4", "--detection", "ideal", "--json", "-", "--save-results", saved});
        QVERIFY2(r.exitCode == 0, r.err.constData());
        const json j = json::parse(r.out.toStdString());
        int searched = 0;
        for (const json& run : j.at("at_minimum_time")) {
            const std::string name = run.at("name").get<std::string>();
            QVERIFY2(name == "RIP" || name == "RSP", name.c_str());
            const json& c = run.at("contingency");
            QCOMPARE(c.at("status").get<std::string>(), std::string("ready"));
            QCOMPARE(c.at("t_min").get<double>(), run.at("t_min").get<double>());
            QVERIFY(c.at("t_min").get<double>() >= c.at("t_min_plain").get<double>());
            QCOMPARE(c.at("cost").get<double>(), c.at("t_min").get<double>() - c.at("t_min_plain").get<double>());
            QCOMPARE(c.at("trees").get<int>(), static_cast<int>(c.at("tried").size()));
            QVERIFY(c.at("tried").back().at("complete").get<bool>() || c.at("tried").size() > 1);
            QCOMPARE(c.at("step").get<double>(), 4.0);
            QCOMPARE(c.at("detection").get<std::string>(), std::string("ideal"));
            QCOMPARE(c.at("detection_delay").get<double>(), 0.0);
            ++searched;
        }
        QCOMPARE(searched, 2);
        // The options are written into the planner block, so the stored result describes its inputs.
        const Project p = loadProject(saved.toStdString());
        QVERIFY(p.planner && p.planner->requireContingency);
        QVERIFY(p.planner->requireContingency->enabled);
        QCOMPARE(p.planner->requireContingency->step_s, 4.0);
        QCOMPARE(p.planner->requireContingency->detection, std::string("ideal"));
        QVERIFY(designIsCurrent(p));
        QVERIFY(p.design->result.rip.contingency);
        QCOMPARE(p.design->result.rip.contingency->tMin_s,
                 std::optional<double>(j.at("at_minimum_time")[0].at("contingency").at("t_min").get<double>()));
    }

    void badInputNamesTheOptionAndWritesNothing() {
        QTemporaryDir dir;
        const QString project = sourceTreeFile("/projects/octo-viviani-3m.json");
        const QString out = dir.filePath("never.json");
        struct Case {
            QStringList args;
            const char* message;
            int exitCode;
        };
        const QList<Case> cases = {
            {{"--require-contingency", "--contingency-step", "0"}, "--contingency-step", 1},
            {{"--require-contingency", "--contingency-step", "-0.5"}, "--contingency-step", 1},
            {{"--require-contingency", "--contingency-step", "x"}, "--contingency-step", 2},
            {{"--require-contingency", "--detection-delay", "-1"}, "--detection-delay", 1},
            {{"--require-contingency", "--detection", "delay:-2"}, "--detection", 1},
            {{"--require-contingency", "--detection", "estimate"}, "--detection", 1},
            {{"--require-contingency", "--branches", "sideways"}, "--branches", 1},
            {{"--require-contingency", "--contingency-tolerance", "0"}, "--contingency-tolerance", 1},
            {{"--contingency-step", "1"}, "--require-contingency", 2},
            {{"--require-contingency", "--time", "20"}, "--time", 2},
        };
        for (const Case& c : cases) {
            const Run r = runPlan(QStringList{project, "--json", out} + c.args);
            QVERIFY2(r.exitCode == c.exitCode, qPrintable(c.args.join(' ') + ": " + QString::number(r.exitCode) + " " +
                                                          QString::fromUtf8(r.err)));
            QVERIFY2(r.err.contains(c.message), r.err.constData());
            QCOMPARE(r.err.trimmed().count('\n'), 0);  // one line
            QVERIFY(!QFile::exists(out));
        }
    }

    // The planner block keeps the setting key by key and reads it back; bad values name the field.
    void theProjectKeepsTheSetting() {
        Project p = loadProject(sourceTreePath("/projects/octo-viviani-3m.json"));
        planning::ContingencyRequirementBlock b;
        b.enabled = true;
        b.step_s = 0.5;
        b.detection = "delay:0.3";
        b.detectionDelay_s = 0.4;
        b.tolerance_s = 0.2;
        b.branch.tryContinue = false;
        b.branch.stopMaxDuration_s = 6;
        b.branch.continuePace = planning::ContinuePace::Schedule;
        b.branch.stopStretch = 1.5;
        p.planner->requireContingency = b;
        const std::string text = projectToJsonText(p);
        const Project back = projectFromJsonText(text);
        QVERIFY(back.planner && back.planner->requireContingency);
        QVERIFY(*back.planner->requireContingency == b);
        QVERIFY(*back.planner == *p.planner);
        // Absent when never set: a project without it saves as before.
        Project plain = loadProject(sourceTreePath("/projects/octo-viviani-3m.json"));
        QVERIFY(projectToJsonText(plain).find("require_contingency") == std::string::npos);

        struct Bad {
            const char* key;
            json value;
            std::string field;
        };
        const QList<Bad> bad = {
            {"step", 0, "planner.require_contingency.step"},
            {"step", "1", "planner.require_contingency.step"},
            {"detection_delay", -1, "planner.require_contingency.detection_delay"},
            {"detection", "sometimes", "planner.require_contingency.detection"},
            {"tolerance", -2, "planner.require_contingency.tolerance"},
            {"branches", "left", "planner.require_contingency.branches"},
            {"continue_pace", "fast", "planner.require_contingency.continue_pace"},
            {"stop_stretch", 0.9, "planner.require_contingency.stop_stretch"},
            {"colour", "blue", "planner.require_contingency.colour"},
        };
        for (const Bad& c : bad) {
            json j = json::parse(text);
            j["planner"]["require_contingency"][c.key] = c.value;
            try {
                (void)projectFromJsonText(j.dump());
                QFAIL(c.key);
            } catch (const ValidationError& e) {
                QVERIFY2(e.field() == c.field, e.what());
            }
        }
    }
};

QTEST_GUILESS_MAIN(TestRequireContingencyCli)
#include "test_require_contingency_cli.moc"
