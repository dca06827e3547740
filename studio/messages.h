#pragma once
// Messages for a person at the studio. The engine names fields by their 0-based JSON path
// ("airframe.rotors[0].thrust_coefficient"), which the CLI and the tests rely on; the studio counts
// rotors and waypoints from 1 (M1, waypoint 1). humanMessage() names both: "M1 thrust coefficient
// (airframe.rotors[0].thrust_coefficient): must be positive, got -1".
#include <QString>

#include <exception>
#include <string>
#include "core/airframe.h"
#include "core/faults.h"

namespace mavrisk::widgets {

// The 1-based name of an indexed field, or an empty string when the field has no such name:
// airframe.rotors[i].key[k] -> "M<i+1> key <x|y|z>", mission.waypoints[i].q[k] -> "waypoint <i+1>
// <x|y|z|psi>", mission.waypoints[i].key -> "waypoint <i+1> key", planner.rotor_failure_probability[i]
// -> "M<i+1> failure probability".
QString humanField(const std::string& field);

// e.what(), with the field of a ValidationError given its 1-based name in front of the path.
QString humanMessage(const std::exception& e);

// The name of a fault case as the studio shows it: the case without faults is "healthy" only when
// every rotor of the airframe is at full capacity; otherwise it is the base airframe with its own
// failed or weakened rotors named ("base (M3 failed, M5 at 50 %)").
QString faultCaseName(const FaultCase& fault, const Airframe& airframe);

}  // namespace mavrisk::widgets
