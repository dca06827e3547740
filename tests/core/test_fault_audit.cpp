// The pre-flight fault audit (docs/fault-audit.md): the allocation a flight stack meets after removing failed
// rotors, the near-singular hexacopter of a motor and its opposite stopped, the PPNNPN hexacopter's four
// controllable single faults, and the stack settings with their reasons.
#include <QtTest>
#include <cmath>

#include "core/analysis/actuation.h"
#include "core/analysis/bvls.h"
#include "core/analysis/fault_audit.h"
#include "core/base/errors.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace test_paths;

namespace {

Airframe preset(const std::string& id) { return makeSymmetricAirframe(findPreset(id)->spec); }

const FaultAuditCase& caseNamed(const FaultAudit& audit, const std::string& name) {
    for (const FaultAuditCase& c : audit.cases)
        if (c.fault.name() == name) return c;
    throw std::runtime_error("no case " + name);
}

// The PNPNPN hexacopter with rotor 2 moved 5.6 mm to the left, as a surveyed airframe differs from the drawing:
// with rotors 1 and 4 stopped, the roll row (b y) and the yaw row (s d) of rotors 2, 3, 5, 6 are 1.30 deg apart.
Airframe surveyedHexa() {
    Airframe a = preset("hexa-pnpnpn");
    a.rotors[1].position_m.y() += 0.0056024;
    return a;
}

}  // namespace

// Whether the wrench u is reachable by the capacities' rotors: bounded least squares leaves no residual.
bool reachable(const Airframe& a, const Eigen::VectorXd& capacity, const Eigen::Vector4d& u) {
    const Eigen::MatrixXd G = applyCapacity(actuationMatrix(a), capacity) * a.omegaMaxSquared().asDiagonal();
    const int m = a.rotorCount();
    const BvlsResult r = solveBoundedLeastSquares(G, u, Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m));
    return r.residualNorm <= 1e-9 * u.norm();
}

class TestFaultAudit : public QObject {
    Q_OBJECT
private slots:
    // A motor and its opposite stopped on a PNPNPN hexacopter: on the drawing the roll and yaw rows of the four
    // rotors left are parallel (rank 3, a truncating pseudo-inverse drops yaw cleanly); 5.6 mm off on rotor 2
    // they are 1.30 deg apart, the matrix keeps rank 4 and its pseudo-inverse gains grow a hundredfold.
    void nearSingularHexacopter() {
        const FaultAudit ideal = auditFaults(preset("hexa-pnpnpn"));
        const FaultAuditCase& drawn = caseNamed(ideal, "M14");
        QCOMPARE(drawn.allocation.rank, 3);
        QVERIFY(!drawn.allocation.nearSingular);
        QCOMPARE(drawn.allocation.closestRowA, 1);  // roll
        QCOMPARE(drawn.allocation.closestRowB, 3);  // yaw
        QVERIFY(drawn.allocation.closestRowAngle_deg < 1e-6);

        const FaultAudit audit = auditFaults(surveyedHexa());
        const FaultAuditCase& healthy = caseNamed(audit, "healthy");
        QVERIFY(healthy.allocation.conditionNumber < 1.05);
        QVERIFY(!healthy.allocation.nearSingular);
        const FaultAuditCase& c = caseNamed(audit, "M14");
        QCOMPARE(c.allocation.rotorsLeft, 4);
        QCOMPARE(c.allocation.rank, 4);
        QCOMPARE(c.allocation.closestRowA, 1);
        QCOMPARE(c.allocation.closestRowB, 3);
        QVERIFY2(std::abs(c.allocation.closestRowAngle_deg - 1.30) < 0.005,
                 std::to_string(c.allocation.closestRowAngle_deg).c_str());
        QVERIFY2(c.allocation.conditionNumber > 140 && c.allocation.conditionNumber < 170,
                 std::to_string(c.allocation.conditionNumber).c_str());
        QVERIFY(c.allocation.nearSingular);
        QVERIFY2(c.allocation.gainGrowth > 50, std::to_string(c.allocation.gainGrowth).c_str());
        QVERIFY(c.allocation.pseudoInverseGain[1] > 50 * healthy.allocation.pseudoInverseGain[1]);  // roll
        QVERIFY(c.px4.reason.find("near-singular") != std::string::npos);
        // The single fault: rotor 4 is rotor 1's opposite, and stopping it is advised against.
        const FaultAuditCase& m1 = caseNamed(audit, "M1");
        QCOMPARE(m1.px4.oppositeRotor, 3);
        QVERIFY(!m1.px4.stopOpposite);
        QVERIFY2(m1.px4.oppositeReason.find("near-singular") != std::string::npos, m1.px4.oppositeReason.c_str());
        QCOMPARE(m1.px4.failureMode.value_or(-1), 1);
        QVERIFY(!m1.allocation.nearSingular);

        // The threshold is the one stated: above the condition number the flag is off.
        FaultAuditSettings loose;
        loose.conditionLimit = 200;
        QVERIFY(!caseNamed(auditFaults(surveyedHexa(), loose), "M14").allocation.nearSingular);
    }

