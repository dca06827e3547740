#include "core/exchange/px4.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "core/analysis/actuation.h"

namespace mavrisk::exchange {

namespace {

// PX4's control_allocator module.yaml defaults.
constexpr double kPx4DefaultCt = 6.5, kPx4DefaultKm = 0.05, kPx4DefaultAz = -1.0;

const std::array<const char*, 8> kFields = {"PX", "PY", "PZ", "AX", "AY", "AZ", "CT", "KM"};

std::string rotorParam(int i, const char* field) { return "CA_ROTOR" + std::to_string(i) + "_" + field; }

struct Param {
    std::string value;
    int line = 0;
};

void splitWords(const std::string& s, std::vector<std::string>& words) {
    words.clear();
    std::istringstream in(s);
    for (std::string w; in >> w;) words.push_back(w);
}

bool isInteger(const std::string& s) {
    if (s.empty()) return false;
    for (char c : s)
        if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return true;
}

}  // namespace

std::string exportPx4(const Airframe& airframe, Px4Format format) {
    validateAirframe(airframe);
    std::ostringstream out;
    const bool qgc = format == Px4Format::QgcParameterFile;
    const int n = airframe.rotorCount();
    out << (qgc ? "# Onboard parameters for Vehicle 1\n#\n# Stack: PX4 Pro\n# Vehicle: Multi-Rotor\n#\n"
                : "#!/bin/sh\n#\n");
    out << "# PX4 control-allocation geometry of '" << commentText(airframe.name) << "', written by MAV Risk Studio.\n"
        << "# Body frame FRD (x forward, y right, z down); CT = b omega_max^2 [N] with u = omega/omega_max;\n"
        << "# KM = d/b [m], positive for counter-clockwise rotors. PX4 does not carry these values; give\n"
        << "# them back on import (mavrisk import px4 FILE --mass ... --inertia ... --omega-max ...):\n"
        << "#   mass " << exactNumber(airframe.mass_kg) << " kg, inertia " << exactNumber(airframe.inertia_kgm2[0])
        << "," << exactNumber(airframe.inertia_kgm2[1]) << "," << exactNumber(airframe.inertia_kgm2[2])
        << " kg m^2, gravity " << exactNumber(airframe.gravity_mps2) << " m/s^2\n";
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        out << "#   rotor " << i << " (M" << i + 1 << "): omega_max " << exactNumber(r.omegaMax_radps) << " rad/s, b "
            << exactNumber(r.thrustCoefficient) << ", d " << exactNumber(r.dragCoefficient) << ", " << spinName(r.spin);
        if (r.capacity != 1)
            out << ", capacity " << exactNumber(r.capacity) << " (not exported: PX4 has no fault state)";
        if (r.coaxialEfficiency != 1) out << ", coaxial efficiency " << exactNumber(r.coaxialEfficiency) << " (in CT)";
        out << "\n";
    }
    if (qgc) out << "#\n# Vehicle-Id Component-Id Name Value Type\n";
    auto emit = [&](const std::string& name, const std::string& value, bool integer) {
        if (qgc)
            out << "1\t1\t" << name << "\t" << value << "\t" << (integer ? 6 : 9) << "\n";
        else
            out << "param set-default " << name << " " << value << "\n";
    };
    emit("CA_AIRFRAME", "0", true);
    emit("CA_ROTOR_COUNT", std::to_string(n), true);
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        const Eigen::Vector3d a = r.axis.normalized();
        // FLU -> FRD: a rotation by pi about x, so cross products (moments) map the same way.
        const double values[8] = {
            r.position_m.x(),
            -r.position_m.y(),
            -r.position_m.z(),
            a.x(),
            -a.y(),
            -a.z(),
            r.effectiveThrustCoefficient() * r.omegaMax_radps * r.omegaMax_radps,
            (r.spin == Spin::CCW ? 1.0 : -1.0) * r.dragCoefficient / r.effectiveThrustCoefficient()};
        for (int f = 0; f < 8; ++f) emit(rotorParam(i, kFields[f]), exactNumber(values[f] + 0.0), false);
    }
    return out.str();
}

