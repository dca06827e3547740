#include "core/exchange/sdf.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/base/errors.h"
#include "core/exchange/exchange.h"

namespace mavrisk::exchange {

namespace {

std::string num(double v) { return exactNumber(v + 0.0); }

}  // namespace

void sdfRollPitchOfAxis(const Eigen::Vector3d& a, double& roll, double& pitch) {
    // Rz(0) Ry(pitch) Rx(roll) e_z = (cos r sin p, -sin r, cos r cos p).
    roll = std::atan2(-a.y(), std::hypot(a.x(), a.z()));
    pitch = std::atan2(a.x(), a.z());
}

namespace {

std::string exportClassic(const Airframe& airframe, const SdfSettings& s) {
    validateAirframe(airframe);
    const int n = airframe.rotorCount();
    const double baseMass = airframe.mass_kg - n * s.rotorLinkMass_kg;
    if (!(s.rotorLinkMass_kg > 0) || baseMass <= 0)
        throw ValidationError("airframe.mass", num(airframe.mass_kg) + " kg does not exceed the " + std::to_string(n) +
                                                   " rotor links of " + num(s.rotorLinkMass_kg) + " kg");
    // A rotor link needs an inertia: the project's rotor inertia, or the PX4 iris propeller's.
    const double izz = airframe.rotorInertia_kgm2 > 0 ? airframe.rotorInertia_kgm2 : 2.74004e-4;
    const std::string model = xmlText(!s.modelName.empty()     ? s.modelName
                                      : !airframe.name.empty() ? airframe.name
                                                               : "airframe");
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n"
        << "<!-- Gazebo model of '" << xmlCommentText(airframe.name) << "', written by MAV Risk Studio.\n"
        << "     Frame x forward, y left, z up (the project's and Gazebo's). One MulticopterMotorModel per rotor:\n"
        << "     thrust = motorConstant omega^2 along the rotor link's z (the thrust axis), drag torque =\n"
        << "     momentConstant thrust, against the turning direction. The rotor links' masses ("
        << num(s.rotorLinkMass_kg) << " kg each)\n"
        << "     are taken from base_link so the model weighs " << num(airframe.mass_kg)
        << " kg. Add the sensor and MAVLink plugins of\n"
        << "     a PX4 model (e.g. iris); with its mavlink_interface channels at input_offset 0,\n"
        << "     zero_position_armed 0 and input_scaling = maxRotVelocity, PX4's command u gives\n"
        << "     omega = u maxRotVelocity, so thrust = CT u^2 with the CT of mavrisk export px4. -->\n"
        << "<sdf version=\"1.6\">\n"
        << "  <model name=\"" << model << "\">\n"
        << "    <link name=\"base_link\">\n"
        << "      <pose>0 0 0 0 0 0</pose>\n"
        << "      <inertial>\n"
        << "        <pose>0 0 0 0 0 0</pose>\n"
        << "        <mass>" << num(baseMass) << "</mass>\n"
        << "        <inertia>\n"
        << "          <ixx>" << num(airframe.inertia_kgm2[0]) << "</ixx>\n"
        << "          <ixy>0</ixy>\n"
        << "          <ixz>0</ixz>\n"
        << "          <iyy>" << num(airframe.inertia_kgm2[1]) << "</iyy>\n"
        << "          <iyz>0</iyz>\n"
        << "          <izz>" << num(airframe.inertia_kgm2[2]) << "</izz>\n"
        << "        </inertia>\n"
        << "      </inertial>\n"
        << "    </link>\n";
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        double roll = 0, pitch = 0;
        sdfRollPitchOfAxis(r.axis.normalized(), roll, pitch);
        const std::string link = "rotor_" + std::to_string(i);
        out << "    <link name=\"" << link << "\">\n"
            << "      <pose>" << num(r.position_m.x()) << " " << num(r.position_m.y()) << " " << num(r.position_m.z())
            << " " << num(roll) << " " << num(pitch) << " 0</pose>\n"
            << "      <inertial>\n"
            << "        <pose>0 0 0 0 0 0</pose>\n"
            << "        <mass>" << num(s.rotorLinkMass_kg) << "</mass>\n"
            << "        <inertia>\n"
            << "          <ixx>" << num(izz / 2) << "</ixx>\n"
            << "          <ixy>0</ixy>\n"
            << "          <ixz>0</ixz>\n"
            << "          <iyy>" << num(izz / 2) << "</iyy>\n"
            << "          <iyz>0</iyz>\n"
            << "          <izz>" << num(izz) << "</izz>\n"
            << "        </inertia>\n"
            << "      </inertial>\n"
            << "    </link>\n"
            << "    <joint name=\"" << link << "_joint\" type=\"revolute\">\n"
            << "      <child>" << link << "</child>\n"
            << "      <parent>base_link</parent>\n"
            << "      <axis>\n"
            << "        <xyz>0 0 1</xyz>\n"
            << "        <limit>\n"
            << "          <lower>-1e+16</lower>\n"
            << "          <upper>1e+16</upper>\n"
            << "        </limit>\n"
            << "        <dynamics>\n"
            << "          <spring_reference>0</spring_reference>\n"
            << "          <spring_stiffness>0</spring_stiffness>\n"
            << "        </dynamics>\n"
            << "      </axis>\n"
            << "    </joint>\n";
    }
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        const std::string link = "rotor_" + std::to_string(i);
        out << "    <plugin name=\"" << link << "_motor_model\" filename=\"libgazebo_motor_model.so\">\n"
            << "      <robotNamespace></robotNamespace>\n"
            << "      <jointName>" << link << "_joint</jointName>\n"
            << "      <linkName>" << link << "</linkName>\n"
            << "      <turningDirection>" << (r.spin == Spin::CCW ? "ccw" : "cw") << "</turningDirection>\n"
            << "      <timeConstantUp>" << num(s.timeConstantUp_s) << "</timeConstantUp>\n"
            << "      <timeConstantDown>" << num(s.timeConstantDown_s) << "</timeConstantDown>\n"
            << "      <maxRotVelocity>" << num(r.omegaMax_radps) << "</maxRotVelocity>\n"
            << "      <motorConstant>" << num(r.effectiveThrustCoefficient()) << "</motorConstant>\n"
            << "      <momentConstant>" << num(r.dragCoefficient / r.effectiveThrustCoefficient())
            << "</momentConstant>\n"
            << "      <commandSubTopic>/gazebo/command/motor_speed</commandSubTopic>\n"
            << "      <motorNumber>" << i << "</motorNumber>\n"
            << "      <rotorDragCoefficient>" << num(airframe.aerodynamics.rotorDragCoefficient)
            << "</rotorDragCoefficient>\n"
            << "      <rollingMomentCoefficient>" << num(airframe.aerodynamics.rollingMomentCoefficient)
            << "</rollingMomentCoefficient>\n"
            << "      <motorSpeedPubTopic>/motor_speed/" << i << "</motorSpeedPubTopic>\n"
            << "      <rotorVelocitySlowdownSim>" << num(s.rotorVelocitySlowdownSim) << "</rotorVelocitySlowdownSim>\n"
            << "    </plugin>\n";
    }
    out << "  </model>\n</sdf>\n";
    return out.str();
}

