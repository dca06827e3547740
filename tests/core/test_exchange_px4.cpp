// PX4 control-allocation geometry in and out: round trips on every bundled project, PX4's own
// quad X / hex X / octo X airframes read back with the expected spins and matrix, bad input.
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/analysis/actuation.h"
#include "core/exchange/ardupilot.h"
#include "core/exchange/px4.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::exchange;

namespace {

std::string dataFile(const std::string& name) {
    std::ifstream in(sourceTreePath("/tests/core/data/px4/") + name, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

double relativeDifference(const ActuationMatrix& a, const ActuationMatrix& b) {
    return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

ImportSettings settingsOf(const Airframe& a) {
    ImportSettings s;
    s.name = a.name;
    s.mass_kg = a.mass_kg;
    s.inertia_kgm2 = a.inertia_kgm2;
    s.omegaMax_radps = a.rotors[0].omegaMax_radps;
    return s;
}

// PX4's ActuatorEffectivenessRotors, written out from its source for the cross-check: in FRD,
// thrust = CT a, moment = CT p x a - CT KM a, per unit normalised command squared.
Eigen::Matrix<double, 6, Eigen::Dynamic> px4Effectiveness(const std::string& script) {
    std::map<std::string, double> p;
    std::istringstream in(script);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream w(line);
        std::string a, b, name;
        double v;
        if (w >> a >> b >> name >> v && a == "param") p[name] = v;
    }
    auto get = [&](int i, const char* f, double fallback) {
        const auto it = p.find("CA_ROTOR" + std::to_string(i) + "_" + f);
        return it == p.end() ? fallback : it->second;
    };
    const int n = static_cast<int>(p.at("CA_ROTOR_COUNT"));
    Eigen::Matrix<double, 6, Eigen::Dynamic> E(6, n);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d pos(get(i, "PX", 0), get(i, "PY", 0), get(i, "PZ", 0));
        const Eigen::Vector3d axis = Eigen::Vector3d(get(i, "AX", 0), get(i, "AY", 0), get(i, "AZ", -1)).normalized();
        const double ct = get(i, "CT", 6.5), km = get(i, "KM", 0.05);
        E.block<3, 1>(0, i) = ct * pos.cross(axis) - ct * km * axis;
        E.block<3, 1>(3, i) = ct * axis;
    }
    return E;
}

// The project's u = [T, tau] (x forward, y left, z up) from PX4's FRD effectiveness and omega_max:
// T = -F_z, tau = diag(1, -1, -1) M, divided by omega_max^2 (u = omega / omega_max).
ActuationMatrix fromPx4Effectiveness(const Eigen::Matrix<double, 6, Eigen::Dynamic>& E, double omegaMax) {
    ActuationMatrix A(4, E.cols());
    A.row(0) = -E.row(5);
    A.row(1) = E.row(0);
    A.row(2) = -E.row(1);
    A.row(3) = -E.row(2);
    return A / (omegaMax * omegaMax);
}

void expectRejected(const std::string& text, const std::string& message) {
    try {
        importPx4(text, "bad.params", ImportSettings{});
    } catch (const ValidationError& e) {
        QCOMPARE(QString::fromStdString(e.what()), QString::fromStdString(message));
        return;
    }
    QFAIL(("accepted: " + message).c_str());
}

// `text` with its first `from` replaced by `to` (the test's own typo in a real file's form).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos) qFatal("'%s' is not in the text", from.c_str());
    return text.replace(at, from.size(), to);
}

bool hasNote(const ImportResult& r, const std::string& note) {
    return std::find(r.notes.begin(), r.notes.end(), note) != r.notes.end();
}

}  // namespace