namespace {

// PX4's CA_AIRFRAME values (control_allocator module.yaml); the import reads 0 and 2.
std::string px4AirframeName(int value) {
    static const char* const names[] = {"Multirotor",
                                        "Fixed-wing",
                                        "Standard VTOL",
                                        "Tiltrotor VTOL",
                                        "Tailsitter VTOL",
                                        "Rover (Ackermann)",
                                        "Rover (Differential)",
                                        "Motors (6DOF)",
                                        "Multirotor with Tilt",
                                        "Custom",
                                        "Helicopter (tail ESC)",
                                        "Helicopter (tail Servo)",
                                        "Helicopter (Coaxial)"};
    return value >= 0 && value < static_cast<int>(std::size(names)) ? names[value] : "unknown";
}

// `name` is PREFIX<digits>SUFFIX; the digits go to `index`.
bool isIndexed(const std::string& name, const std::string& prefix, const std::string& suffix, int& index) {
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        return false;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (!isInteger(digits) || digits.size() > 2) return false;
    index = std::stoi(digits);
    return true;
}

const std::array<const char*, 7> kSurfaceFields = {"TYPE", "TRQ_R", "TRQ_P", "TRQ_Y", "TRIM", "FLAP", "SPOIL"};
const std::array<const char*, 4> kTiltFields = {"CT", "MINA", "MAXA", "TD"};
// Parameters of the control allocator that do not change the rotors' forces and torques at hover:
// the allocation method, failure handling, slew limits, control surfaces (they need airspeed),
// tilt servos (only a rotor's CA_ROTORn_TILT assigns one, and that is read), helicopter curves
// (CA_AIRFRAME 10..12 is refused).
const std::array<const char*, 8> kHarmlessFixed = {"CA_METHOD",      "CA_FAILURE_MODE",  "CA_STDVTOL_N_P",
                                                   "CA_SV_TL_COUNT", "CA_MAX_SVO_THROW", "CA_CS_LAUN_LK",
                                                   "CA_SWL_PHASE",   "CA_SV_CS_COUNT"};

bool isHarmlessCaParameter(const std::string& name) {
    int i = 0;
    if (std::find(kHarmlessFixed.begin(), kHarmlessFixed.end(), name) != kHarmlessFixed.end()) return true;
    if (name.rfind("CA_HELI_", 0) == 0) return true;
    if (isIndexed(name, "CA_R", "_SLEW", i) || isIndexed(name, "CA_SV", "_SLEW", i)) return true;
    for (const char* f : kSurfaceFields)
        if (isIndexed(name, "CA_SV_CS", std::string("_") + f, i)) return true;
    for (const char* f : kTiltFields)
        if (isIndexed(name, "CA_SV_TL", std::string("_") + f, i)) return true;
    return false;
}

// Every CA_* name the import knows, for the suggestion after a typo.
const std::vector<std::string>& knownCaParameters() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v = {"CA_AIRFRAME", "CA_ROTOR_COUNT", "CA_R_REV"};
        v.insert(v.end(), kHarmlessFixed.begin(), kHarmlessFixed.end());
        for (int i = 0; i < kMaxRotors; ++i) {
            for (const char* f : kFields) v.push_back(rotorParam(i, f));
            v.push_back(rotorParam(i, "TILT"));
            v.push_back("CA_R" + std::to_string(i) + "_SLEW");
        }
        for (int i = 0; i < 8; ++i) {
            v.push_back("CA_SV" + std::to_string(i) + "_SLEW");
            for (const char* f : kSurfaceFields) v.push_back("CA_SV_CS" + std::to_string(i) + "_" + f);
        }
        for (int i = 0; i < 4; ++i)
            for (const char* f : kTiltFields) v.push_back("CA_SV_TL" + std::to_string(i) + "_" + f);
        return v;
    }();
    return names;
}

