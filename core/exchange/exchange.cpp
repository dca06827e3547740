#include "core/exchange/exchange.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

namespace mavrisk::exchange {

void failAt(const std::string& source, int line, const std::string& parameter, const std::string& problem) {
    const std::string where = line > 0 ? source + ":" + std::to_string(line) : source;
    throw ValidationError(parameter, problem).inSource(where);
}

std::string exactNumber(double v) {
    char buf[40];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        double back = 0;
        if (parseNumber(buf, back) && back == v) return buf;
    }
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

bool parseNumber(const std::string& token, double& value) {
    if (token.empty()) return false;
    const char* begin = token.data();
    const char* end = begin + token.size();
    if (*begin == '+') ++begin;
    const auto r = std::from_chars(begin, end, value);
    return r.ec == std::errc() && r.ptr == end && std::isfinite(value);
}

std::string trimmed(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string commentText(const std::string& s) { return printableText(s); }

std::string luaStringLiteral(const std::string& s) {
    std::string out = "\"";
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const std::size_t n = utf8SequenceLength(s, i);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += s[i++];
        } else if (n == 0 || c < 0x20 || c == 0x7F) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\%03u", static_cast<unsigned>(c));  // three digits: a digit after it stays
            out += buf;
            ++i;
        } else {
            out.append(s, i, n);
            i += n;
        }
    }
    return out + "\"";
}

std::string xmlText(const std::string& s) {
    std::string out;
    for (char c : printableText(s)) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string xmlCommentText(const std::string& s) {
    std::string out = xmlText(s);
    for (std::size_t i; (i = out.find("--")) != std::string::npos;) out.replace(i, 2, "- -");
    if (!out.empty() && out.back() == '-') out += ' ';
    return out;
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestDistance = std::string::npos;
    std::vector<std::size_t> row(name.size() + 1), next(name.size() + 1);
    for (const std::string& c : candidates) {
        for (std::size_t i = 0; i <= name.size(); ++i) row[i] = i;
        for (std::size_t j = 1; j <= c.size(); ++j) {
            next[0] = j;
            for (std::size_t i = 1; i <= name.size(); ++i)
                next[i] = std::min({row[i] + 1, next[i - 1] + 1, row[i - 1] + (name[i - 1] == c[j - 1] ? 0 : 1)});
            std::swap(row, next);
        }
        if (row[name.size()] < bestDistance) {
            bestDistance = row[name.size()];
            best = c;
        }
    }
    return best;
}

namespace {

bool sameValue(double a, double b, double scale) { return std::abs(a - b) <= 1e-9 * std::max(scale, 1e-300); }

std::string vectorText(const Eigen::Vector3d& v, int components) {
    std::string out = "(";
    for (int k = 0; k < components; ++k) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v[k] + 0.0);
        out += (k ? ", " : "") + std::string(buf);
    }
    return out + ")";
}

std::string shortNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