class TestExchangePx4 : public QObject {
    Q_OBJECT
private slots:
    void roundTripOfEveryBundledProject() {
        int projects = 0;
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            if (entry.path().extension() != ".json") continue;
            const Airframe original = loadProject(entry.path()).airframe;
            for (Px4Format format : {Px4Format::QgcParameterFile, Px4Format::ParamScript}) {
                const ImportResult back = importPx4(exportPx4(original, format), "x", settingsOf(original));
                QCOMPARE(back.format,
                         std::string(format == Px4Format::ParamScript ? "param-script" : "qgc-parameter-file"));
                QCOMPARE(back.airframe.rotorCount(), original.rotorCount());
                QVERIFY2(relativeDifference(actuationMatrix(original), actuationMatrix(back.airframe)) <= 1e-12,
                         entry.path().c_str());
                for (int i = 0; i < original.rotorCount(); ++i) {
                    QCOMPARE(back.airframe.rotors[i].spin, original.rotors[i].spin);
                    QVERIFY((back.airframe.rotors[i].position_m - original.rotors[i].position_m).norm() <= 1e-15);
                    QCOMPARE(back.airframe.rotors[i].omegaMax_radps, original.rotors[i].omegaMax_radps);
                }
                QCOMPARE(back.airframe.mass_kg, original.mass_kg);
            }
            ++projects;
        }
        QCOMPARE(projects, 7);  // the seven bundled projects
    }

    void aNameOnSeveralLinesStaysInItsComment() {
        Airframe a = loadProject(sourceTreePath("/projects/quad-pnpn.json")).airframe;
        a.name = "quad\n1\t1\tCA_ROTOR_COUNT\t9\t6";
        const ImportResult back = importPx4(exportPx4(a, Px4Format::QgcParameterFile), "x", settingsOf(a));
        QCOMPARE(back.airframe.rotorCount(), 4);
    }

    void roundTripOfACantedFrameWithUnequalRotors() {
        // Tilted axes, rotors off the plane and unequal b, d: the axis maps like a position.
        Airframe a = loadProject(sourceTreePath("/projects/hexa-ppnnpn.json")).airframe;
        for (int i = 0; i < a.rotorCount(); ++i) {
            const double cant = (i % 2 ? -1 : 1) * 0.5;
            const Eigen::Vector3d radial = a.rotors[i].position_m.normalized();
            a.rotors[i].axis =
                std::cos(cant) * Eigen::Vector3d::UnitZ() + std::sin(cant) * radial.cross(Eigen::Vector3d::UnitZ());
            a.rotors[i].position_m.z() = 0.01 * i;
            a.rotors[i].thrustCoefficient *= 1 + 0.1 * i;
            a.rotors[i].dragCoefficient *= 1 - 0.05 * i;
        }
        const ImportResult back = importPx4(exportPx4(a, Px4Format::ParamScript), "x", settingsOf(a));
        QVERIFY(relativeDifference(actuationMatrix(a), actuationMatrix(back.airframe)) <= 1e-12);
        // The export read with PX4's own effectiveness formula gives the project's matrix too.
        const ActuationMatrix viaPx4 =
            fromPx4Effectiveness(px4Effectiveness(exportPx4(a, Px4Format::ParamScript)), 874);
        QVERIFY(relativeDifference(actuationMatrix(a), viaPx4) <= 1e-12);
    }

    void px4QuadHexOctoXGiveTheirSpinsAndMatrix_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("spins");      // rotor 0.. : P = CCW, N = CW
        QTest::addColumn<QVector<double>>("A");  // columns [T, tau_x, tau_y, tau_z] in units of b (d = 0.05 b)
        QTest::newRow("quad X") << "quad_x.sh"
                                << "PPNN" << QVector<double>{1, -0.15, -0.15, -0.05, 1, 0.15,  0.15, -0.05,
                                                             1, 0.15,  -0.15, 0.05,  1, -0.15, 0.15, 0.05};
        QTest::newRow("hex X") << "hexa_x.sh"
                               << "NPNPPN"
                               << QVector<double>{1, -0.5,  0,    0.05,  1, 0.5,   0,     -0.05, 1, 0.25, -0.43, 0.05,
                                                  1, -0.25, 0.43, -0.05, 1, -0.25, -0.43, -0.05, 1, 0.25, 0.43,  0.05};
        QTest::newRow("octo X") << "octo_x.sh"
                                << "NNPPPPNN" << QVector<double>{1, -0.19, -0.46, 0.05,  1, 0.19,  0.46, 0.05,
                                                                 1, -0.46, -0.19, -0.05, 1, -0.19, 0.46, -0.05,
                                                                 1, 0.19,  -0.46, -0.05, 1, 0.46,  0.19, -0.05,
                                                                 1, 0.46,  -0.19, 0.05,  1, -0.46, 0.19, 0.05};
    }
    void px4QuadHexOctoXGiveTheirSpinsAndMatrix() {
        QFETCH(QString, file);
        QFETCH(QString, spins);
        QFETCH(QVector<double>, A);
        const std::string script = dataFile(file.toStdString());
        ImportSettings s;
        s.omegaMax_radps = 1000;
        const ImportResult r = importPx4(script, file.toStdString(), s);
        QCOMPARE(r.format, std::string("param-script"));
        const int n = r.airframe.rotorCount();
        QCOMPARE(n, spins.size());
        const double b = 6.5 / 1e6;  // PX4's default CT over omega_max^2
        ActuationMatrix expected(4, n);
        for (int i = 0; i < n; ++i) {
            QCOMPARE(r.airframe.rotors[i].spin, spins[i] == 'P' ? Spin::CCW : Spin::CW);
            for (int k = 0; k < 4; ++k) expected(k, i) = b * A[4 * i + k];
        }
        QVERIFY(relativeDifference(expected, actuationMatrix(r.airframe)) <= 1e-15);
        QVERIFY(relativeDifference(fromPx4Effectiveness(px4Effectiveness(script), 1000), actuationMatrix(r.airframe)) <=
                1e-15);
        // Around the frame (by azimuth) the spins alternate, as in PX4's airframe reference.
        std::vector<std::pair<double, Spin>> around;
        for (const Rotor& rotor : r.airframe.rotors)
            around.push_back({std::atan2(rotor.position_m.y(), rotor.position_m.x()), rotor.spin});
        std::sort(around.begin(), around.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (int i = 0; i < n; ++i) QVERIFY(around[i].second != around[(i + 1) % n].second);
        // Hover needs a quarter, a sixth, an eighth of m g per rotor: row T sums to n b.
        QCOMPARE(actuationMatrix(r.airframe).row(0).sum(), n * b);
    }

    void qgcParameterFileAndScriptReadTheSame() {
        ImportSettings s;
        const ImportResult qgc = importPx4(dataFile("quad_x.params"), "quad_x.params", s);
        const ImportResult script = importPx4(dataFile("quad_x.sh"), "quad_x.sh", s);
        QCOMPARE(qgc.format, std::string("qgc-parameter-file"));
        // QGC prints PX4's float32 values (0.150000005960464478): equal to float precision.
        QVERIFY(relativeDifference(actuationMatrix(script.airframe), actuationMatrix(qgc.airframe)) < 1e-7);
        QCOMPARE(qgc.airframe.rotors[0].omegaMax_radps, kDefaultOmegaMax);
    }

    void qgcDumpWithUnusedRotorSlots() {
        // A vehicle's parameter dump has every CA_ROTORn_* slot PX4 knows, beyond CA_ROTOR_COUNT too.
        std::string dump = dataFile("quad_x.params");
        dump += "1\t1\tCA_ROTOR4_PX\t0\t9\n1\t1\tCA_ROTOR4_KM\t0.05\t9\n1\t1\tCA_ROTOR7_AZ\t-1\t9\n";
        const ImportResult r = importPx4(dump, "dump.params", ImportSettings{});
        QCOMPARE(r.airframe.rotorCount(), 4);
        QVERIFY(std::any_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
            return n ==
                   "3 parameters of rotor slots at or above CA_ROTOR_COUNT 4 were ignored (a parameter dump lists "
                   "every slot)";
        }));
        // In a script the same line is a mistake.
        expectRejected(dataFile("quad_x.sh") + "param set-default CA_ROTOR4_PX 0\n",
                       "bad.params:17: CA_ROTOR4_PX: names rotor 4 but CA_ROTOR_COUNT is 4 (rotors 0..3)");
    }

    void thrustCoefficientInsteadOfOmegaMax() {
        ImportSettings s;
        s.thrustCoefficient = 6.5 / (800.0 * 800.0);
        const ImportResult r = importPx4(dataFile("quad_x.sh"), "quad_x.sh", s);
        QVERIFY(std::abs(r.airframe.rotors[2].omegaMax_radps - 800) < 1e-12);
        s.omegaMax_radps = 700;  // CT 6.5 != b 700^2
        try {
            importPx4(dataFile("quad_x.sh"), "quad_x.sh", s);
            QFAIL("inconsistent b and omega_max accepted");
        } catch (const ValidationError& e) {
            QCOMPARE(e.field(), std::string("CA_ROTOR0_CT"));
        }
    }

    void x500ScriptHasEveryLineAccountedFor() {
        const ImportResult r = importPx4(dataFile("x500.sh"), "x500.sh", ImportSettings{});
        QCOMPARE(r.airframe.rotorCount(), 4);
        QCOMPARE(r.airframe.rotors[1].position_m.y(), 0.20);  // FRD y -0.20 (left)
        QCOMPARE(r.airframe.rotors[2].spin, Spin::CW);
        QVERIFY(hasNote(r,
                        "12 parameters of other PX4 modules (not CA_*) were skipped: they do not change the rotors' "
                        "geometry"));
        QVERIFY(hasNote(r,
                        "4 shell commands that set no parameter were skipped (sourcing PX4's defaults scripts, "
                        "variables, if/then/fi, echo)"));
    }

    void aMistypedCommandIsRefusedNotSkipped() {
        // Skipped, the typo left KM at PX4's default +0.05: rotor 3 turned the other way, exit 0.
        const std::string x500 = dataFile("x500.sh");
        expectRejected(replaced(x500, "param set-default CA_ROTOR2_KM", "param set-defualt CA_ROTOR2_KM"),
                       "bad.params:34: param set-defualt CA_ROTOR2_KM -0.05: unknown param command 'set-defualt'; "
                       "did you mean 'param set-default'? (the import reads 'param set' and 'param set-default' only)");
        expectRejected(replaced(x500, "param set-default CA_ROTOR2_KM", "paramset-default CA_ROTOR2_KM"),
                       "bad.params:34: paramset-default CA_ROTOR2_KM -0.05: not a command the import reads ('param "
                       "set', 'param set-default') nor one it knows sets no parameter (docs/flight-stacks.md lists "
                       "them)");
        expectRejected(replaced(x500, "param set-default CA_ROTOR2_KM -0.05",
                                "if [ $X = 1 ]; then\nparam set-default CA_ROTOR2_KM -0.05\nfi"),
                       "bad.params:35: CA_ROTOR2_KM: is set inside the 'if' block of line 34: the import cannot "
                       "tell whether PX4 runs it");
    }

    void aMistypedParameterNameIsRefusedWithTheNearestKnownName() {
        const std::string x500 = dataFile("x500.sh");
        expectRejected(replaced(x500, "CA_ROTOR1_PY", "CA_ROTR1_PY"),
                       "bad.params:29: CA_ROTR1_PY: is not a control-allocation parameter the import knows; did you "
                       "mean CA_ROTOR1_PY? (a parameter not read would leave PX4's default in its place)");
        expectRejected(replaced(x500, "CA_ROTOR_COUNT", "CA_ROTOR_CONT"),
                       "bad.params:22: CA_ROTOR_CONT: is not a control-allocation parameter the import knows; did "
                       "you mean CA_ROTOR_COUNT? (a parameter not read would leave PX4's default in its place)");
        // Allocation settings that change no force at hover are known and skipped.
        const ImportResult r =
            importPx4(x500 + "param set-default CA_FAILURE_MODE 1\nparam set-default CA_R0_SLEW 0.1\n", "x", {});
        QCOMPARE(r.airframe.rotorCount(), 4);
    }

    void reversibleRotorsAreRefusedWithTheReason() {
        const std::string x500 = dataFile("x500.sh");
        expectRejected(x500 + "param set-default CA_R_REV 255\n",
                       "bad.params:50: CA_R_REV: 255 makes M1, M2, M3, M4 reversible (thrust both ways), which the "
                       "analysis cannot model yet: its rotor speeds range over [0, omega_max] (thrust one way only), "
                       "so it would judge this frame wrongly");
        expectRejected(x500 + "param set-default CA_R_REV 4\n",
                       "bad.params:50: CA_R_REV: 4 makes M3 reversible (thrust both ways), which the analysis cannot "
                       "model yet: its rotor speeds range over [0, omega_max] (thrust one way only), so it would "
                       "judge this frame wrongly");
        // Bits of motors the frame does not have change nothing.
        QCOMPARE(importPx4(x500 + "param set-default CA_R_REV 240\n", "x", {}).airframe.rotorCount(), 4);
    }

    void tiltedRotorsAndOtherAirframeTypesAreRefused() {
        const std::string x500 = dataFile("x500.sh");
        expectRejected(x500 + "param set-default CA_ROTOR1_TILT 2\n",
                       "bad.params:50: CA_ROTOR1_TILT: M2 is tilted by tilt servo 2: the analysis models fixed rotor "
                       "axes only (set 0 for an untilted rotor)");
        QCOMPARE(importPx4(x500 + "param set-default CA_ROTOR1_TILT 0\n", "x", {}).airframe.rotorCount(), 4);
        expectRejected(replaced(x500, "CA_AIRFRAME 0", "CA_AIRFRAME 3"),
                       "bad.params:21: CA_AIRFRAME: 3 (Tiltrotor VTOL) is not read: the import reads 0 (Multirotor) "
                       "and 2 (Standard VTOL), whose rotors have fixed axes");
    }

    void standardVtolPusherHasNoPropellerTorqueAsInPx4() {
        ImportSettings s;
        s.omegaMax_radps = 1000;
        const ImportResult r = importPx4(dataFile("standard_vtol.sh"), "standard_vtol.sh", s);
        QCOMPARE(r.airframe.rotorCount(), 5);
        const Rotor& pusher = r.airframe.rotors[4];
        QCOMPARE(pusher.axis, Eigen::Vector3d(1, 0, 0));
        QCOMPARE(pusher.dragCoefficient, 0.0);
        QCOMPARE(r.airframe.rotors[0].dragCoefficient, 0.05 * r.airframe.rotors[0].thrustCoefficient);
        // Its column: no thrust along z, only the moment of its off-centre line of thrust (PZ -0.05).
        const double b = 6.5 / 1e6;
        const ActuationMatrix A = actuationMatrix(r.airframe);
        QVERIFY((A.col(4) - Eigen::Vector4d(0, 0, 0.05 * b, 0)).norm() < 1e-20);
        QVERIFY(hasNote(r,
                        "M5: its axis does not point up, and PX4's standard VTOL (CA_AIRFRAME 2) allocates no "
                        "propeller torque to such a rotor, so its drag torque is 0 (KM 0.05 not used)"));
        QVERIFY(hasNote(r,
                        "CA_SV_CS_COUNT 3: control surfaces are not modelled (they act with airspeed; the analysis "
                        "is at hover)"));
    }

    void perRotorOmegaMaxAndBAreNamedAsLost() {
        Airframe a = loadProject(sourceTreePath("/projects/quad-pnpn.json")).airframe;
        a.rotors[2].omegaMax_radps = 900;
        const std::vector<std::string> notes = px4ExportLosses(a);
        QVERIFY(notes.size() >= 3);
        const std::string why =
            ": PX4 carries CT = b omega_max^2 only, so one --omega-max for every rotor (here M1's) gives each b = CT "
            "/ omega_max^2: the same thrust at full command";
        QVERIFY2(
            notes[0].rfind("not restored by a re-import: b of M3 (M3: 9.9865e-06 N s^2/rad^2 comes back as ", 0) == 0,
            notes[0].c_str());
        QVERIFY(notes[0].size() > why.size() && notes[0].substr(notes[0].size() - why.size()) == why);
        QCOMPARE(notes[2],
                 "not restored by a re-import: omega_max of M3 (M3: 900 rad/s comes back as 840 rad/s)" + why);
        // What PX4 does carry comes back: the thrust at full command, b omega_max^2.
        const Rotor& back = importPx4(exportPx4(a, Px4Format::ParamScript), "x", settingsOf(a)).airframe.rotors[2];
        QVERIFY(std::abs(back.thrustCoefficient * back.omegaMax_radps * back.omegaMax_radps - 9.9865e-06 * 900 * 900) <
                1e-12);
        // A frame with equal rotors loses only what no flight-stack file carries.
        for (const std::string& note :
             px4ExportLosses(loadProject(sourceTreePath("/projects/octo-ppnnppnn.json")).airframe))
            QVERIFY2(note.find("rotor inertia") != std::string::npos ||
                         note.find("aerodynamic coefficients") != std::string::npos,
                     note.c_str());
    }

    void px4sCoaxialOctoImportsAndKeepsItsEfficiencyInCt() {
        ImportSettings s;
        s.omegaMax_radps = 1000;
        const ImportResult r = importPx4(dataFile("octo_cox.sh"), "octo_cox.sh", s);
        QCOMPARE(r.airframe.rotorCount(), 8);
        // M1 on top of M6 at (0.35, -0.35): FRD PZ -0.05 is 5 cm up.
        QCOMPARE(r.airframe.rotors[0].position_m, Eigen::Vector3d(0.35, -0.35, 0.05));
        QCOMPARE(r.airframe.rotors[5].position_m, Eigen::Vector3d(0.35, -0.35, -0.05));
        QVERIFY(r.airframe.rotors[0].spin != r.airframe.rotors[5].spin);
        // The lower rotors' efficiency goes out in CT, and comes back as b (the same thrust), noted.
        Airframe a = r.airframe;
        for (int i = 4; i < 8; ++i) a.rotors[i].coaxialEfficiency = 0.8;
        const std::string script = exportPx4(a, Px4Format::ParamScript);
        QVERIFY(script.find("param set-default CA_ROTOR4_CT 5.2\n") != std::string::npos);
        const ImportResult back = importPx4(script, "x", settingsOf(a));
        QVERIFY(relativeDifference(actuationMatrix(a), actuationMatrix(back.airframe)) <= 1e-12);
        bool noted = false;
        for (const std::string& note : px4ExportLosses(a))
            noted = noted || note.rfind(
                                 "not restored by a re-import: coaxial efficiency of M5, M6, M7, M8 (M5: 0.8 "
                                 "comes back as 1): the file carries the thrust b times the efficiency only",
                                 0) == 0;
        QVERIFY(noted);
        // Through ArduPilot's matrix and back: refused before ("coincides with rotor 2"), now the same
        // matrix and heights, the lower-numbered rotor of each pair on top as in this file.
        ImportSettings ap;
        ap.armLength_m = 0.35 * std::sqrt(2.0);
        ap.thrustCoefficient = r.airframe.rotors[0].thrustCoefficient;
        ap.dragCoefficient = r.airframe.rotors[0].dragCoefficient;
        ap.omegaMax_radps = 1000;
        const Airframe viaArdupilot = importArdupilot(exportArdupilot(r.airframe), "octo_cox.lua", ap).airframe;
        QVERIFY(relativeDifference(actuationMatrix(r.airframe), actuationMatrix(viaArdupilot)) <= 1e-12);
        for (int i = 0; i < 8; ++i)
            QVERIFY((viaArdupilot.rotors[i].position_m - r.airframe.rotors[i].position_m).norm() < 1e-12);
    }

    void badInputNamesFileLineAndParameter() {
        const std::string head = "param set CA_ROTOR_COUNT 2\n";
        const std::string ok = "param set CA_ROTOR0_PX 0.2\nparam set CA_ROTOR1_PX -0.2\n";
        QVERIFY(importPx4(head + ok, "ok", ImportSettings{}).airframe.rotorCount() == 2);
        expectRejected(ok, "bad.params: CA_ROTOR_COUNT: is missing (no PX4 multirotor geometry in the file)");
        expectRejected(head + ok + "param set CA_ROTOR2_PX 0.1\n",
                       "bad.params:4: CA_ROTOR2_PX: names rotor 2 but CA_ROTOR_COUNT is 2 (rotors 0..1)");
        expectRejected(head + "param set CA_ROTOR1_PX -0.2\n",
                       "bad.params:1: CA_ROTOR0_PX: rotor 0 of CA_ROTOR_COUNT 2 has no CA_ROTOR0_* parameter "
                       "(missing rotor index)");
        expectRejected(head + ok + "param set-default CA_ROTOR0_PX 0.3\n",
                       "bad.params:4: CA_ROTOR0_PX: is set twice (first on line 2)");
        expectRejected(head + ok + "param set CA_ROTOR1_PY 0.1x\n",
                       "bad.params:4: CA_ROTOR1_PY: value '0.1x' is not a number");
        expectRejected(head + ok + "param set CA_ROTOR1_AZ 0\n",
                       "bad.params:4: CA_ROTOR1_AZ: the thrust axis (AX, AY, AZ) = (0, 0, 0) has zero length");
        expectRejected(head + ok + "param set CA_ROTOR1_KM 0\n",
                       "bad.params:4: CA_ROTOR1_KM: is 0: the rotor needs a drag torque, whose sign gives its spin "
                       "(KM > 0 counter-clockwise)");
        expectRejected("param set CA_ROTOR_COUNT 2.5\n" + ok,
                       "bad.params:1: CA_ROTOR_COUNT: must be a whole number 1..24, got 2.5");
        expectRejected("1\t1\tCA_ROTOR_COUNT\t2\t6\n1\t1\tCA_ROTOR0_PX\t0.2\n",
                       "bad.params:2: CA_ROTOR0_PX: is not a QGroundControl parameter line (vehicle id, component "
                       "id, name, value, type separated by tabs)");
        expectRejected(
            head + "param set CA_ROTOR0_PX 0.2\nparam set CA_ROTOR1_PX 0.2\n",
            "bad.params:3: M2 position: coincides with rotor 1 (M1); coaxial rotors share x and y and differ "
            "in z");
    }
};

QTEST_GUILESS_MAIN(TestExchangePx4)
#include "test_exchange_px4.moc"
