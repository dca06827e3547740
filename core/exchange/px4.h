#pragma once
// PX4 control-allocation geometry (CA_ROTOR_COUNT, CA_ROTORn_PX/PY/PZ, AX/AY/AZ, CT, KM), both
// ways, as a QGroundControl parameter file or a `param set` script. Frame FRD <-> the project's
// x forward, y left, z up: (x, y, z) -> (x, -y, -z); CT = b omega_max^2; KM = +d/b for CCW rotors,
// -d/b for CW ones (docs/flight-stacks.md).
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/exchange/exchange.h"

namespace mavrisk::exchange {

enum class Px4Format {
    QgcParameterFile,  // "1<TAB>1<TAB>CA_ROTOR0_PX<TAB>0.15<TAB>9" lines (vehicle, component, name, value, type)
    ParamScript,       // "param set-default CA_ROTOR0_PX 0.15" lines, as in PX4's airframe files
};

// The rotors' geometry and coefficients; mass, inertia, omega_max and capacities are written as
// comments only (PX4 does not carry them). Throws ValidationError for an invalid airframe.
std::string exportPx4(const Airframe& airframe, Px4Format format);

// What a re-import of exportPx4's file (given the airframe's mass, inertia and M1's omega_max as
// flags) does not give back, one note per kind of value (lostValues): per-rotor omega_max and b
// (PX4 carries CT = b omega_max^2 only), capacities, rotor inertia, aerodynamics.
std::vector<std::string> px4ExportLosses(const Airframe& airframe);

// Reads either format (detected from the first line that is not blank or a comment). Parameters
// a file does not set take PX4's defaults (PX/PY/PZ/AX/AY 0, AZ -1, CT 6.5, KM 0.05); other
// parameters are ignored, and so are, in a QGC file (a vehicle's full dump lists every rotor slot),
// rotor indices at or above CA_ROTOR_COUNT. Errors (ValidationError, "SOURCE:LINE: PARAMETER: problem"): a
// missing or out-of-range CA_ROTOR_COUNT, in a script a rotor index at or above it, a rotor below it with no
// parameter, a parameter set twice, a value that is not a number, a zero axis, CT <= 0, KM = 0.
ImportResult importPx4(const std::string& text, const std::string& source, const ImportSettings& settings);

}  // namespace mavrisk::exchange
