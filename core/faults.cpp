#include "core/faults.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/errors.h"

namespace mavrisk {

std::string FaultCase::name() const {
    if (faults.empty()) return "healthy";
    bool separate = false;
    for (const RotorFault& f : faults) separate = separate || f.rotor + 1 > 9;
    std::string s = "M";
    for (std::size_t i = 0; i < faults.size(); ++i) {
        if (separate && i) s += "-";
        s += std::to_string(faults[i].rotor + 1);
        if (faults[i].capacity > 0) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "@%g%%", std::round(faults[i].capacity * 1000.0) / 10.0);
            s += buf;
        }
    }
    return s;
}

std::vector<int> FaultCase::failedRotors1() const {
    std::vector<int> r;
    for (const RotorFault& f : faults) r.push_back(f.rotor + 1);
    return r;
}

Eigen::VectorXd FaultCase::capacity(const Eigen::VectorXd& base) const {
    Eigen::VectorXd c = base;
    for (const RotorFault& f : faults)
        if (f.rotor >= 0 && f.rotor < c.size()) c[f.rotor] = std::min(c[f.rotor], f.capacity);
    return c;
}

std::vector<FaultCase> enumerateFaultCases(int rotorCount, int maxOrder) {
    if (maxOrder < 0 || maxOrder > rotorCount)
        throw ValidationError("max_order", "must be between 0 and the rotor count " + std::to_string(rotorCount) +
                                               ", got " + std::to_string(maxOrder));
    std::vector<FaultCase> cases{FaultCase{}};
    for (int order = 1; order <= maxOrder; ++order) {
        // Lexicographic combinations of `order` rotors out of rotorCount.
        std::vector<int> idx(static_cast<std::size_t>(order));
        for (int i = 0; i < order; ++i) idx[i] = i;
        while (true) {
            FaultCase c;
            for (int r : idx) c.faults.push_back({r, 0.0});
            cases.push_back(std::move(c));
            int i = order - 1;
            while (i >= 0 && idx[i] == rotorCount - order + i) --i;
            if (i < 0) break;
            ++idx[i];
            for (int k = i + 1; k < order; ++k) idx[k] = idx[k - 1] + 1;
        }
    }
    return cases;
}

namespace {

int parseRotorNumber(const std::string& token, const std::string& spec, int rotorCount) {
    if (token.empty() || !std::all_of(token.begin(), token.end(), [](unsigned char ch) { return std::isdigit(ch); }))
        throw ValidationError("fault '" + spec + "'", "'" + token + "' is not a rotor number");
    const int r = token.size() > 6 ? 0 : std::stoi(token);  // no rotor has 7 digits; stoi would overflow
    if (r < 1 || r > rotorCount)
        throw ValidationError(
            "fault '" + spec + "'",
            "rotor " + token + " does not exist (the airframe has rotors 1.." + std::to_string(rotorCount) + ")");
    return r - 1;
}

}  // namespace

FaultCase parseFaultSpec(const std::string& rawSpec, int rotorCount) {
    std::string spec;
    for (char ch : rawSpec)
        if (!std::isspace(static_cast<unsigned char>(ch))) spec += ch;
    FaultCase fc;
    if (spec.empty()) throw ValidationError("fault", "empty fault specification");
    if (spec == "healthy" || spec == "none") return fc;
    std::vector<std::string> tokens;
    if (spec[0] == 'M' || spec[0] == 'm') {
        // Paper style: M16 (single digits) or M1-12 (separated).
        const std::string body = spec.substr(1);
        if (body.find('-') != std::string::npos || body.find(',') != std::string::npos) {
            std::stringstream ss(body);
            for (std::string t; std::getline(ss, t, body.find('-') != std::string::npos ? '-' : ',');)
                tokens.push_back(t);
        } else {
            for (char ch : body) tokens.emplace_back(1, ch);
        }
    } else {
        std::stringstream ss(spec);
        for (std::string t; std::getline(ss, t, ',');) tokens.push_back(t);
    }
    for (const std::string& t : tokens) {
        RotorFault f;
        const auto colon = t.find(':');
        f.rotor = parseRotorNumber(t.substr(0, colon), rawSpec, rotorCount);
        if (colon != std::string::npos) {
            const std::string cap = t.substr(colon + 1);
            char* end = nullptr;
            const double v = std::strtod(cap.c_str(), &end);
            if (cap.empty() || *end != '\0' || !std::isfinite(v) || v < 0 || v > 1)
                throw ValidationError("fault '" + rawSpec + "'", "capacity '" + cap + "' must be a number in [0, 1]");
            f.capacity = v;
        }
        for (const RotorFault& g : fc.faults)
            if (g.rotor == f.rotor)
                throw ValidationError("fault '" + rawSpec + "'",
                                      "rotor " + std::to_string(f.rotor + 1) + " is named twice");
        fc.faults.push_back(f);
    }
    std::sort(fc.faults.begin(), fc.faults.end(),
              [](const RotorFault& a, const RotorFault& b) { return a.rotor < b.rotor; });
    return fc;
}

}  // namespace mavrisk
