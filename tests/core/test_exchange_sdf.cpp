// Gazebo SDF export parsed back as XML: every rotor's link, joint and MulticopterMotorModel plugin, and the
// actuation matrix the plugin's physics gives, equal to the project's, for Gazebo (gz-sim) and Gazebo Classic;
// both loaded by libsdformat (sdf::Root::Load) without errors, the gz model with every element PX4's x500 model
// has, and the classic output byte for byte what it was (tests/core/data/sdf-classic).
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include "core/analysis/actuation.h"
#include "core/exchange/sdf.h"
#include "core/project/project.h"
#include "tests/requirements.h"
#include "tests/test_paths.h"

#ifdef MAVRISK_HAVE_SDFORMAT
#include <sdf/sdf.hh>
#endif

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
            if (tag == "plugin") {  // gz plugins share their name: keyed by their order
                plugin = name + "#" + QString::number(p.plugins.size());
                p.plugins[plugin]["filename"] = xml.attributes().value("filename").toString();
                p.plugins[plugin]["name"] = name;
            }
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

SdfSettings targetOf(GazeboTarget target) {
    SdfSettings s;
    s.target = target;
    return s;
}

void checkModel(const Airframe& a, GazeboTarget target) {
    const bool gz = target == GazeboTarget::Gz;
    const Parsed p = parse(exportSdf(a, targetOf(target)));
    QCOMPARE(p.sdfVersion, gz ? u"1.9"_qs : u"1.6"_qs);
    QCOMPARE(p.modelName, QString::fromStdString(a.name));
    const int n = a.rotorCount();
    QCOMPARE(static_cast<int>(p.plugins.size()), n);
    QCOMPARE(static_cast<int>(p.joints.size()), n);
    QCOMPARE(static_cast<int>(p.linkPose.size()), n + 1);
    double mass = p.linkMass.at("base_link").toDouble();
    ActuationMatrix fromSdf(4, n);
    std::vector<bool> numbered(n, false);
    for (const auto& [name, plugin] : p.plugins) {
        QCOMPARE(plugin.at("filename"),
                 gz ? u"gz-sim-multicopter-motor-model-system"_qs : u"libgazebo_motor_model.so"_qs);
        if (gz) QCOMPARE(plugin.at("name"), u"gz::sim::systems::MulticopterMotorModel"_qs);
        QCOMPARE(plugin.at("commandSubTopic"), gz ? u"command/motor_speed"_qs : u"/gazebo/command/motor_speed"_qs);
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
            for (GazeboTarget target : {GazeboTarget::Gz, GazeboTarget::Classic}) {
                checkModel(loadProject(entry.path()).airframe, target);
                if (QTest::currentTestFailed()) return;
            }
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
        checkModel(a, GazeboTarget::Gz);
        checkModel(a, GazeboTarget::Classic);
    }

    void tooLightForTheRotorLinksIsRefused() {
        Airframe a = loadProject(sourceTreePath("/projects/octo-ppnnppnn.json")).airframe;
        a.mass_kg = 0.04;
        QVERIFY_THROWS_EXCEPTION(ValidationError, exportSdf(a));
        QVERIFY_THROWS_EXCEPTION(ValidationError, exportSdf(a, targetOf(GazeboTarget::Classic)));
    }

    // The classic model is what it was before Gazebo (gz-sim) became the default, byte for byte.
    void classicIsUnchanged() {
        int projects = 0;
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            if (entry.path().extension() != ".json") continue;
            const std::string fixture =
                sourceTreePath("/tests/core/data/sdf-classic/") + entry.path().stem().string() + ".sdf";
            std::ifstream in(fixture, std::ios::binary);
            QVERIFY2(in, fixture.c_str());
            const std::string expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            QVERIFY2(exportSdf(loadProject(entry.path()).airframe, targetOf(GazeboTarget::Classic)) == expected,
                     fixture.c_str());
            ++projects;
        }
        QCOMPARE(projects, 7);
    }

    // Every element of PX4's x500 model (Tools/simulation/gz/models/x500/model.sdf) is in the gz model, at the
    // same place: the model's, base_link's, each rotor link's, joint's and motor plugin's. Left out:
    // use_parent_model_frame (removed from SDF 1.7 on: libsdformat reports it as not defined in SDF 1.9) and the meshes
    // and textures of the visuals (the project has none).
    void gzHasEveryElementOfPx4sX500() {
        const Airframe a = loadProject(sourceTreePath("/projects/quad-pnpn.json")).airframe;
        const QByteArray text = QByteArray::fromStdString(exportSdf(a));
        // Element paths with rotor_i written rotor_N, and the attributes name/filename/type of each tag.
        std::set<QString> paths;
        QXmlStreamReader xml(text);
        QStringList path;
        while (!xml.atEnd()) {
            xml.readNext();
            if (xml.isStartElement()) {
                QString tag = xml.name().toString();
                const QString name = xml.attributes().value("name").toString();
                if (tag == "link" || tag == "joint" || tag == "sensor")
                    tag += "[" + QString(name).replace(QRegularExpression("rotor_[0-9]+"), "rotor_N") + "]";
                path << tag;
                paths.insert(path.join('/'));
            } else if (xml.isEndElement()) {
                path.removeLast();
            }
        }
        QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
        const QString body = "sdf/model/link[base_link]", rotor = "sdf/model/link[rotor_N]",
                      joint = "sdf/model/joint[rotor_N_joint]", plugin = "sdf/model/plugin";
        const QStringList x500 = {"sdf/model/pose",
                                  "sdf/model/self_collide",
                                  "sdf/model/static",
                                  body + "/inertial/mass",
                                  body + "/inertial/inertia/ixx",
                                  body + "/inertial/inertia/ixy",
                                  body + "/inertial/inertia/ixz",
                                  body + "/inertial/inertia/iyy",
                                  body + "/inertial/inertia/iyz",
                                  body + "/inertial/inertia/izz",
                                  body + "/gravity",
                                  body + "/velocity_decay",
                                  body + "/visual/geometry",
                                  body + "/collision/pose",
                                  body + "/collision/geometry/box/size",
                                  body + "/collision/surface/contact/ode/min_depth",
                                  body + "/collision/surface/contact/ode/max_vel",
                                  body + "/collision/surface/friction/ode",
                                  body + "/sensor[imu_sensor]/always_on",
                                  body + "/sensor[imu_sensor]/update_rate",
                                  rotor + "/gravity",
                                  rotor + "/self_collide",
                                  rotor + "/velocity_decay",
                                  rotor + "/pose",
                                  rotor + "/inertial/mass",
                                  rotor + "/inertial/inertia/ixx",
                                  rotor + "/inertial/inertia/iyy",
                                  rotor + "/inertial/inertia/izz",
                                  rotor + "/visual/geometry",
                                  rotor + "/collision/pose",
                                  rotor + "/collision/geometry/box/size",
                                  rotor + "/collision/surface/contact/ode/min_depth",
                                  rotor + "/collision/surface/contact/ode/max_vel",
                                  rotor + "/collision/surface/friction/ode",
                                  joint + "/parent",
                                  joint + "/child",
                                  joint + "/axis/xyz",
                                  joint + "/axis/limit/lower",
                                  joint + "/axis/limit/upper",
                                  joint + "/axis/dynamics/spring_reference",
                                  joint + "/axis/dynamics/spring_stiffness",
                                  plugin + "/jointName",
                                  plugin + "/linkName",
                                  plugin + "/turningDirection",
                                  plugin + "/timeConstantUp",
                                  plugin + "/timeConstantDown",
                                  plugin + "/maxRotVelocity",
                                  plugin + "/motorConstant",
                                  plugin + "/momentConstant",
                                  plugin + "/commandSubTopic",
                                  plugin + "/motorNumber",
                                  plugin + "/rotorDragCoefficient",
                                  plugin + "/rollingMomentCoefficient",
                                  plugin + "/rotorVelocitySlowdownSim",
                                  plugin + "/motorType"};
        for (const QString& p : x500) QVERIFY2(paths.count(p), qPrintable("missing " + p));
        // The sensors PX4's gz bridge reads on base_link, by name.
        for (const char* sensor : {"imu_sensor", "air_pressure_sensor", "magnetometer_sensor", "navsat_sensor"})
            QVERIFY2(paths.count(body + "/sensor[" + sensor + "]"), sensor);
        QVERIFY(!paths.count(joint + "/axis/use_parent_model_frame"));
        QCOMPARE(text.count("name=\"gz::sim::systems::MulticopterMotorModel\""), a.rotorCount());
        QCOMPARE(text.count("<motorType>velocity</motorType>"), a.rotorCount());
    }

    // libsdformat (the parser of Gazebo and gz-sim) loads both models without errors, with unknown elements as
    // errors; the gz model has a collision on every link and the bridge's sensors.
    void loadedByLibsdformat() {
#ifndef MAVRISK_HAVE_SDFORMAT
        MAVRISK_SKIP_WITHOUT(false, "libsdformat (Debian package libsdformat-dev) was not found at configure time");
#else
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        int loaded = 0;
        for (const auto& entry : std::filesystem::directory_iterator(sourceTreePath("/projects"))) {
            if (entry.path().extension() != ".json") continue;
            const Airframe a = loadProject(entry.path()).airframe;
            for (GazeboTarget target : {GazeboTarget::Gz, GazeboTarget::Classic}) {
                const std::string file = dir.filePath(QString::fromStdString(entry.path().stem().string()) + "-" +
                                                      gazeboTargetName(target) + ".sdf")
                                             .toStdString();
                std::ofstream(file) << exportSdf(a, targetOf(target));
                sdf::ParserConfig config;
                config.SetUnrecognizedElementsPolicy(sdf::EnforcementPolicy::ERR);
                config.SetDeprecatedElementsPolicy(sdf::EnforcementPolicy::ERR);
                sdf::Root root;
                const sdf::Errors errors = root.Load(file, config);
                std::string messages;
                for (const sdf::Error& e : errors) messages += e.Message() + "\n";
                QVERIFY2(errors.empty(), (file + ":\n" + messages).c_str());
                const sdf::Model* model = root.Model();
                QVERIFY(model);
                QCOMPARE(model->Name(), a.name);
                QCOMPARE(int(model->LinkCount()), a.rotorCount() + 1);
                QCOMPARE(int(model->JointCount()), a.rotorCount());
                double mass = 0;
                for (uint64_t i = 0; i < model->LinkCount(); ++i) {
                    const sdf::Link* link = model->LinkByIndex(i);
                    mass += link->Inertial().MassMatrix().Mass();
                    if (target == GazeboTarget::Gz) QCOMPARE(int(link->CollisionCount()), 1);
                }
                QVERIFY(std::abs(mass - a.mass_kg) < 1e-12);
                for (uint64_t i = 0; i < model->JointCount(); ++i) {
                    const sdf::Joint* joint = model->JointByIndex(i);
                    QCOMPARE(joint->Type(), sdf::JointType::REVOLUTE);
                    QCOMPARE(joint->ParentLinkName(), std::string("base_link"));
                    QCOMPARE(joint->ChildLinkName(), "rotor_" + std::to_string(i));
                }
                int plugins = 0;
                for (sdf::ElementPtr p = model->Element()->FindElement("plugin"); p; p = p->GetNextElement("plugin"))
                    ++plugins;
                QCOMPARE(plugins, a.rotorCount());
                if (target == GazeboTarget::Gz) {
                    const sdf::Link* base = model->LinkByName("base_link");
                    for (const char* sensor :
                         {"imu_sensor", "air_pressure_sensor", "magnetometer_sensor", "navsat_sensor"})
                        QVERIFY2(base->SensorNameExists(sensor), sensor);
                }
                ++loaded;
            }
        }
        QCOMPARE(loaded, 14);
#endif
    }
};

QTEST_GUILESS_MAIN(TestExchangeSdf)
#include "test_exchange_sdf.moc"
