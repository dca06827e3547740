#include "app/cli_air.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace mavrisk::cli {

namespace {

const char* const kAirOptionsHelp =
    "  --aerodynamics on|off  body and rotor drag and ground effect (the airframe's coefficients,\n"
    "                    docs/engine.md); off (the default unless the simulation block turns it on):\n"
    "                    the paper's vacuum. --wind and --turbulence turn it on\n"
    "  --wind VX,VY,VZ   steady wind in {g} (ENU, z up) [m/s], at most 50 m/s in magnitude\n"
    "  --turbulence I    Dryden turbulence (MIL-F-8785C low altitude) of intensity light, moderate or\n"
    "                    severe (wind at 6 m of 15, 30, 45 kt); needs --turbulence-seed unless the\n"
    "                    simulation block gives one\n"
    "  --turbulence-seed N  seed of the turbulence (a whole number >= 0)\n";

}  // namespace

Eigen::Vector3d parseWindVector(const std::string& text, const std::string& option) {
    const ValidationError bad(
        option, "needs three numbers VX,VY,VZ [m/s] (e.g. 5,0,0), got '" + printableText(text.substr(0, 60)) + "'");
    std::vector<std::string> items;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
    if (items.size() != 3 || text.back() == ',') throw bad;
    Eigen::Vector3d wind;
    for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        wind[k] = std::strtod(items[k].c_str(), &end);
        if (items[k].empty() || *end != '\0' || !std::isfinite(wind[k])) throw bad;
    }
    if (wind.norm() > sim::kMaxWindSpeed_mps)
        throw ValidationError(option, "must be at most 50 m/s in magnitude (a plausible wind), got " +
                                          printfNumber("%.6g", wind.norm()) + " m/s");
    return wind;
}

namespace {

Eigen::Vector3d parseWindOption(const std::string& text) { return parseWindVector(text, "--wind"); }

}  // namespace

std::string withAirOptionsHelp(const char* help) {
    std::string text = help;
    const std::size_t at = text.find("%s");
    if (at != std::string::npos) text.replace(at, 2, kAirOptionsHelp);
    return text;
}

bool takeAirOption(const Args& args, std::size_t& i, AirOptions& o) {
    std::string value;
    if (takeValue(args, i, "--aerodynamics", value)) {
        if (value != "on" && value != "off")
            throw ValidationError("--aerodynamics",
                                  "must be on or off, got '" + printableText(value.substr(0, 40)) + "'");
        o.aerodynamics = value == "on";
    } else if (takeValue(args, i, "--wind", value)) {
        o.wind_mps = parseWindOption(value);
    } else if (takeValue(args, i, "--turbulence", value)) {
        o.turbulence = sim::parseTurbulenceIntensity(value, "--turbulence");
    } else if (takeValue(args, i, "--turbulence-seed", value)) {
        if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 19)
            throw ValidationError("--turbulence-seed",
                                  "must be a whole number >= 0, got '" + printableText(value.substr(0, 40)) + "'");
        o.turbulenceSeed = std::strtoull(value.c_str(), nullptr, 10);
    } else {
        return false;
    }
    return true;
}

sim::AerodynamicsSettings applyAirOptions(const AirOptions& o, sim::AerodynamicsSettings air) {
    if (o.aerodynamics && !*o.aerodynamics) {
        if (o.wind_mps || o.turbulence || o.turbulenceSeed)
            throw ValidationError("--aerodynamics",
                                  "off is the vacuum: it excludes --wind, --turbulence and "
                                  "--turbulence-seed");
        return {};
    }
    if (o.aerodynamics || o.wind_mps || o.turbulence) air.enabled = true;
    if (o.wind_mps) air.wind_mps = *o.wind_mps;
    if (o.turbulence) {
        air.turbulence.enabled = true;
        air.turbulence.intensity = *o.turbulence;
    }
    if (o.turbulenceSeed) {
        if (!air.turbulence.enabled)
            throw ValidationError("--turbulence-seed", "needs turbulence (--turbulence or the simulation block's)");
        air.turbulence.seed = *o.turbulenceSeed;
    }
    if (air.turbulence.enabled && !air.turbulence.seed)
        throw ValidationError("--turbulence-seed",
                              "is required with turbulence (a whole number >= 0): a flight is "
                              "reproducible by its settings");
    return air;
}

}  // namespace mavrisk::cli
