#include "core/exchange/exchange.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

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
}

}  // namespace mavrisk::exchange
