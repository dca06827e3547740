#pragma once
// The air of a flight in the CLI (simulate, campaign): --aerodynamics on|off, --wind VX,VY,VZ,
// --turbulence light|moderate|severe and --turbulence-seed N over the simulation block's.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "app/cli.h"
#include "core/sim/aerodynamics.h"

namespace mavrisk::cli {

struct AirOptions {
    std::optional<bool> aerodynamics;
    std::optional<Eigen::Vector3d> wind_mps;
    std::optional<sim::TurbulenceIntensity> turbulence;
    std::optional<std::uint64_t> turbulenceSeed;
    bool any() const { return aerodynamics || wind_mps || turbulence || turbulenceSeed; }
};

// One of the options at args[i] (false when it is none of them); a bad value is a ValidationError
// naming the option and its range.
bool takeAirOption(const Args& args, std::size_t& i, AirOptions& options);
// `air` (the simulation block's) with the options: --aerodynamics off is the vacuum, --wind and
// --turbulence turn the aerodynamics on. ValidationError naming the option for a contradiction.
sim::AerodynamicsSettings applyAirOptions(const AirOptions& options, sim::AerodynamicsSettings air);

// Three numbers VX,VY,VZ [m/s], at most sim::kMaxWindSpeed_mps in magnitude; ValidationError naming
// `option` otherwise.
Eigen::Vector3d parseWindVector(const std::string& text, const std::string& option);

// `help` with the options' usage lines in place of its "%s".
std::string withAirOptionsHelp(const char* help);

}  // namespace mavrisk::cli