// The surface block of every collision (PX4's x500: a contact depth of 1 mm, no bounce velocity).
const char* const kSurface =
    "        <surface>\n"
    "          <contact>\n"
    "            <ode>\n"
    "              <min_depth>0.001</min_depth>\n"
    "              <max_vel>0</max_vel>\n"
    "            </ode>\n"
    "          </contact>\n"
    "          <friction>\n"
    "            <ode/>\n"
    "          </friction>\n"
    "        </surface>\n";

void writeInertia(std::ostringstream& out, double mass, double ixx, double iyy, double izz) {
    out << "      <inertial>\n"
        << "        <pose>0 0 0 0 0 0</pose>\n"
        << "        <mass>" << num(mass) << "</mass>\n"
        << "        <inertia>\n"
        << "          <ixx>" << num(ixx) << "</ixx>\n"
        << "          <ixy>0</ixy>\n"
        << "          <ixz>0</ixz>\n"
        << "          <iyy>" << num(iyy) << "</iyy>\n"
        << "          <iyz>0</iyz>\n"
        << "          <izz>" << num(izz) << "</izz>\n"
        << "        </inertia>\n"
        << "      </inertial>\n";
}

void writeBox(std::ostringstream& out, const std::string& name, const Eigen::Vector3d& size) {
    out << "      <collision name=\"" << name << "\">\n"
        << "        <pose>0 0 0 0 0 0</pose>\n"
        << "        <geometry>\n"
        << "          <box>\n"
        << "            <size>" << num(size.x()) << " " << num(size.y()) << " " << num(size.z()) << "</size>\n"
        << "          </box>\n"
        << "        </geometry>\n"
        << kSurface << "      </collision>\n";
}

