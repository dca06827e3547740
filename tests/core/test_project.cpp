// Project files: round trips, atomic saving, and every kind of bad input named by field.
#include <QDir>
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>

#include "core/analysis/actuation.h"
#include "core/base/errors.h"
#include "core/project/project.h"

#include <nlohmann/json.hpp>
#include "tests/test_paths.h"

using namespace test_paths;

using namespace mavrisk;

namespace {

std::string octoText() { return projectToJsonText(projectFromPreset(*findPreset("octo-ppnnppnn"))); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    if (pos == std::string::npos) throw std::runtime_error("test fixture: '" + from + "' not found");
    return text.replace(pos, from.size(), to);
}

}  // namespace

class TestProject : public QObject {
    Q_OBJECT
private slots:
    void roundTripIsExact() {
        for (const Preset& p : paperPresets()) {
            const Project a = projectFromPreset(p);
            const Project b = projectFromJsonText(projectToJsonText(a));
            QCOMPARE(b.name, a.name);
            QCOMPARE(b.airframe.rotorCount(), a.airframe.rotorCount());
            QCOMPARE(b.airframe.mass_kg, a.airframe.mass_kg);
            QCOMPARE(b.airframe.rotorInertia_kgm2, a.airframe.rotorInertia_kgm2);
            for (int i = 0; i < a.airframe.rotorCount(); ++i) {
                QCOMPARE(b.airframe.rotors[i].position_m, a.airframe.rotors[i].position_m);  // bit for bit
                QCOMPARE(b.airframe.rotors[i].spin, a.airframe.rotors[i].spin);
                QCOMPARE(b.airframe.rotors[i].thrustCoefficient, a.airframe.rotors[i].thrustCoefficient);
            }
            QCOMPARE(projectToJsonText(b), projectToJsonText(a));
        }
    }

