#pragma once
// Airframes in and out of flight stacks and simulators (docs/flight-stacks.md): shared settings and helpers.
// Conventions and the field-by-field mapping are in docs/flight-stacks.md.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/base/errors.h"

namespace mavrisk::exchange {

// What a flight-stack file does not carry, given on import (documented defaults: the paper's
// octocopter, Sec. 3.3.3).
struct ImportSettings {
    std::string name;  // airframe name; empty: taken from the file name by the caller
    double mass_kg = 1.8;
    Eigen::Vector3d inertia_kgm2{0.0429, 0.0429, 0.0748};
    double gravity_mps2 = 9.81;
    double rotorInertia_kgm2 = 0;  // PX4/ArduPilot do not carry it: gyroscopic term off
    // b and omega_max: PX4 carries CT = b omega_max^2 only, so one of them fixes the other; with
    // neither, omega_max = kDefaultOmegaMax. ArduPilot carries neither (defaults below).
    std::optional<double> omegaMax_radps;
    std::optional<double> thrustCoefficient;
    // ArduPilot only: the factors carry no length and no drag/thrust ratio.
    std::optional<double> dragCoefficient;
    std::optional<double> armLength_m;
    // ArduPilot only: the factors carry no height; motors at one x, y are stacked this far apart.
    std::optional<double> coaxialSpacing_m;
};
constexpr double kDefaultOmegaMax = 874;                 // rad/s, the paper's octocopter
constexpr double kDefaultThrustCoefficient = 8.5485e-6;  // N s^2/rad^2 (ArduPilot import)
constexpr double kDefaultDragCoefficient = 1.3678e-7;    // N m s^2/rad^2 (ArduPilot import)
constexpr double kDefaultArmLength = 0.211;              // m (ArduPilot import)
constexpr double kDefaultCoaxialSpacing = 0.1;           // m between stacked rotors (ArduPilot import)

// An import: the airframe and the values that were not in the file (taken from the settings or
// their defaults), one sentence each, for the caller to show.
struct ImportResult {
    Airframe airframe;
    std::string format;  // "qgc-parameter-file", "param-script", "ardupilot-scripting-matrix"
    std::vector<std::string> notes;
};

// Why a target cannot give a kind of rotor value back, for lostValues; empty: it always can.
struct LostValueReasons {
    std::string position, height, axis, thrustCoefficient, dragCoefficient, omegaMax;
};
// What a re-import of an export does not give back, one note per kind of value: the rotors in user
// terms (M1, M3), the first one's value and what comes back, and why. rotorOf[k] is the original
// rotor of the re-imported rotor k (rotors left out of the export are noted by the caller). Mass
// and inertia are not compared: every import takes them as flags.
std::vector<std::string> lostValues(const Airframe& original, const std::vector<int>& rotorOf, const Airframe& back,
                                    const LostValueReasons& why);

// Throws ValidationError(parameter, problem) with the message "SOURCE:LINE: PARAMETER: problem"
// (LINE 0: no line, "SOURCE: PARAMETER: problem").
[[noreturn]] void failAt(const std::string& source, int line, const std::string& parameter, const std::string& problem);

// Shortest text that reads back to the same double ("%.17g" trimmed when a shorter one does).
std::string exactNumber(double v);
// Parses a whole token as a finite double; false when it is not one.
bool parseNumber(const std::string& token, double& value);
// The file name without folder and extension ("a/quad_x.params" -> "quad_x").
std::string stemOf(const std::string& path);
// s without leading and trailing spaces, tabs and carriage returns.
std::string trimmed(const std::string& s);

// Names and text in the files written, escaped for each target so that its own parser reads them
// (control characters, quotes and invalid UTF-8 included):
// one comment line of any target (PX4 `#`, Lua `--`): control characters and invalid UTF-8 as
// the four characters \xNN, so the text cannot end its line.
std::string commentText(const std::string& s);
// A Lua string literal with its quotes: ", \ and every control character or byte of invalid
// UTF-8 as \ddd, which lua5.4 (and importArdupilot) read back as the same bytes.
std::string luaStringLiteral(const std::string& s);
// XML character data or attribute value: & < > " ' as entities, control characters (which XML 1.0
// cannot carry, not even as references) and invalid UTF-8 as the text \xNN.
std::string xmlText(const std::string& s);
// Text inside <!-- -->: xmlText without "--" and not ending in '-'.
std::string xmlCommentText(const std::string& s);

// The candidate closest to `name` by edit distance (the first of equals); empty when there is none.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

// validateAirframe for an imported airframe: a problem of rotor i is reported at lineOfRotor[i] of
// the source and names the rotor in user terms ("frame.lua:5: M5 position: coincides with ...").
void validateImportedAirframe(const Airframe& airframe, const std::string& source, const std::vector<int>& lineOfRotor);

// Checks the settings themselves (positive, finite); names the command-line flag.
void validateImportSettings(const ImportSettings& settings);

}  // namespace mavrisk::exchange