    // The default limit separates: no fault up to order 3 of the paper's five frames is near-singular (all
    // below 9), the surveyed hexacopter's M14 is (153).
    void conditionLimitSeparatesThePapersFrames() {
        FaultAuditSettings settings;
        settings.maxOrder = 3;
        for (const Preset& p : paperPresets()) {
            double largest = 0;
            for (const FaultAuditCase& c : auditFaults(makeSymmetricAirframe(p.spec), settings).cases) {
                QVERIFY2(!c.allocation.nearSingular, (p.id + " " + c.fault.name()).c_str());
                if (c.allocation.rank == 4) largest = std::max(largest, c.allocation.conditionNumber);
            }
            QVERIFY2(largest >= 1 && largest < 9, (p.id + " " + std::to_string(largest)).c_str());
        }
    }

    // ArduPilot's fault-tolerant hexacopter (AP_Scripting example MotorMatrix_fault_tolerant_hex.lua, after
    // arXiv 1403.5986): PPNNPN keeps full control after 4 of its 6 single motor failures; the other two keep
    // thrust, roll and pitch with yaw released.
    void ppnnpnKeepsFourOfSix() {
        const Project project = loadProject(sourceTreePath("/projects/hexa-ppnnpn.json"));
        FaultAuditSettings settings;
        settings.maxOrder = 1;
        const FaultAudit audit = auditFaults(project.airframe, settings);
        QCOMPARE(audit.cases.size(), std::size_t(7));
        int controllable = 0;
        for (const FaultAuditCase& c : audit.cases) {
            if (c.fault.order() != 1) continue;
            if (c.hoverClass == HoverClass::Controllable) {
                ++controllable;
                QVERIFY(c.yaw && c.yaw->authority_Nm > 0.05);
            } else {
                QCOMPARE(c.hoverClass, HoverClass::Stabilizable);
                QVERIFY(c.px4.reason.find("yaw released") != std::string::npos);
                QVERIFY(c.yaw && c.yaw->authority_Nm == 0);
            }
            QCOMPARE(c.px4.failureMode.value_or(-1), 1);
            QCOMPARE(c.allocation.rank, 4);
            QVERIFY(!c.allocation.nearSingular);
        }
        QCOMPARE(controllable, 4);
        QCOMPARE(caseNamed(audit, "M5").hoverClass, HoverClass::Stabilizable);
        QCOMPARE(caseNamed(audit, "M6").hoverClass, HoverClass::Stabilizable);
    }

    // Hover thrust ratio and the thrust-to-weight ratio ArduPilot's margin asks for: equal rotors share hover
    // thrust, so losing one of six multiplies the ratio by 6/5 and two by 6/4.
    void thrustMargin() {
        const Airframe a = preset("hexa-ppnnpn");
        const FaultAudit audit = auditFaults(a);
        const double healthy = caseNamed(audit, "healthy").hoverThrustRatio;
        const double full = 6 * a.rotors[0].thrustCoefficient * std::pow(a.rotors[0].omegaMax_radps, 2);
        QVERIFY(std::abs(healthy - a.hoverThrust_N() / full) < 1e-12);
        QVERIFY(std::abs(audit.healthyThrustToWeight - 1 / healthy) < 1e-12);
        const FaultAuditCase& m1 = caseNamed(audit, "M1");
        QVERIFY(std::abs(m1.hoverThrustRatio - healthy * 6 / 5) < 1e-12);
        QVERIFY(m1.ardupilot.thrustMarginOk);  // 0.463
        QVERIFY(std::abs(m1.ardupilot.requiredThrustToWeight - 6.0 / 5 / 0.5) < 1e-12);
        const FaultAuditCase& m14 = caseNamed(audit, "M14");
        QVERIFY(std::abs(m14.hoverThrustRatio - healthy * 6 / 4) < 1e-12);
        QVERIFY(!m14.ardupilot.thrustMarginOk);  // 0.578 > 0.5
        QVERIFY(std::abs(m14.ardupilot.requiredThrustToWeight - 3) < 1e-12);
        QVERIFY(m14.ardupilot.reason.find("57.8 %") != std::string::npos);
        QVERIFY(m14.px4.reason.find("only the first failed motor") != std::string::npos);
    }

