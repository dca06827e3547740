// Gazebo SDF export parsed back as XML: every rotor's link, joint and MulticopterMotorModel
// plugin, and the actuation matrix the plugin's physics gives, equal to the project's.
#include <QXmlStreamReader>
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "core/analysis/actuation.h"
#include "core/exchange/sdf.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::exchange;

namespace {

struct Parsed {
    QString sdfVersion, modelName;
    std::map<QString, QString> linkPose, linkMass;
    std::map<QString, std::map<QString, QString>> joints;   // name -> child, parent, xyz, type
    std::map<QString, std::map<QString, QString>> plugins;  // name -> element text, filename
};

Parsed parse(const std::string& text) {
    Parsed p;
    QXmlStreamReader xml(QByteArray::fromStdString(text));
    QStringList path;
    QString link, joint, plugin;
    while (!xml.atEnd()) {
        xml.readNext();
        if (xml.isStartElement()) {
            const QString tag = xml.name().toString();
            path << tag;
            const QString name = xml.attributes().value("name").toString();
            if (tag == "sdf") p.sdfVersion = xml.attributes().value("version").toString();
            if (tag == "model") p.modelName = name;
            if (tag == "link") link = name;
            if (tag == "joint") joint = name, p.joints[joint]["type"] = xml.attributes().value("type").toString();
            if (tag == "plugin")
                plugin = name, p.plugins[plugin]["filename"] = xml.attributes().value("filename").toString();
        } else if (xml.isCharacters() && !xml.isWhitespace()) {
            const QString tag = path.last(), parent = path.size() > 1 ? path[path.size() - 2] : QString();
            if (parent == "link" && tag == "pose") p.linkPose[link] = xml.text().toString();
            if (parent == "inertial" && tag == "mass") p.linkMass[link] = xml.text().toString();
            if (parent == "joint") p.joints[joint][tag] = xml.text().toString();
            if (parent == "axis" && tag == "xyz") p.joints[joint]["xyz"] = xml.text().toString();
            if (parent == "plugin") p.plugins[plugin][tag] = xml.text().toString();
        } else if (xml.isEndElement()) {
            const QString tag = path.takeLast();
            if (tag == "link") link.clear();
            if (tag == "joint") joint.clear();
            if (tag == "plugin") plugin.clear();
        }
    }
    if (xml.hasError()) qWarning() << xml.errorString() << xml.lineNumber();
    return xml.hasError() ? Parsed{} : p;
}

std::vector<double> numbers(const QString& s) {
    std::vector<double> v;
    for (const QString& w : s.split(' ', Qt::SkipEmptyParts)) v.push_back(w.toDouble());
    return v;
}

Eigen::Matrix3d rotationOfRpy(double r, double p, double y) {
    return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

void checkModel(const Airframe& a) {
    const Parsed p = parse(exportSdf(a));
    QCOMPARE(p.sdfVersion, u"1.6"_qs);
    QCOMPARE(p.modelName, QString::fromStdString(a.name));
    const int n = a.rotorCount();
    QCOMPARE(static_cast<int>(p.plugins.size()), n);
    QCOMPARE(static_cast<int>(p.joints.size()), n);
    QCOMPARE(static_cast<int>(p.linkPose.size()), n + 1);
    double mass = p.linkMass.at("base_link").toDouble();
    ActuationMatrix fromSdf(4, n);
    std::vector<bool> numbered(n, false);
    for (const auto& [name, plugin] : p.plugins) {
        QCOMPARE(plugin.at("filename"), u"libgazebo_motor_model.so"_qs);
        const int i = plugin.at("motorNumber").toInt();
        QVERIFY(i >= 0 && i < n && !numbered[i]);
        numbered[i] = true;
        const Rotor& r = a.rotors[i];
        const QString linkName = plugin.at("linkName");
        const auto& joint = p.joints.at(plugin.at("jointName"));
        QCOMPARE(joint.at("type"), u"revolute"_qs);
        QCOMPARE(joint.at("child"), linkName);
        QCOMPARE(joint.at("parent"), u"base_link"_qs);
        QCOMPARE(joint.at("xyz"), u"0 0 1"_qs);
        QCOMPARE(plugin.at("turningDirection"), r.spin == Spin::CCW ? u"ccw"_qs : u"cw"_qs);
        QCOMPARE(plugin.at("motorConstant").toDouble(), r.thrustCoefficient);
        QCOMPARE(plugin.at("momentConstant").toDouble(), r.dragCoefficient / r.thrustCoefficient);
        QCOMPARE(plugin.at("maxRotVelocity").toDouble(), r.omegaMax_radps);
        // The rotor drag and rolling moment of the plant's model (the same law as the motor plugin's:
        // F = -|Omega| k_drag v_perp, M = -|Omega| k_roll v_perp).
        QCOMPARE(plugin.at("rotorDragCoefficient").toDouble(), a.aerodynamics.rotorDragCoefficient);
        QCOMPARE(plugin.at("rollingMomentCoefficient").toDouble(), a.aerodynamics.rollingMomentCoefficient);
        const std::vector<double> pose = numbers(p.linkPose.at(linkName));
        QCOMPARE(static_cast<int>(pose.size()), 6);
        const Eigen::Vector3d position(pose[0], pose[1], pose[2]);
        QVERIFY((position - r.position_m).norm() <= 1e-15);
        const Eigen::Vector3d axis = rotationOfRpy(pose[3], pose[4], pose[5]) * Eigen::Vector3d::UnitZ();
        QVERIFY((axis - r.axis.normalized()).norm() < 1e-12);
        mass += p.linkMass.at(linkName).toDouble();
        // The plugin's physics per unit omega^2: force k z_link at the link, drag torque
        // -direction * km * k z_link (direction ccw = +1, cw = -1).
        const double k = plugin.at("motorConstant").toDouble(), km = plugin.at("momentConstant").toDouble();
        const double direction = plugin.at("turningDirection") == "ccw" ? 1 : -1;
        const Eigen::Vector3d force = k * axis;
        fromSdf(0, i) = force.z();
        fromSdf.block<3, 1>(1, i) = position.cross(force) - direction * km * k * axis;
    }
    QVERIFY(std::abs(mass - a.mass_kg) < 1e-12);
    const ActuationMatrix A = actuationMatrix(a);
    QVERIFY((A - fromSdf).cwiseAbs().maxCoeff() <= 1e-12 * A.cwiseAbs().maxCoeff());
}

}  // namespace

class TestExchangeSdf : public QObject {
    Q_OBJECT
private slots:
    void everyBundledProject() {
        int projects = 0;
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            if (entry.path().extension() != ".json") continue;
            checkModel(loadProject(entry.path()).airframe);
            if (QTest::currentTestFailed()) return;
            ++projects;
        }
        QCOMPARE(projects, 7);  // the seven bundled projects
    }

    void cantedFrameWithAnEscapedName() {
        Airframe a = loadProject(sourceTreePath("/projects/hexa-pnpnpn.json")).airframe;
        a.name = "Hexa <canted> & 'tilted' -- 30 deg";
        for (int i = 0; i < a.rotorCount(); ++i) {
            const double cant = (i % 2 ? -1 : 1) * 30 * std::numbers::pi / 180;
            const Eigen::Vector3d radial = a.rotors[i].position_m.normalized();
            a.rotors[i].axis =
                std::cos(cant) * Eigen::Vector3d::UnitZ() + std::sin(cant) * radial.cross(Eigen::Vector3d::UnitZ());
            a.rotors[i].position_m.z() = -0.02;
        }
        a.rotors[3].axis = {0.3, -0.2, -0.9};  // pointing down: pitch near pi
        checkModel(a);
    }

    void tooLightForTheRotorLinksIsRefused() {
        Airframe a = loadProject(sourceTreePath("/projects/octo-ppnnppnn.json")).airframe;
        a.mass_kg = 0.04;
        QVERIFY_THROWS_EXCEPTION(ValidationError, exportSdf(a));
    }
};

QTEST_GUILESS_MAIN(TestExchangeSdf)
#include "test_exchange_sdf.moc"
