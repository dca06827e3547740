// ArduPilot scripting motor matrix out and in: the paper's frames against ArduPilot's own
// add_motor(angle) formula, round trips on every bundled project, ArduPilot's quad X, bad input.
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/analysis/actuation.h"
#include "core/exchange/ardupilot.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::exchange;

namespace {

Airframe projectAirframe(const char* id) { return loadProject(sourceTreePath("/projects/") + id + ".json").airframe; }

double relativeDifference(const ActuationMatrix& a, const ActuationMatrix& b) {
    return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

ImportSettings settingsOf(const Airframe& a) {
    ImportSettings s;
    s.mass_kg = a.mass_kg;
    s.inertia_kgm2 = a.inertia_kgm2;
    s.omegaMax_radps = a.rotors[0].omegaMax_radps;
    s.armLength_m = a.rotors[0].position_m.head<2>().norm();
    double b = 0, d = 0;
    for (const Rotor& r : a.rotors) b = std::max(b, r.thrustCoefficient), d = std::max(d, r.dragCoefficient);
    s.thrustCoefficient = b;
    s.dragCoefficient = d;
    return s;
}

void expectRejected(const std::string& text, const std::string& message) {
    try {
        importArdupilot(text, "frame.lua", ImportSettings{});
    } catch (const ValidationError& e) {
        QCOMPARE(QString::fromStdString(e.what()), QString::fromStdString(message));
        return;
    }
    QFAIL(("accepted: " + message).c_str());
}

std::string readText(const std::string& name) {
    std::ifstream in(sourceTreePath("/tests/core/data/ardupilot/") + name, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const std::string kInit4 = "assert(MotorsMatrix:init(4), \"Failed to init MotorsMatrix\")\n";

}  // namespace

class TestExchangeArdupilot : public QObject {
    Q_OBJECT
private slots:
    void paperFramesGiveArduPilotsOwnFactors_data() {
        QTest::addColumn<QString>("id");
        for (const char* id : {"quad-pnpn", "hexa-pnpnpn", "hexa-ppnnpn", "octo-pnpnpnpn", "octo-ppnnppnn"})
            QTest::newRow(id) << id;
    }
    void paperFramesGiveArduPilotsOwnFactors() {
        // ArduPilot's add_motor(angle, yaw_factor): roll = cos(angle + 90), pitch = cos(angle), angle
        // clockwise from the nose; yaw_factor +1 CCW, -1 CW; then normalise_rpy_factors. The paper's
        // rotor k sits at 360 k / n from +y towards +x, i.e. at angle 360 k / n - 90 from the nose.
        QFETCH(QString, id);
        const Airframe a = projectAirframe(id.toUtf8().constData());
        const int n = a.rotorCount();
        std::vector<double> roll(n), pitch(n), yaw(n);
        double maxRoll = 0, maxPitch = 0;
        for (int k = 0; k < n; ++k) {
            const double angle = 2 * std::numbers::pi * k / n - std::numbers::pi / 2;
            roll[k] = std::cos(angle + std::numbers::pi / 2);
            pitch[k] = std::cos(angle);
            yaw[k] = a.rotors[k].spin == Spin::CCW ? 1 : -1;
            maxRoll = std::max(maxRoll, std::abs(roll[k]));
            maxPitch = std::max(maxPitch, std::abs(pitch[k]));
        }
        const std::vector<MotorFactors> f = ardupilotFactors(a);
        QCOMPARE(static_cast<int>(f.size()), n);
        for (int k = 0; k < n; ++k) {
            QVERIFY(std::abs(f[k].roll - 0.5 * roll[k] / maxRoll) < 1e-12);
            QVERIFY(std::abs(f[k].pitch - 0.5 * pitch[k] / maxPitch) < 1e-12);
            QCOMPARE(f[k].yaw, 0.5 * yaw[k]);
            QCOMPARE(f[k].throttle, 1.0);
            QCOMPARE(f[k].testingOrder, k + 1);
        }
    }

    void octoScriptText() {
        const std::string lua = exportArdupilot(projectAirframe("octo-ppnnppnn"));
        QVERIFY(lua.find("\nMotorsMatrix:add_motor_raw(0, 0.5, 0, 0.5, 1)\n") != std::string::npos);  // M1 on +y, CCW
        QVERIFY(lua.find("\nMotorsMatrix:add_motor_raw(2, 0, 0.5, -0.5, 3)\n") !=
                std::string::npos);  // M3 at the nose, CW
        QVERIFY(lua.find("\nassert(MotorsMatrix:init(8), \"Failed to init MotorsMatrix\")\n") != std::string::npos);
        QVERIFY(lua.find("motors:set_frame_string(\"Octocopter PPNNPPNN\")") != std::string::npos);
        QVERIFY(lua.find("set_throttle_factor") == std::string::npos);  // equal rotors: all 1
        // Hexa: M2 at 60 deg, roll cos 60 = 0.5 of 1 -> 0.25, pitch sin 60 of sin 60 -> 0.5.
        const std::vector<MotorFactors> hexa = ardupilotFactors(projectAirframe("hexa-ppnnpn"));
        QVERIFY(std::abs(hexa[1].roll - 0.25) < 1e-15 && std::abs(hexa[1].pitch - 0.5) < 1e-15);
    }

    void roundTripOfEveryBundledProject() {
        int projects = 0;
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            if (entry.path().extension() != ".json") continue;
            const Airframe a = loadProject(entry.path()).airframe;
            const ImportResult back = importArdupilot(exportArdupilot(a), "x.lua", settingsOf(a));
            QCOMPARE(back.notes.size(), std::size_t(1));  // on their circle, nothing defaulted
            QVERIFY2(back.notes[0].rfind("rotor positions rebuilt on the circle", 0) == 0, back.notes[0].c_str());
            QVERIFY2(relativeDifference(actuationMatrix(a), actuationMatrix(back.airframe)) <= 1e-12,
                     entry.path().c_str());
            QCOMPARE(back.airframe.name, a.name);
            ++projects;
        }
        QCOMPARE(projects, 7);  // the seven bundled projects
    }

    void unequalRotorsUseThrottleFactors() {
        Airframe a = projectAirframe("hexa-pnpnpn");
        for (int i = 0; i < a.rotorCount(); ++i) {
            a.rotors[i].thrustCoefficient *= 1 - 0.05 * i;
            a.rotors[i].dragCoefficient *= 1 - 0.03 * i;
        }
        const std::string lua = exportArdupilot(a);
        QVERIFY(lua.find("MotorsMatrix:set_throttle_factor(5, 0.75") != std::string::npos);
        const ImportResult back = importArdupilot(lua, "x.lua", settingsOf(a));
        QVERIFY(relativeDifference(actuationMatrix(a), actuationMatrix(back.airframe)) <= 1e-12);
        const std::vector<MotorFactors> f = ardupilotFactors(a), g = ardupilotFactors(back.airframe);
        for (std::size_t i = 0; i < f.size(); ++i) {
            QVERIFY(std::abs(f[i].roll - g[i].roll) < 1e-12 && std::abs(f[i].pitch - g[i].pitch) < 1e-12);
            QVERIFY(std::abs(f[i].yaw - g[i].yaw) < 1e-12 && std::abs(f[i].throttle - g[i].throttle) < 1e-12);
        }
    }

    void arduPilotQuadXWrittenByHand() {
        // ArduPilot's quad X (setup_quad_matrix): 45 CCW test 1, -135 CCW 3, -45 CW 4, 135 CW 2, as the
        // raw cos(angle + 90), cos(angle) factors before normalisation.
        const double h = std::sqrt(0.5);
        char text[1024];
        std::snprintf(text, sizeof text,
                      "-- quad X\nMotorsMatrix:add_motor_raw(0, %.17g, %.17g, 1, 1)\n"
                      "MotorsMatrix:add_motor_raw(1, %.17g, %.17g, 1, 3)\n"
                      "MotorsMatrix:add_motor_raw(2, %.17g, %.17g, -1, 4)\n"
                      "MotorsMatrix:add_motor_raw(3, %.17g, %.17g, -1, 2)\n%s",
                      -h, h, h, -h, h, h, -h, -h, kInit4.c_str());
        ImportSettings s;
        s.armLength_m = 0.25;
        const ImportResult r = importArdupilot(text, "quad_x.lua", s);
        QCOMPARE(r.notes.size(), std::size_t(4));  // the circle; b, d, omega_max defaulted; the arm length was given
        QCOMPARE(r.notes[0], std::string("rotor positions rebuilt on the circle of radius 0.25 m: ArduPilot's factors "
                                         "are normalised per axis, so a frame longer than wide (a rectangle, not a "
                                         "square) comes back with the proportions of the circle"));
        const Airframe& a = r.airframe;
        const double e = 0.25 * h;
        const Eigen::Vector3d expected[4] = {{e, -e, 0}, {-e, e, 0}, {e, e, 0}, {-e, -e, 0}};  // FR, RL, FL, RR
        const Spin spins[4] = {Spin::CCW, Spin::CCW, Spin::CW, Spin::CW};
        for (int i = 0; i < 4; ++i) {
            QVERIFY((a.rotors[i].position_m - expected[i]).norm() < 1e-15);
            QCOMPARE(a.rotors[i].spin, spins[i]);
        }
        QCOMPARE(a.rotors[0].thrustCoefficient, kDefaultThrustCoefficient);
        QCOMPARE(a.rotors[0].dragCoefficient, kDefaultDragCoefficient);
        QCOMPARE(a.name, std::string());
    }

    void aFrameOffTheCircleIsScaledEquallyAndSaysSo() {
        const std::string text =
            "MotorsMatrix:add_motor_raw(0, -1, 0.5, 1, 1)\nMotorsMatrix:add_motor_raw(1, 1, -0.5, 1, 3)\n"
            "MotorsMatrix:add_motor_raw(2, 1, 0.5, -1, 4)\nMotorsMatrix:add_motor_raw(3, -1, -0.5, -1, 2)\n"
            "MotorsMatrix:add_motor_raw(4, 0, 0.25, 1, 5)\nMotorsMatrix:add_motor_raw(5, 0, -0.25, -1, 6)\n"
            "MotorsMatrix:init(6)\n";
        ImportSettings s;
        s.armLength_m = 1;
        const ImportResult r = importArdupilot(text, "h.lua", s);
        QVERIFY(r.notes[0].find("do not fit one circle") != std::string::npos);
        QVERIFY((r.airframe.rotors[0].position_m - Eigen::Vector3d(1, -1, 0) / std::sqrt(2.0)).norm() < 1e-15);
        QVERIFY((r.airframe.rotors[4].position_m - Eigen::Vector3d(0.5, 0, 0) / std::sqrt(2.0)).norm() < 1e-15);
    }

    void arduPilotsFaultTolerantHexExampleIsRead() {
        // Local constants and a local function around add_motor_raw with math.cos(math.rad(...)).
        ImportSettings s;
        s.armLength_m = 1;
        const ImportResult r = importArdupilot(readText("fault_tolerant_hex.lua"), "hex.lua", s);
        QCOMPARE(r.airframe.name, std::string("fault tolerant hex"));
        const double angles[6] = {90, -90, -30, 150, 30, -150};  // clockwise from the nose
        const Spin spins[6] = {Spin::CW, Spin::CCW, Spin::CCW, Spin::CCW, Spin::CW, Spin::CW};
        for (int i = 0; i < 6; ++i) {
            const double a = angles[i] * std::numbers::pi / 180;
            // x forward = cos(angle), y left = -sin(angle) on the unit circle.
            QVERIFY2((r.airframe.rotors[i].position_m - Eigen::Vector3d(std::cos(a), -std::sin(a), 0)).norm() < 1e-12,
                     std::to_string(i).c_str());
            QCOMPARE(r.airframe.rotors[i].spin, spins[i]);
        }
    }

    void loopsBlockCommentsAfterCodeAndMultiLineCallsAreRead() {
        const std::string text =
            "local yaw = 1 -- the first motor turns CCW\n"
            "for i = 0, 5 do\n"
            "   local a = math.rad(60 * i) --[[ angle of motor i,\n"
            "                                  clockwise from the nose ]] MotorsMatrix:add_motor_raw(i,\n"
            "      -math.sin(a), math.cos(a),\n"
            "      yaw, i + 1)\n"
            "   yaw = -yaw\n"
            "end\n"
            "gcs:send_text(0, string.format(\"%d motors\", 6))\n"
            "assert(MotorsMatrix:init(6), \"Failed to init MotorsMatrix\");\n";
        ImportSettings s;
        s.armLength_m = 1;
        const ImportResult r = importArdupilot(text, "loop.lua", s);
        QCOMPARE(r.airframe.rotorCount(), 6);
        for (int i = 0; i < 6; ++i) {
            const double a = i * std::numbers::pi / 3;
            QVERIFY((r.airframe.rotors[i].position_m - Eigen::Vector3d(std::cos(a), -std::sin(a), 0)).norm() < 1e-12);
            QCOMPARE(r.airframe.rotors[i].spin, i % 2 ? Spin::CW : Spin::CCW);
        }
    }

    void luaThatTheImportDoesNotRunIsRefusedWithItsLine() {
        const std::string four =
            "MotorsMatrix:add_motor_raw(0, -1, 0, 1, 2)\nMotorsMatrix:add_motor_raw(1, 1, 0, 1, 4)\n"
            "MotorsMatrix:add_motor_raw(2, 0, 1, -1, 1)\nMotorsMatrix:add_motor_raw(3, 0, -1, -1, 3)\n";
        expectRejected("local ccw = true\nif ccw then\nend\n" + four + kInit4,
                       "frame.lua:1: ccw: 'true' is not a number defined before this line (the import reads numbers, "
                       "number variables and arithmetic on them)");
        expectRejected(
            "if 1 then end\n" + four + kInit4,
            "frame.lua:1: if: 'if' is not read (the import reads assignments, for loops, functions and calls)");
        expectRejected(four + "--[[ not closed\n" + kInit4, "frame.lua:5: --[[: the block comment is not closed");
        expectRejected("for i = 0, 3 do\n" + four, "frame.lua:1: for: has no matching 'end'");
        expectRejected(four + "local n = #motors\n" + kInit4,
                       "frame.lua:5: n: '#' is not a number (the import reads numbers, number variables and "
                       "arithmetic on them)");
    }

    void roundTripsNameWhatTheyLose() {
        // A rectangular quad: the factors are normalised per axis, so it comes back square.
        Airframe a = projectAirframe("quad-pnpn");
        const double x[4] = {0.25, -0.25, -0.25, 0.25}, y[4] = {0.18, 0.18, -0.18, -0.18};
        for (int i = 0; i < 4; ++i) a.rotors[i].position_m = {x[i], y[i], 0};
        a.rotors[2].omegaMax_radps = 900;
        const std::vector<std::string> notes = ardupilotExportLosses(a);
        QVERIFY(notes.size() >= 2);
        QVERIFY2(notes[0].rfind("not restored by a re-import: position (x, y) of M1, M2, M3, M4 (M1: (0.25, 0.18) m "
                                "comes back as (0.21783, 0.21783) m): ArduPilot's roll and pitch factors",
                                0) == 0,
                 notes[0].c_str());
        QCOMPARE(notes[1], std::string("not restored by a re-import: omega_max of M3 (M3: 900 rad/s comes back as " +
                                       std::to_string(static_cast<int>(a.rotors[0].omegaMax_radps)) +
                                       " rad/s): the factors carry no speed limit; the import gives every rotor "
                                       "--omega-max (here " +
                                       std::to_string(static_cast<int>(a.rotors[0].omegaMax_radps)) + " rad/s)"));
        // The paper's frames lose no rotor value, only what no flight-stack file carries.
        for (const char* id : {"quad-pnpn", "hexa-ppnnpn", "octo-ppnnppnn"})
            for (const std::string& note : ardupilotExportLosses(projectAirframe(id)))
                QVERIFY2(note.find("rotor inertia") != std::string::npos ||
                             note.find("aerodynamic coefficients") != std::string::npos,
                         note.c_str());
    }

    void aVtolPusherIsLeftOutNotMixedIntoRoll() {
        const Airframe quad = projectAirframe("quad-pnpn");
        Airframe vtol = quad;
        Rotor pusher = quad.rotors[0];
        pusher.position_m = {-0.3, 0, 0.05};
        pusher.axis = {1, 0, 0};
        pusher.dragCoefficient = 0;
        vtol.rotors.push_back(pusher);
        const std::string script = exportArdupilot(vtol);
        QCOMPARE(QString::fromStdString(script).count("MotorsMatrix:add_motor_raw("), 4);
        QVERIFY(script.find("-- M5 is left out") != std::string::npos);
        const std::vector<MotorFactors> f = ardupilotFactors(vtol), g = ardupilotFactors(quad);
        QCOMPARE(f.size(), std::size_t(4));
        for (int i = 0; i < 4; ++i) QVERIFY(f[i].roll == g[i].roll && f[i].throttle == g[i].throttle);
        QCOMPARE(ardupilotExportLosses(vtol)[0],
                 std::string("M5 is left out of the motor matrix: its thrust axis (1, 0, 0) is more than 60 degrees "
                             "from up, and ArduPilot mixes every matrix motor into roll, pitch, yaw and throttle (a "
                             "forward motor is its own output)"));
        QCOMPARE(importArdupilot(script, "vtol.lua", settingsOf(quad)).airframe.rotorCount(), 4);
    }

    void y6bImportsAsCoaxialPairs() {
        ImportSettings s;
        s.armLength_m = 0.4;
        const ImportResult r = importArdupilot(readText("y6b.lua"), "y6b.lua", s);
        QCOMPARE(r.airframe.name, std::string("Y6B"));
        const Airframe& a = r.airframe;
        QCOMPARE(a.rotorCount(), 6);
        for (int pair = 0; pair < 3; ++pair) {
            const Rotor &top = a.rotors[2 * pair], &bottom = a.rotors[2 * pair + 1];
            QVERIFY((top.position_m.head<2>() - bottom.position_m.head<2>()).norm() < 1e-15);
            QCOMPARE(top.position_m.z(), 0.05);
            QCOMPARE(bottom.position_m.z(), -0.05);
            QCOMPARE(top.spin, Spin::CW);
            QCOMPARE(bottom.spin, Spin::CCW);
            QVERIFY(std::abs(top.position_m.head<2>().norm() - 0.4) < 1e-12);
        }
        QVERIFY(std::find(r.notes.begin(), r.notes.end(),
                          "coaxial rotors (the same roll and pitch factors) stacked 0.1 m apart, the lower-numbered "
                          "motor on top: M1 above M2, M3 above M4, M5 above M6 (the factors carry no height; "
                          "--coaxial-spacing)") != r.notes.end());
        // And back out and in: the same airframe, nothing lost but the rotor-free extras.
        const ImportResult again = importArdupilot(exportArdupilot(a), "again.lua", settingsOf(a));
        for (int i = 0; i < 6; ++i)
            QVERIFY((again.airframe.rotors[i].position_m - a.rotors[i].position_m).norm() < 1e-12);
        QVERIFY(ardupilotExportLosses(a).empty());
    }

    void octaquadRoundTrips() {
        ImportSettings s;
        s.armLength_m = 0.35 * std::sqrt(2.0);
        s.coaxialSpacing_m = 0.1;
        const ImportResult r = importArdupilot(readText("octaquad_x.lua"), "octaquad_x.lua", s);
        QCOMPARE(r.airframe.rotorCount(), 8);
        // Motor 5 (M6) sits below motor 1 (M1) at 45 degrees, front right: x = y_right = 0.35.
        QVERIFY((r.airframe.rotors[0].position_m - Eigen::Vector3d(0.35, -0.35, 0.05)).norm() < 1e-12);
        QVERIFY((r.airframe.rotors[5].position_m - Eigen::Vector3d(0.35, -0.35, -0.05)).norm() < 1e-12);
        const ImportResult again = importArdupilot(exportArdupilot(r.airframe), "again.lua", settingsOf(r.airframe));
        QVERIFY(relativeDifference(actuationMatrix(r.airframe), actuationMatrix(again.airframe)) <= 1e-12);
        for (int i = 0; i < 8; ++i)
            QVERIFY((again.airframe.rotors[i].position_m - r.airframe.rotors[i].position_m).norm() < 1e-12);
        QVERIFY(ardupilotExportLosses(r.airframe).empty());
    }

    void rotorProblemsNameTheLineAndTheRotor() {
        expectRejected(
            "MotorsMatrix:add_motor_raw(0, -1, 0, 1, 2)\nMotorsMatrix:add_motor_raw(1, 1, 0, 1, 4)\n"
            "MotorsMatrix:add_motor_raw(2, 0, 1, -1, 1)\nMotorsMatrix:set_throttle_factor(2, 1e-9)\n"
            "MotorsMatrix:init(3)\n",
            "frame.lua:3: M3 thrust_coefficient: must be between 1e-12 and 1 N s^2/rad^2 (a physically "
            "plausible value), got 8.5485e-15");
    }

    void badInputNamesFileLineAndCall() {
        const std::string m =
            "MotorsMatrix:add_motor_raw(0, -1, 0, 1, 2)\nMotorsMatrix:add_motor_raw(1, 1, 0, 1, 4)\n"
            "MotorsMatrix:add_motor_raw(2, 0, 1, -1, 1)\n";
        const std::string last = "MotorsMatrix:add_motor_raw(3, 0, -1, -1, 3)\n";
        QCOMPARE(importArdupilot(m + last + kInit4, "ok.lua", ImportSettings{}).airframe.rotorCount(), 4);
        const std::string known =
            ": unknown call: only MotorsMatrix:add_motor_raw, MotorsMatrix:set_throttle_factor, MotorsMatrix:init, "
            "motors:set_frame_string, gcs:send_text and the script's own functions are read";
        expectRejected(m + "MotorsMatrix:add_motor(3, 180, -1, 3)\n" + kInit4,
                       "frame.lua:4: MotorsMatrix:add_motor" + known);
        expectRejected(m + "MotorsMatrix:add_motor_raw(3, 0, -1, CW, 3)\nlocal CW = -1\n" + kInit4,
                       "frame.lua:4: MotorsMatrix:add_motor_raw yaw: 'CW' is not a number defined before this line "
                       "(the import reads numbers, number variables and arithmetic on them)");
        expectRejected(m + "MotorsMatrix:add_motor_raw(2, 0, -1, -1, 3)\n" + kInit4,
                       "frame.lua:4: MotorsMatrix:add_motor_raw motor: motor 2 is added twice (first on line 3)");
        expectRejected(m + last,
                       "frame.lua: MotorsMatrix:init: is missing (ArduPilot does not start a matrix without it)");
        expectRejected(m + kInit4, "frame.lua:4: MotorsMatrix:init: expects 4 motors but 3 are added");
        expectRejected(m + "MotorsMatrix:add_motor_raw(4, 0, -1, -1, 3)\n" + kInit4,
                       "frame.lua:5: MotorsMatrix:add_motor_raw: motor 3 is missing (motors 0..3 are needed)");
        expectRejected(
            m + "MotorsMatrix:add_motor_raw(3, 0, -1, 0, 3)\n" + kInit4,
            "frame.lua:4: MotorsMatrix:add_motor_raw yaw: is 0 for motor 3: no drag torque, so no spin direction");
        expectRejected(
            m + "MotorsMatrix:add_motor_raw(3, 0, -1, -1, 1, 3)\n" + kInit4,
            "frame.lua:4: MotorsMatrix:add_motor_raw: takes 5 arguments (motor, roll, pitch, yaw, testing_order), "
            "got 6; a throttle factor is set with MotorsMatrix:set_throttle_factor(motor, factor)");
        expectRejected(
            "MotorsMatrix:set_throttle_factor(0, 0.5)\n" + m + last + kInit4,
            "frame.lua:1: MotorsMatrix:set_throttle_factor motor: motor 0 is not added yet (ArduPilot refuses it)");
    }
};

QTEST_GUILESS_MAIN(TestExchangeArdupilot)
#include "test_exchange_ardupilot.moc"