// A shell command of an airframe script that sets nothing the import reads: sourcing PX4's defaults
// scripts, shell variables (PX4_SIM_MODEL=..., set MIXER ...), if/then/else/fi, echo.
bool isHarmlessShellCommand(const std::vector<std::string>& words) {
    const std::string& w = words[0];
    if (w == "." || w == "source" || w == "sh" || w == "set" || w == "export" || w == "unset" || w == "echo")
        return true;
    if (w == "then" || w == "else" || w == "fi" || w == "if" || w == "elif") return true;
    const auto eq = w.find('=');
    if (eq != std::string::npos && eq > 0) {  // NAME=VALUE
        for (std::size_t k = 0; k < eq; ++k)
            if (!std::isalnum(static_cast<unsigned char>(w[k])) && w[k] != '_') return false;
        return true;
    }
    return false;
}

}  // namespace

ImportResult importPx4(const std::string& text, const std::string& source, const ImportSettings& settings) {
    validateImportSettings(settings);
    ImportResult result;
    std::map<std::string, Param> params;
    std::istringstream in(text);
    std::string line;
    std::vector<std::string> words;
    int lineNo = 0;
    int detected = -1;  // 0 QGC, 1 script
    int shellCommands = 0, ifDepth = 0, ifLine = 0;
    auto record = [&](const std::string& name, const std::string& value, int at) {
        auto [it, inserted] = params.emplace(name, Param{value, at});
        if (!inserted) failAt(source, at, name, "is set twice (first on line " + std::to_string(it->second.line) + ")");
    };
    while (std::getline(in, line)) {
        ++lineNo;
        std::string body = trimmed(line);
        if (body.empty() || body[0] == '#') continue;
        if (detected < 0) detected = std::isdigit(static_cast<unsigned char>(body[0])) ? 0 : 1;
        if (detected == 0) {
            splitWords(body, words);
            if (words.size() != 5 || !isInteger(words[0]) || !isInteger(words[1]) || !isInteger(words[4]))
                failAt(source, lineNo, words.size() >= 3 ? words[2] : printableText(body),
                       "is not a QGroundControl parameter line (vehicle id, component id, name, value, type "
                       "separated by tabs)");
            record(words[2], words[3], lineNo);
            continue;
        }
        // A shell script: strip comments, split commands on ';'. Every command is `param set[-default]
        // NAME VALUE` or one known to set nothing the import reads; anything else is refused, since a
        // mistyped command would leave a parameter at PX4's default without a word.
        const auto hash = body.find('#');
        if (hash != std::string::npos) body = body.substr(0, hash);
        std::istringstream commands(body);
        for (std::string command; std::getline(commands, command, ';');) {
            splitWords(command, words);
            if (words.empty()) continue;
            if (words[0] == "param") {
                const std::string sub = words.size() >= 2 ? words[1] : std::string();
                if (sub != "set" && sub != "set-default")
                    failAt(source, lineNo, printableText(trimmed(command)),
                           "unknown param command '" + printableText(sub) + "'; did you mean 'param " +
                               nearestName(sub, {"set", "set-default"}) +
                               "'? (the import reads 'param set' and 'param set-default' only)");
                if (words.size() != 4) {
                    const std::string name = words.size() >= 3 ? words[2] : std::string("param ") + sub;
                    failAt(source, lineNo, printableText(name), "expected 'param " + sub + " NAME VALUE'");
                }
                if (ifDepth > 0 && words[2].rfind("CA_", 0) == 0)
                    failAt(source, lineNo, printableText(words[2]),
                           "is set inside the 'if' block of line " + std::to_string(ifLine) +
                               ": the import cannot tell whether PX4 runs it");
                record(words[2], words[3], lineNo);
                continue;
            }
            if (!isHarmlessShellCommand(words))
                failAt(source, lineNo, printableText(trimmed(command)),
                       "not a command the import reads ('param set', 'param set-default') nor one it knows sets "
                       "no parameter (docs/flight-stacks.md lists them)");
            if (words[0] == "if") {
                if (ifDepth++ == 0) ifLine = lineNo;
            } else if (words[0] == "fi") {
                ifDepth = std::max(0, ifDepth - 1);
            }
            ++shellCommands;
        }
    }
    result.format = detected == 0 ? "qgc-parameter-file" : "param-script";

    auto number = [&](const std::string& name, const Param& p) {
        double v = 0;
        if (!parseNumber(p.value, v))
            failAt(source, p.line, name, "value '" + printableText(p.value) + "' is not a number");
        return v;
    };
    auto wholeNumber = [&](const std::string& name, const Param& p, int lo, int hi) {
        const double v = number(name, p);
        if (v != std::floor(v) || v < lo || v > hi)
            failAt(source, p.line, name,
                   "must be a whole number " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                       printableText(p.value));
        return static_cast<long long>(v);
    };
    // Every CA_* name is one the import reads, one that changes nothing at hover, or a refusal naming
    // the nearest known name (a typo would otherwise leave PX4's default in its place).
    for (const auto& [name, p] : params) {
        if (name.rfind("CA_", 0) != 0 || name == "CA_ROTOR_COUNT" || name == "CA_AIRFRAME" || name == "CA_R_REV" ||
            isHarmlessCaParameter(name))
            continue;
        int i = -1;
        bool rotorField = isIndexed(name, "CA_ROTOR", "_TILT", i);
        for (int k = 0; k < 8 && !rotorField; ++k)
            rotorField = isIndexed(name, "CA_ROTOR", std::string("_") + kFields[k], i);
        if (!rotorField)
            failAt(source, p.line, printableText(name),
                   "is not a control-allocation parameter the import knows; did you mean " +
                       nearestName(name, knownCaParameters()) +
                       "? (a parameter not read would leave PX4's default in its place)");
    }
    const auto countIt = params.find("CA_ROTOR_COUNT");
    if (countIt == params.end())
        failAt(source, 0, "CA_ROTOR_COUNT",
               std::string("is missing (no PX4 multirotor geometry in the file") +
                   (params.empty() && shellCommands > 0 ? "; PX4 before 1.13 kept it in mixer files" : "") + ")");
    const int n = static_cast<int>(wholeNumber("CA_ROTOR_COUNT", countIt->second, 1, kMaxRotors));
    int airframeType = 0;
    if (const auto it = params.find("CA_AIRFRAME"); it != params.end()) {
        airframeType = static_cast<int>(wholeNumber("CA_AIRFRAME", it->second, 0, 100));
        if (airframeType != 0 && airframeType != 2)
            failAt(source, it->second.line, "CA_AIRFRAME",
                   std::to_string(airframeType) + " (" + px4AirframeName(airframeType) +
                       ") is not read: the import reads 0 (Multirotor) and 2 (Standard VTOL), whose rotors have "
                       "fixed axes");
    }
    if (const auto it = params.find("CA_R_REV"); it != params.end()) {
        const long long mask = wholeNumber("CA_R_REV", it->second, 0, (1 << 30) - 1);
        std::string reversible;
        for (int i = 0; i < n; ++i)
            if (mask & (1LL << i)) reversible += (reversible.empty() ? "M" : ", M") + std::to_string(i + 1);
        if (!reversible.empty())
            failAt(source, it->second.line, "CA_R_REV",
                   std::to_string(mask) + " makes " + reversible +
                       " reversible (thrust both ways), which the analysis cannot model yet: its rotor speeds "
                       "range over [0, omega_max] (thrust one way only), so it would judge this frame wrongly");
    }
    if (const auto it = params.find("CA_SV_CS_COUNT"); it != params.end()) {
        const long long surfaces = wholeNumber("CA_SV_CS_COUNT", it->second, 0, 64);
        if (surfaces > 0)
            result.notes.push_back("CA_SV_CS_COUNT " + std::to_string(surfaces) +
                                   ": control surfaces are not modelled (they act with airspeed; the analysis is "
                                   "at hover)");
    }

    // Rotor parameters: CA_ROTOR<i>_<field>; TILT is read (a tilted rotor is refused); any other CA_*
    // name is either one that changes nothing at hover or a refusal naming the nearest known one.
    std::vector<std::array<std::optional<double>, 8>> values(n);
    std::vector<std::array<int, 8>> lines(n);
    std::vector<bool> seen(n, false);
    int unusedSlots = 0, otherModules = 0;
    for (const auto& [name, p] : params) {
        if (name.rfind("CA_", 0) != 0) {
            ++otherModules;
            continue;
        }
        if (name == "CA_ROTOR_COUNT" || name == "CA_AIRFRAME" || name == "CA_R_REV" || isHarmlessCaParameter(name))
            continue;
        int i = -1, f = -1;
        for (int k = 0; k < 8 && f < 0; ++k)
            if (isIndexed(name, "CA_ROTOR", std::string("_") + kFields[k], i)) f = k;
        const bool tilt = f < 0 && isIndexed(name, "CA_ROTOR", "_TILT", i);
        if (i >= n && detected == 0) {
            // A vehicle's full parameter dump lists every rotor slot PX4 has, used or not.
            ++unusedSlots;
            continue;
        }
        if (i >= n)
            failAt(source, p.line, name,
                   "names rotor " + std::to_string(i) + " but CA_ROTOR_COUNT is " + std::to_string(n) + " (rotors 0.." +
                       std::to_string(n - 1) + ")");
        if (tilt) {
            const long long servo = wholeNumber(name, p, 0, 64);
            if (servo != 0)
                failAt(source, p.line, name,
                       "M" + std::to_string(i + 1) + " is tilted by tilt servo " + std::to_string(servo) +
                           ": the analysis models fixed rotor axes only (set 0 for an untilted rotor)");
            continue;
        }
        values[i][f] = number(name, p);
        lines[i][f] = p.line;
        seen[i] = true;
    }
    for (int i = 0; i < n; ++i)
        if (!seen[i])
            failAt(source, countIt->second.line, rotorParam(i, "PX"),
                   "rotor " + std::to_string(i) + " of CA_ROTOR_COUNT " + std::to_string(n) + " has no CA_ROTOR" +
                       std::to_string(i) + "_* parameter (missing rotor index)");

    if (settings.omegaMax_radps && settings.thrustCoefficient)
        result.notes.push_back("b and omega_max both given: CT must equal b omega_max^2 for every rotor");
    Airframe& a = result.airframe;
    a.name = settings.name;
    a.mass_kg = settings.mass_kg;
    a.inertia_kgm2 = settings.inertia_kgm2;
    a.gravity_mps2 = settings.gravity_mps2;
    a.rotorInertia_kgm2 = settings.rotorInertia_kgm2;
    int defaulted = 0;
    for (int i = 0; i < n; ++i) {
        const auto& v = values[i];
        auto get = [&](int f, double fallback) {
            if (v[f]) return *v[f];
            ++defaulted;
            return fallback;
        };
        const double px = get(0, 0), py = get(1, 0), pz = get(2, 0);
        const double ax = get(3, 0), ay = get(4, 0), az = get(5, kPx4DefaultAz);
        const double ct = get(6, kPx4DefaultCt), km = get(7, kPx4DefaultKm);
        const int axisLine = lines[i][3] ? lines[i][3] : lines[i][4] ? lines[i][4] : lines[i][5];
        const Eigen::Vector3d axisFrd(ax, ay, az);
        if (axisFrd.norm() < 1e-9)
            failAt(source, axisLine,
                   rotorParam(i, v[3]   ? "AX"
                                 : v[4] ? "AY"
                                        : "AZ"),
                   "the thrust axis (AX, AY, AZ) = (0, 0, 0) has zero length");
        // ActuatorEffectivenessRotors: a standard VTOL's rotors that do not point up (the pusher) get
        // no propeller torque in PX4's model, whatever KM says.
        const Eigen::Vector3d unitFrd = axisFrd.normalized();
        const bool upward = std::abs(unitFrd.x()) < 0.1 && std::abs(unitFrd.y()) < 0.1 && unitFrd.z() < -0.5;
        const bool torqueless = airframeType == 2 && !upward;
        if (ct <= 0) failAt(source, lines[i][6], rotorParam(i, "CT"), "must be positive, got " + exactNumber(ct));
        if (km == 0 && upward)
            failAt(source, lines[i][7], rotorParam(i, "KM"),
                   "is 0: the rotor needs a drag torque, whose sign gives its spin (KM > 0 counter-clockwise)");
        Rotor r;
        r.position_m = {px, -py, -pz};  // FRD -> x forward, y left, z up
        r.axis = Eigen::Vector3d(ax, -ay, -az).normalized();
        r.spin = km >= 0 ? Spin::CCW : Spin::CW;
        if (settings.thrustCoefficient) {
            r.thrustCoefficient = *settings.thrustCoefficient;
            r.omegaMax_radps = settings.omegaMax_radps ? *settings.omegaMax_radps : std::sqrt(ct / r.thrustCoefficient);
            const double ctModel = r.thrustCoefficient * r.omegaMax_radps * r.omegaMax_radps;
            if (std::abs(ctModel - ct) > 1e-6 * ct)
                failAt(source, lines[i][6], rotorParam(i, "CT"),
                       exactNumber(ct) + " disagrees with --thrust-coefficient * --omega-max^2 = " +
                           exactNumber(ctModel) + " (give only one of the two)");
        } else {
            r.omegaMax_radps = settings.omegaMax_radps.value_or(kDefaultOmegaMax);
            r.thrustCoefficient = ct / (r.omegaMax_radps * r.omegaMax_radps);
        }
        r.dragCoefficient = torqueless ? 0.0 : std::abs(km) * r.thrustCoefficient;
        if (torqueless && km != 0)
            result.notes.push_back("M" + std::to_string(i + 1) +
                                   ": its axis does not point up, and PX4's standard VTOL (CA_AIRFRAME 2) allocates "
                                   "no propeller torque to such a rotor, so its drag torque is 0 (KM " +
                                   exactNumber(km) + " not used)");
        a.rotors.push_back(r);
    }
    std::vector<int> lineOfRotor(n, 0);
    for (int i = 0; i < n; ++i)
        for (int line : lines[i])
            if (line > 0 && (lineOfRotor[i] == 0 || line < lineOfRotor[i])) lineOfRotor[i] = line;
    validateImportedAirframe(a, source, lineOfRotor);
    if (defaulted > 0)
        result.notes.push_back(
            std::to_string(defaulted) +
            " rotor parameters not in the file took PX4's defaults (PX/PY/PZ/AX/AY 0, AZ -1, CT 6.5, KM 0.05)");
    if (!settings.omegaMax_radps && !settings.thrustCoefficient)
        result.notes.push_back("omega_max not given: " + exactNumber(kDefaultOmegaMax) +
                               " rad/s (b = CT / omega_max^2)");
    if (unusedSlots > 0)
        result.notes.push_back(std::to_string(unusedSlots) + " parameters of rotor slots at or above CA_ROTOR_COUNT " +
                               std::to_string(n) + " were ignored (a parameter dump lists every slot)");
    if (otherModules > 0)
        result.notes.push_back(std::to_string(otherModules) +
                               " parameters of other PX4 modules (not CA_*) were skipped: they do not change the "
                               "rotors' geometry");
    if (shellCommands > 0)
        result.notes.push_back(std::to_string(shellCommands) +
                               " shell commands that set no parameter were skipped (sourcing PX4's defaults "
                               "scripts, variables, if/then/fi, echo)");
    return result;
}

std::vector<std::string> px4ExportLosses(const Airframe& airframe) {
    validateAirframe(airframe);
    ImportSettings s;
    s.mass_kg = airframe.mass_kg;
    s.inertia_kgm2 = airframe.inertia_kgm2;
    s.gravity_mps2 = airframe.gravity_mps2;
    s.omegaMax_radps = airframe.rotors[0].omegaMax_radps;
    Airframe back;
    try {
        back = importPx4(exportPx4(airframe, Px4Format::ParamScript), "export", s).airframe;
    } catch (const ValidationError& e) {
        return {std::string("a re-import of the file is refused: ") + e.what()};
    }
    std::vector<int> rotors(airframe.rotorCount());
    for (int i = 0; i < airframe.rotorCount(); ++i) rotors[i] = i;
    LostValueReasons why;
    why.omegaMax = why.thrustCoefficient =
        "PX4 carries CT = b omega_max^2 only, so one --omega-max for every rotor (here M1's) gives each b = CT / "
        "omega_max^2: the same thrust at full command";
    why.dragCoefficient = "PX4 carries KM = d/b, so d follows b";
    return lostValues(airframe, rotors, back, why);
}

}  // namespace mavrisk::exchange
