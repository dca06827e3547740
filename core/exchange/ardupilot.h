#pragma once
// ArduPilot scripting motor matrix (FRAME_CLASS 15): MotorsMatrix:add_motor_raw(motor, roll, pitch,
// yaw, testing_order) lines, plus MotorsMatrix:set_throttle_factor(motor, factor) where a rotor's
// thrust differs, with the factors normalised as AP_MotorsMatrix::normalise_rpy_factors leaves
// them. roll = tau_x, pitch = -tau_y, yaw = -tau_z, throttle = T of the project's actuation matrix
// column (FRD torques; docs/flight-stacks.md).
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/exchange/exchange.h"

namespace mavrisk::exchange {

struct MotorFactors {
    double roll = 0, pitch = 0, yaw = 0, throttle = 1;
    int testingOrder = 0;
};

// ArduPilot's normalise_rpy_factors: roll, pitch and yaw each divided by their largest magnitude
// over the motors and halved (largest 0.5), throttle divided by its largest value and clipped at 0.
void normaliseLikeArduPilot(std::vector<MotorFactors>& motors);

// The rotors that go into ArduPilot's matrix, in order: those whose thrust axis is within 60 degrees
// of up. A VTOL's pusher (axis along x) is left out: the matrix mixes every motor into roll, pitch,
// yaw and throttle, and ArduPilot drives a forward motor as a separate output.
std::vector<int> ardupilotMotorRotors(const Airframe& airframe);
// The factors of those rotors, normalised; motor n is the n-th of them and is tested n+1-th.
// Throws ValidationError for an invalid airframe or one with no upward thrust.
std::vector<MotorFactors> ardupilotFactors(const Airframe& airframe);
std::string exportArdupilot(const Airframe& airframe);
// What a re-import of exportArdupilot's file (given the arm length of the farthest rotor, the
// largest b and d, M1's omega_max, mass and inertia as flags) does not give back, one note per
// kind of value (lostValues), and each rotor left out of the matrix.
std::vector<std::string> ardupilotExportLosses(const Airframe& airframe);

// Reads add_motor_raw / set_throttle_factor / init / set_frame_string lines and `--` comments;
// anything else is an unknown call (ValidationError "SOURCE:LINE: CALL: problem"), as are
// non-literal arguments, a motor added twice or missing, init disagreeing with the motors, a
// zero yaw factor (no spin) and a throttle factor <= 0. The factors give a planar frame with
// vertical axes: x = 2 pitch / throttle * L_x, y = 2 roll / throttle * L_y, where L_x, L_y put
// the rotors on the circle of radius --arm-length when they fit one (else L_x = L_y, farthest
// rotor at the arm length); b = B throttle, d = D |yaw| / 0.5, spin CCW for yaw > 0.
ImportResult importArdupilot(const std::string& text, const std::string& source, const ImportSettings& settings);

}  // namespace mavrisk::exchange