    // The model structs compare with defaulted operator== (the studio's undo and staleness checks):
    // every bundled project's blocks survive save and load equal, and a change of any one field is seen.
    void blocksCompareEqualAfterRoundTrip() {
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            const Project a = loadProject(entry.path());
            const Project b = projectFromJsonText(projectToJsonText(a));
            QVERIFY2(b.airframe == a.airframe, entry.path().c_str());
            QVERIFY2(b.mission == a.mission, entry.path().c_str());
            QVERIFY2(b.planner == a.planner, entry.path().c_str());
            QVERIFY2(b.simulation == a.simulation, entry.path().c_str());
        }
    }

    void changeOfOneFieldIsUnequal() {
        const Project base = loadProject(sourceTreePath("/projects/octo-moderate.json"));
        QVERIFY(base.mission && base.planner);
        auto differs = [&](auto edit) {
            Project p = base;
            edit(p);
            return !(p.airframe == base.airframe && p.mission == base.mission && p.planner == base.planner &&
                     p.simulation == base.simulation);
        };
        QVERIFY(!differs([](Project&) {}));
        QVERIFY(differs([](Project& p) { p.airframe.rotors[7].position_m.z() += 1e-12; }));
        QVERIFY(differs([](Project& p) {
            p.airframe.rotors[3].spin = p.airframe.rotors[3].spin == Spin::CW ? Spin::CCW : Spin::CW;
        }));
        QVERIFY(differs([](Project& p) { p.airframe.inertia_kgm2.y() *= 2; }));
        QVERIFY(differs([](Project& p) { p.mission->mission.waypoints[2].time_s = 1.5; }));
        QVERIFY(differs([](Project& p) { p.mission->mission.bounds.qddotMax[1] = 3; }));
        QVERIFY(differs([](Project& p) { p.planner->settings.scp.maxIterations += 1; }));
        QVERIFY(differs([](Project& p) { p.planner->modes.push_back("M1"); }));
        QVERIFY(differs([](Project& p) { p.simulation = sim::SimulationSetup{}; }));
        QVERIFY(differs([](Project& p) {
            if (!p.simulation) p.simulation = sim::SimulationSetup{};
            p.simulation->settings.faults.push_back({4.0, 2, 0.0, sim::FaultKind::Stopped});
        }));
    }

    void bundledProjectsLoad() {
        for (const char* id : {"quad-pnpn", "hexa-pnpnpn", "hexa-ppnnpn", "octo-pnpnpnpn", "octo-ppnnppnn"}) {
            const Project p = loadProject(sourceTreePath("/projects/") + id + ".json");
            QCOMPARE(p.airframe.rotorCount(), makeSymmetricAirframe(findPreset(id)->spec).rotorCount());
        }
    }

    void issueExampleShapeLoads() {
        // The shape docs/project-format.md documents, with P/N spin letters accepted as aliases, axis and capacity
        // optional.
        const std::string text = R"({"format": "mavrisk-project", "version": 1, "name": "Two rotors",
          "airframe": {"name": "T", "mass": 0.5, "inertia": [0.01, 0.01, 0.02],
            "rotors": [{"position": [0, 0.2, 0], "spin": "P", "thrust_coefficient": 8e-6, "drag_coefficient": 1e-7, "omega_max": 900},
                       {"position": [0, -0.2, 0], "axis": [0, 0, 1], "spin": "CW", "thrust_coefficient": 8e-6,
                        "drag_coefficient": 1e-7, "omega_max": 900, "capacity": 0.5}]}})";
        const Project p = projectFromJsonText(text);
        QCOMPARE(p.airframe.gravity_mps2, 9.81);
        QCOMPARE(p.airframe.rotors[0].spin, Spin::CCW);
        QCOMPARE(p.airframe.rotors[1].capacity, 0.5);
    }

    // A coaxial pair (same x, y, different z) is a valid airframe; the lower rotor's efficiency is
    // saved, loaded back and scales its thrust column, not its drag torque.
    void coaxialPairAndItsEfficiency() {
        Project p = projectFromJsonText(octoText(), "octo.json");
        const Airframe single = p.airframe;
        Rotor lower = p.airframe.rotors[0];
        lower.position_m.z() = -0.08;
        lower.spin = Spin::CW;
        lower.coaxialEfficiency = 0.8;
        p.airframe.rotors.push_back(lower);
        const std::string text = projectToJsonText(p);
        QVERIFY(text.find("\"coaxial_efficiency\": 0.8") != std::string::npos);
        QCOMPARE(QString::fromStdString(text).count("coaxial_efficiency"), 1);  // written only where it is not 1
        const Project back = projectFromJsonText(text, "coaxial.json");
        QCOMPARE(back.airframe.rotors[8].coaxialEfficiency, 0.8);
        const ActuationMatrix A = actuationMatrix(back.airframe);
        const double b = single.rotors[0].thrustCoefficient, d = single.rotors[0].dragCoefficient;
        QCOMPARE(A(0, 8), 0.8 * b);
        QCOMPARE(A(1, 8), 0.8 * A(1, 0));
        QCOMPARE(A(3, 8), d);  // CW: +d about z, the drag torque kept
        QCOMPARE(A(3, 0), -d);
    }

    void badInputNamesTheField_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("expected");  // part of the message
        const nlohmann::json ok = nlohmann::json::parse(octoText());
        // The bundled octocopter with one value at a JSON pointer replaced (or removed if null).
        auto with = [&](const char* pointer, const char* value) {
            nlohmann::json j = ok;
            const nlohmann::json::json_pointer ptr(pointer);
            if (std::string(value) == "<remove>")
                j[ptr.parent_pointer()].erase(ptr.back());
            else
                j[ptr] = nlohmann::json::parse(value);
            return QString::fromStdString(j.dump());
        };
        QTest::newRow("not json") << "{\"format\": "
                                  << "not valid JSON";
        QTest::newRow("nan literal") << QString::fromStdString(replaced(ok.dump(), "\"mass\":1.8", "\"mass\":NaN"))
                                     << "not valid JSON";
        QTest::newRow("array root") << "[1, 2]"
                                    << "JSON object";
        QTest::newRow("wrong format") << with("/format", "\"other\"") << "format";
        QTest::newRow("future version") << with("/version", "7") << "version 7 is not supported";
        QTest::newRow("version string") << with("/version", "\"1\"") << "version: must be an integer";
        QTest::newRow("missing airframe") << with("/airframe", "<remove>") << "airframe: is missing";
        QTest::newRow("missing mass") << with("/airframe/mass", "<remove>") << "airframe.mass: is missing";
        QTest::newRow("negative mass") << with("/airframe/mass", "-1.8") << "airframe.mass: must be positive";
        QTest::newRow("zero mass") << with("/airframe/mass", "0") << "airframe.mass: must be positive";
        QTest::newRow("mass as string") << with("/airframe/mass", "\"heavy\"") << "airframe.mass: must be a number";
        QTest::newRow("zero b") << with("/airframe/rotors/0/thrust_coefficient", "0")
                                << "airframe.rotors[0].thrust_coefficient: must be positive";
        QTest::newRow("negative d") << with("/airframe/rotors/2/drag_coefficient", "-1e-7")
                                    << "airframe.rotors[2].drag_coefficient: must be a finite number >= 0";
        QTest::newRow("zero coaxial efficiency")
            << with("/airframe/rotors/4/coaxial_efficiency", "0")
            << "airframe.rotors[4].coaxial_efficiency: must be in (0, 1] (the share of its thrust a rotor keeps in "
               "another's downwash), got 0";
        QTest::newRow("coaxial efficiency above 1") << with("/airframe/rotors/4/coaxial_efficiency", "1.2")
                                                    << "airframe.rotors[4].coaxial_efficiency: must be in (0, 1]";
        QTest::newRow("zero omega_max") << with("/airframe/rotors/7/omega_max", "0")
                                        << "airframe.rotors[7].omega_max: must be positive";
        QTest::newRow("capacity above 1")
            << with("/airframe/rotors/0/capacity", "1.5") << "airframe.rotors[0].capacity: must be in [0, 1]";
        QTest::newRow("zero axis") << with("/airframe/rotors/3/axis", "[0, 0, 0]")
                                   << "airframe.rotors[3].axis: has zero length";
        QTest::newRow("empty rotors") << with("/airframe/rotors", "[]")
                                      << "airframe.rotors: the airframe has no rotors";
        QTest::newRow("rotors not array") << with("/airframe/rotors", "{}") << "airframe.rotors: must be an array";
        QTest::newRow("bad spin") << with("/airframe/rotors/0/spin", "\"left\"") << "airframe.rotors[0].spin";
        QTest::newRow("position of 2") << with("/airframe/rotors/1/position", "[0, 1]")
                                       << "airframe.rotors[1].position: must be an array of 3 numbers";
        QTest::newRow("inertia of 2") << with("/airframe/inertia", "[1, 2]")
                                      << "airframe.inertia: must be an array of 3 numbers";
        QTest::newRow("negative inertia")
            << with("/airframe/inertia", "[0.04, -0.04, 0.07]") << "airframe.inertia[1]: must be positive";
        QTest::newRow("unknown key") << with("/airframe/gravty", "1") << "airframe.gravty: is not a known field";
        QTest::newRow("coincident rotors") << with("/airframe/rotors/1/position", "[0, 0.211, 0]")
                                           << "airframe.rotors[1].position: coincides with rotor 1 (M1); coaxial "
                                              "rotors share x and y and differ in z";
    }
    void badInputNamesTheField() {
        QFETCH(QString, text);
        QFETCH(QString, expected);
        try {
            projectFromJsonText(text.toStdString(), "bad.json");
            QFAIL("accepted a bad project");
        } catch (const Error& e) {
            const QString msg = QString::fromUtf8(e.what());
            QVERIFY2(msg.startsWith("bad.json"), qPrintable(msg));
            QVERIFY2(msg.contains(expected), qPrintable(msg));
        }
    }

    // Atomic outputs: the files of one batch are committed together or not at all; nothing staged is
    // left behind when the batch is dropped.
    void batchCommitsAllOrNothing() {
        QTemporaryDir dir;
        const std::filesystem::path a = dir.filePath("a.json").toStdString(), b = dir.filePath("b.csv").toStdString();
        auto entries = [&] { return QDir(dir.path()).entryList(QDir::Files | QDir::Hidden); };
        {
            AtomicFileBatch batch;
            batch.stage(a, "first\n");
            QCOMPARE(entries().size(), 1);  // the temporary file only
            QVERIFY(!std::filesystem::exists(a));
            QVERIFY_THROWS_EXCEPTION(FileError, batch.stage(dir.path().toStdString(), "a folder"));
            QVERIFY_THROWS_EXCEPTION(FileError, batch.stage(a, "the same target twice"));
        }  // dropped before commit
        QCOMPARE(entries(), QStringList());
        {
            AtomicFileBatch batch;
            batch.stage(a, "first\n");
            batch.stage(b, "second\n");
            QVERIFY(!std::filesystem::exists(a) && !std::filesystem::exists(b));
            batch.commit();
        }
        QCOMPARE(entries(), (QStringList{"a.json", "b.csv"}));
        std::ifstream in(b);
        std::string line;
        std::getline(in, line);
        QCOMPARE(line, std::string("second"));
        QVERIFY(sameFile(a, dir.filePath("./a.json").toStdString()));
        QVERIFY(!sameFile(a, b));
    }

    void saveIsAtomic() {
        QTemporaryDir dir;
        const std::filesystem::path target = dir.filePath("p.json").toStdString();
        const Project p = projectFromPreset(*findPreset("quad-pnpn"));
        saveProject(p, target);
        const std::string before = projectToJsonText(p);
        // A project that fails validation is refused and leaves the existing file untouched.
        Project bad = p;
        bad.airframe.mass_kg = -1;
        QVERIFY_THROWS_EXCEPTION(ValidationError, saveProject(bad, target));
        std::ifstream in(target);
        const std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        QCOMPARE(after, before);
        // No temporary files are left beside it.
        int files = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir.path().toStdString()))
            files += e.is_regular_file();
        QCOMPARE(files, 1);
        // An unwritable target is a FileError and writes nothing.
        QVERIFY_THROWS_EXCEPTION(FileError, saveProject(p, dir.filePath("missing/dir/p.json").toStdString()));
        QVERIFY_THROWS_EXCEPTION(FileError, loadProject(dir.filePath("nothing.json").toStdString()));
    }
};

QTEST_APPLESS_MAIN(TestProject)
#include "test_project.moc"