    // The yaw range at hover is the admissible set's: its ends are reachable, a little beyond them is not.
    void yawAuthorityIsTheSetsRange() {
        const Airframe a = preset("hexa-ppnnpn");
        const FaultAudit audit = auditFaults(a);
        const double healthyAuthority = caseNamed(audit, "healthy").yaw->authority_Nm;
        for (const char* name : {"healthy", "M1", "M2", "M5", "M14"}) {
            const FaultAuditCase& c = caseNamed(audit, name);
            QVERIFY2(c.yaw, name);
            const Eigen::VectorXd capacity = c.fault.capacity(a.capacities());
            const Eigen::Vector4d hover = hoverWrench(a);
            const double lo = c.yaw->torqueMin_Nm, hi = c.yaw->torqueMax_Nm, inward = 1e-7 * (hi - lo);
            QVERIFY2(reachable(a, capacity, hover + Eigen::Vector4d(0, 0, 0, lo + inward)), name);
            QVERIFY2(reachable(a, capacity, hover + Eigen::Vector4d(0, 0, 0, hi - inward)), name);
            QVERIFY2(!reachable(a, capacity, hover + Eigen::Vector4d(0, 0, 0, lo - 1e-4)), name);
            QVERIFY2(!reachable(a, capacity, hover + Eigen::Vector4d(0, 0, 0, hi + 1e-4)), name);
            QVERIFY(std::abs(c.yaw->authorityFraction - c.yaw->authority_Nm / healthyAuthority) < 1e-12);
        }
        // A quadcopter that lost two adjacent rotors cannot hover at all: no yaw range, no PX4 setting.
        const FaultAuditCase& quad = caseNamed(auditFaults(preset("quad-pnpn")), "M14");
        QVERIFY(!quad.yaw);
        QCOMPARE(quad.hoverClass, HoverClass::Unstable);
        QVERIFY(!quad.px4.failureMode);
    }

    // The pseudo-inverse gains are physical: a square quadcopter shares thrust equally, 1 / (4 b omega_max^2)
    // of normalised command per newton on every rotor.
    void pseudoInverseGains() {
        const Airframe a = preset("quad-pnpn");
        const FaultAuditCase& healthy = caseNamed(auditFaults(a), "healthy");
        const double perNewton = 1 / (4 * a.rotors[0].thrustCoefficient * std::pow(a.rotors[0].omegaMax_radps, 2));
        QVERIFY(std::abs(healthy.allocation.pseudoInverseGain[0] / perNewton - 1) < 1e-12);
        QVERIFY(std::abs(healthy.allocation.gainGrowth - 1) < 1e-12);
        QVERIFY(std::abs(healthy.allocation.conditionNumber - 1) < 1e-12);
        // One rotor lost: three rotors cannot set four axes, rank 3.
        QCOMPARE(caseNamed(auditFaults(a), "M1").allocation.rank, 3);
    }

    void refusesBadSettings() {
        const Airframe a = preset("hexa-ppnnpn");
        auto fieldOf = [&](FaultAuditSettings s) -> std::string {
            try {
                auditFaults(a, s);
            } catch (const ValidationError& e) {
                return e.field();
            }
            return "";
        };
        FaultAuditSettings s;
        s.maxOrder = 7;
        QCOMPARE(fieldOf(s), std::string("audit.max_order"));
        s = {};
        s.conditionLimit = 0.5;
        QCOMPARE(fieldOf(s), std::string("audit.condition_limit"));
        s = {};
        s.hoverThrustLimit = 1.5;
        QCOMPARE(fieldOf(s), std::string("audit.hover_thrust_limit"));
        s = {};
        s.rankTolerance = std::nan("");
        QCOMPARE(fieldOf(s), std::string("audit.rank_tolerance"));
    }
};

QTEST_APPLESS_MAIN(TestFaultAudit)
#include "test_fault_audit.moc"