std::vector<std::string> lostValues(const Airframe& original, const std::vector<int>& rotorOf, const Airframe& back,
                                    const LostValueReasons& why) {
    static const std::string kCoaxialReason =
        "the file carries the thrust b times the efficiency only, which comes back as b with efficiency 1 (the "
        "same thrust)";
    struct Kind {
        const char* what;
        const std::string* reason;
        std::string unit;
        std::function<bool(const Rotor&, const Rotor&)> same;
        std::function<std::string(const Rotor&)> text;
    };
    double size = 0, b = 0, d = 0;
    for (const Rotor& r : original.rotors) {
        size = std::max(size, r.position_m.norm());
        b = std::max(b, r.thrustCoefficient);
        d = std::max(d, r.dragCoefficient);
    }
    const std::vector<Kind> kinds = {
        {"position (x, y)", &why.position, " m",
         [&](const Rotor& o, const Rotor& r) {
             return sameValue(o.position_m.x(), r.position_m.x(), size) &&
                    sameValue(o.position_m.y(), r.position_m.y(), size);
         },
         [](const Rotor& r) { return vectorText(r.position_m, 2); }},
        {"height z", &why.height, " m",
         [&](const Rotor& o, const Rotor& r) { return sameValue(o.position_m.z(), r.position_m.z(), size); },
         [](const Rotor& r) { return shortNumber(r.position_m.z()); }},
        {"thrust axis", &why.axis, "",
         [](const Rotor& o, const Rotor& r) { return (o.axis.normalized() - r.axis.normalized()).norm() <= 1e-9; },
         [](const Rotor& r) { return vectorText(r.axis.normalized(), 3); }},
        {"b", &why.thrustCoefficient, " N s^2/rad^2",
         [&](const Rotor& o, const Rotor& r) {
             return sameValue(o.effectiveThrustCoefficient(), r.effectiveThrustCoefficient(), b);
         },
         [](const Rotor& r) { return shortNumber(r.effectiveThrustCoefficient()); }},
        {"coaxial efficiency", &kCoaxialReason, "",
         [](const Rotor& o, const Rotor& r) { return o.coaxialEfficiency == r.coaxialEfficiency; },
         [](const Rotor& r) { return shortNumber(r.coaxialEfficiency); }},
        {"d", &why.dragCoefficient, " N m s^2/rad^2",
         [&](const Rotor& o, const Rotor& r) { return sameValue(o.dragCoefficient, r.dragCoefficient, d); },
         [](const Rotor& r) { return shortNumber(r.dragCoefficient); }},
        {"omega_max", &why.omegaMax, " rad/s",
         [](const Rotor& o, const Rotor& r) { return sameValue(o.omegaMax_radps, r.omegaMax_radps, o.omegaMax_radps); },
         [](const Rotor& r) { return shortNumber(r.omegaMax_radps); }},
    };
    std::vector<std::string> notes;
    for (const Kind& kind : kinds) {
        std::string rotors;
        int first = -1;
        for (std::size_t k = 0; k < rotorOf.size() && k < back.rotors.size(); ++k) {
            const Rotor& o = original.rotors[rotorOf[k]];
            if (kind.same(o, back.rotors[k])) continue;
            if (first < 0) first = static_cast<int>(k);
            rotors += (rotors.empty() ? "M" : ", M") + std::to_string(rotorOf[k] + 1);
        }
        if (first < 0) continue;
        const Rotor& o = original.rotors[rotorOf[first]];
        notes.push_back(std::string("not restored by a re-import: ") + kind.what + " of " + rotors + " (M" +
                        std::to_string(rotorOf[first] + 1) + ": " + kind.text(o) + kind.unit + " comes back as " +
                        kind.text(back.rotors[first]) + kind.unit + ")" +
                        (kind.reason->empty() ? std::string() : ": " + *kind.reason));
    }
    std::string failed;
    for (int i : rotorOf)
        if (original.rotors[i].capacity != 1) failed += (failed.empty() ? "M" : ", M") + std::to_string(i + 1);
    if (!failed.empty())
        notes.push_back("not restored by a re-import: the capacity (fault) of " + failed +
                        ": a flight stack's file describes the healthy frame");
    if (original.rotorInertia_kgm2 != back.rotorInertia_kgm2)
        notes.push_back("not restored by a re-import: the rotor inertia " + shortNumber(original.rotorInertia_kgm2) +
                        " kg m^2 (the file does not carry it; the import sets 0, the gyroscopic term off)");
    if (!(original.aerodynamics == back.aerodynamics))
        notes.push_back(
            "not restored by a re-import: the aerodynamic coefficients (body drag, rotor drag, rolling moment, "
            "rotor radius; the file does not carry them)");
    return notes;
}

void validateImportedAirframe(const Airframe& airframe, const std::string& source,
                              const std::vector<int>& lineOfRotor) {
    try {
        validateAirframe(airframe);
    } catch (const ValidationError& e) {
        const std::string& field = e.field();
        const std::string prefix = "airframe.rotors[";
        const auto close = field.find(']');
        if (field.rfind(prefix, 0) != 0 || close == std::string::npos) throw e.inSource(source);
        const int i = std::stoi(field.substr(prefix.size(), close - prefix.size()));
        std::string what = "M" + std::to_string(i + 1);
        if (close + 2 < field.size()) what += " " + field.substr(close + 2);  // ".position" -> " position"
        const std::string problem = std::string(e.what()).substr(field.size() + 2);
        failAt(source, i < static_cast<int>(lineOfRotor.size()) ? lineOfRotor[i] : 0, what, problem);
    }
}

std::string stemOf(const std::string& path) { return std::filesystem::path(path).stem().string(); }

namespace {
void requirePositive(const std::optional<double>& v, const char* flag) {
    if (v && !(std::isfinite(*v) && *v > 0))
        throw ValidationError(flag, "must be a positive number, got " + exactNumber(*v));
}
}  // namespace

void validateImportSettings(const ImportSettings& s) {
    requirePositive(s.mass_kg, "--mass");
    for (int k = 0; k < 3; ++k) requirePositive(s.inertia_kgm2[k], "--inertia");
    requirePositive(s.omegaMax_radps, "--omega-max");
    requirePositive(s.thrustCoefficient, "--thrust-coefficient");
    requirePositive(s.dragCoefficient, "--drag-coefficient");
    requirePositive(s.armLength_m, "--arm-length");
    requirePositive(s.coaxialSpacing_m, "--coaxial-spacing");
}

}  // namespace mavrisk::exchange