void writeSensor(std::ostringstream& out, const char* name, const char* type, int rate_Hz) {
    out << "      <sensor name=\"" << name << "\" type=\"" << type << "\">\n"
        << "        <always_on>1</always_on>\n"
        << "        <update_rate>" << rate_Hz << "</update_rate>\n"
        << "      </sensor>\n";
}

std::string exportGz(const Airframe& airframe, const SdfSettings& s) {
    validateAirframe(airframe);
    const int n = airframe.rotorCount();
    const double baseMass = airframe.mass_kg - n * s.rotorLinkMass_kg;
    if (!(s.rotorLinkMass_kg > 0) || baseMass <= 0)
        throw ValidationError("airframe.mass", num(airframe.mass_kg) + " kg does not exceed the " + std::to_string(n) +
                                                   " rotor links of " + num(s.rotorLinkMass_kg) + " kg");
    const double izz = airframe.rotorInertia_kgm2 > 0 ? airframe.rotorInertia_kgm2 : 2.74004e-4;
    const std::string model = xmlText(!s.modelName.empty()     ? s.modelName
                                      : !airframe.name.empty() ? airframe.name
                                                               : "airframe");
    // The frame's extent: the base collision box spans the rotors' hub positions, the rotor boxes a
    // propeller each (the project's rotor radius, else a fraction of the shortest arm).
    double extentX = 0, extentY = 0, shortestArm = 0, lowest = 0;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = airframe.rotors[i].position_m;
        extentX = std::max(extentX, std::abs(p.x()));
        extentY = std::max(extentY, std::abs(p.y()));
        const double arm = p.head<2>().norm();
        if (arm > 0 && (shortestArm == 0 || arm < shortestArm)) shortestArm = arm;
    }
    const double diameter = airframe.aerodynamics.rotorRadius_m > 0 ? 2 * airframe.aerodynamics.rotorRadius_m
                            : shortestArm > 0                       ? s.propellerDiameterFraction * shortestArm
                                                                    : 0.1;
    const double bodyHeight = 0.05;
    const Eigen::Vector3d body(std::max(2 * extentX, 0.05), std::max(2 * extentY, 0.05), bodyHeight);
    const Eigen::Vector3d blade(diameter, diameter / 16, 0.001);
    lowest = -bodyHeight / 2;
    for (int i = 0; i < n; ++i) lowest = std::min(lowest, airframe.rotors[i].position_m.z() - diameter / 2);

    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n"
        << "<!-- Gazebo (gz-sim) model of '" << xmlCommentText(airframe.name) << "', written by MAV Risk Studio.\n"
        << "     Frame x forward, y left, z up (the project's and Gazebo's). One MulticopterMotorModel per rotor:\n"
        << "     thrust = motorConstant omega^2 along the rotor link's z (the thrust axis), drag torque =\n"
        << "     momentConstant thrust, against the turning direction. The rotor links' masses ("
        << num(s.rotorLinkMass_kg) << " kg each)\n"
        << "     are taken from base_link so the model weighs " << num(airframe.mass_kg) << " kg.\n"
        << "     PX4's gz bridge publishes rotor speeds [rad/s] on /<model>/command/motor_speed and reads the\n"
        << "     base_link sensors imu_sensor, air_pressure_sensor, magnetometer_sensor and navsat_sensor; set\n"
        << "     SIM_GZ_EC_FUNCi = 100 + i, SIM_GZ_EC_MINi = 0 and SIM_GZ_EC_MAXi = maxRotVelocity of rotor i,\n"
        << "     so PX4's command u gives omega = u maxRotVelocity and thrust = CT u^2 with the CT of\n"
        << "     mavrisk export px4. -->\n"
        << "<sdf version=\"1.9\">\n"
        << "  <model name=\"" << model << "\">\n"
        << "    <pose>0 0 " << num(-lowest) << " 0 0 0</pose>\n"
        << "    <self_collide>false</self_collide>\n"
        << "    <static>false</static>\n"
        << "    <link name=\"base_link\">\n"
        << "      <pose>0 0 0 0 0 0</pose>\n";
    writeInertia(out, baseMass, airframe.inertia_kgm2[0], airframe.inertia_kgm2[1], airframe.inertia_kgm2[2]);
    out << "      <gravity>true</gravity>\n"
        << "      <velocity_decay/>\n"
        << "      <visual name=\"base_link_visual\">\n"
        << "        <geometry>\n"
        << "          <box>\n"
        << "            <size>" << num(body.x()) << " " << num(body.y()) << " " << num(body.z()) << "</size>\n"
        << "          </box>\n"
        << "        </geometry>\n"
        << "      </visual>\n";
    writeBox(out, "base_link_collision", body);
    writeSensor(out, "imu_sensor", "imu", 250);
    writeSensor(out, "air_pressure_sensor", "air_pressure", 50);
    writeSensor(out, "magnetometer_sensor", "magnetometer", 100);
    writeSensor(out, "navsat_sensor", "navsat", 30);
    out << "    </link>\n";
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        double roll = 0, pitch = 0;
        sdfRollPitchOfAxis(r.axis.normalized(), roll, pitch);
        const std::string link = "rotor_" + std::to_string(i);
        out << "    <link name=\"" << link << "\">\n"
            << "      <pose>" << num(r.position_m.x()) << " " << num(r.position_m.y()) << " " << num(r.position_m.z())
            << " " << num(roll) << " " << num(pitch) << " 0</pose>\n"
            << "      <gravity>true</gravity>\n"
            << "      <self_collide>false</self_collide>\n"
            << "      <velocity_decay/>\n";
        writeInertia(out, s.rotorLinkMass_kg, izz / 2, izz / 2, izz);
        out << "      <visual name=\"" << link << "_visual\">\n"
            << "        <geometry>\n"
            << "          <cylinder>\n"
            << "            <radius>" << num(diameter / 2) << "</radius>\n"
            << "            <length>0.002</length>\n"
            << "          </cylinder>\n"
            << "        </geometry>\n"
            << "      </visual>\n";
        writeBox(out, link + "_collision", blade);
        out << "    </link>\n"
            << "    <joint name=\"" << link << "_joint\" type=\"revolute\">\n"
            << "      <parent>base_link</parent>\n"
            << "      <child>" << link << "</child>\n"
            << "      <axis>\n"
            << "        <xyz>0 0 1</xyz>\n"
            << "        <limit>\n"
            << "          <lower>-1e+16</lower>\n"
            << "          <upper>1e+16</upper>\n"
            << "        </limit>\n"
            << "        <dynamics>\n"
            << "          <spring_reference>0</spring_reference>\n"
            << "          <spring_stiffness>0</spring_stiffness>\n"
            << "        </dynamics>\n"
            << "      </axis>\n"
            << "    </joint>\n";
    }
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        const std::string link = "rotor_" + std::to_string(i);
        out << "    <plugin filename=\"gz-sim-multicopter-motor-model-system\" "
               "name=\"gz::sim::systems::MulticopterMotorModel\">\n"
            << "      <jointName>" << link << "_joint</jointName>\n"
            << "      <linkName>" << link << "</linkName>\n"
            << "      <turningDirection>" << (r.spin == Spin::CCW ? "ccw" : "cw") << "</turningDirection>\n"
            << "      <timeConstantUp>" << num(s.timeConstantUp_s) << "</timeConstantUp>\n"
            << "      <timeConstantDown>" << num(s.timeConstantDown_s) << "</timeConstantDown>\n"
            << "      <maxRotVelocity>" << num(r.omegaMax_radps) << "</maxRotVelocity>\n"
            << "      <motorConstant>" << num(r.effectiveThrustCoefficient()) << "</motorConstant>\n"
            << "      <momentConstant>" << num(r.dragCoefficient / r.effectiveThrustCoefficient())
            << "</momentConstant>\n"
            << "      <commandSubTopic>command/motor_speed</commandSubTopic>\n"
            << "      <motorNumber>" << i << "</motorNumber>\n"
            << "      <rotorDragCoefficient>" << num(airframe.aerodynamics.rotorDragCoefficient)
            << "</rotorDragCoefficient>\n"
            << "      <rollingMomentCoefficient>" << num(airframe.aerodynamics.rollingMomentCoefficient)
            << "</rollingMomentCoefficient>\n"
            << "      <rotorVelocitySlowdownSim>" << num(s.rotorVelocitySlowdownSim) << "</rotorVelocitySlowdownSim>\n"
            << "      <motorType>velocity</motorType>\n"
            << "    </plugin>\n";
    }
    out << "  </model>\n</sdf>\n";
    return out.str();
}

}  // namespace

const char* gazeboTargetName(GazeboTarget target) { return target == GazeboTarget::Classic ? "classic" : "gz"; }

std::string exportSdf(const Airframe& airframe, const SdfSettings& settings) {
    return settings.target == GazeboTarget::Classic ? exportClassic(airframe, settings) : exportGz(airframe, settings);
}

}  // namespace mavrisk::exchange
