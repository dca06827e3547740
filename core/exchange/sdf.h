#pragma once
// Gazebo SDF models of an airframe (docs/flight-stacks.md#gazebo): base_link, one rotor_i link and revolute
// joint per rotor with the link's z axis along the rotor's thrust axis, and one MulticopterMotorModel per rotor
// with turningDirection (spin), motorConstant (b), momentConstant (d/b), maxRotVelocity (omega_max).
// - Gz (default): Gazebo (gz-sim) as PX4's gz simulation spawns it: SDF 1.9, gz::sim::systems::MulticopterMotorModel,
//   inertials and collisions on every link, the sensors PX4's gz bridge reads on base_link (imu_sensor,
//   air_pressure_sensor, magnetometer_sensor, navsat_sensor) and the motor command topic it publishes
//   (/<model>/command/motor_speed).
// - Classic: Gazebo Classic's SDF 1.6 with PX4-SITL_gazebo-classic's libgazebo_motor_model.so.
#include <string>

#include "core/analysis/airframe.h"

namespace mavrisk::exchange {

enum class GazeboTarget { Gz, Classic };

struct SdfSettings {
    GazeboTarget target = GazeboTarget::Gz;
    std::string modelName;               // empty: the airframe's name
    double rotorLinkMass_kg = 0.005;     // taken out of the base link's mass, so the model weighs m
    double timeConstantUp_s = 1.0 / 80;  // the plugin's defaults: the project has no motor lag
    double timeConstantDown_s = 1.0 / 40;
    double rotorVelocitySlowdownSim = 10;
    // Gz: the propeller diameter of the rotor links' collision boxes when the project has no rotor radius
    // (aerodynamics.rotor_radius), as a fraction of the shortest distance from a rotor to the body origin.
    double propellerDiameterFraction = 0.5;
};

const char* gazeboTargetName(GazeboTarget target);  // "gz" / "classic"

// Throws ValidationError for an invalid airframe or one whose mass does not exceed the rotor links'.
std::string exportSdf(const Airframe& airframe, const SdfSettings& settings = {});

// Roll and pitch (SDF pose, extrinsic x then y) that turn a link's z axis onto the unit vector a.
void sdfRollPitchOfAxis(const Eigen::Vector3d& a, double& roll, double& pitch);

}  // namespace mavrisk::exchange
