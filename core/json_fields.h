#pragma once
// Key-by-key reading of project JSON with errors that name the field path and the value.
#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.h"

namespace mavrisk::jsonio {

using nlohmann::json;

inline std::string describe(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

inline std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
}
inline std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

inline const json& require(const json& obj, const std::string& key, const std::string& path) {
    if (!obj.is_object()) throw ValidationError(path, "must be an object, got " + describe(obj));
    auto it = obj.find(key);
    if (it == obj.end()) throw ValidationError(join(path, key), "is missing");
    return *it;
}

inline double toNumber(const json& v, const std::string& field) {
    if (!v.is_number()) throw ValidationError(field, "must be a number, got " + describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw ValidationError(field, "must be finite");
    return d;
}

inline double requireNumber(const json& obj, const std::string& key, const std::string& path) {
    return toNumber(require(obj, key, path), join(path, key));
}

inline double optionalNumber(const json& obj, const std::string& key, const std::string& path, double fallback) {
    if (!obj.contains(key)) return fallback;
    return toNumber(obj.at(key), join(path, key));
}

inline double requirePositive(const json& obj, const std::string& key, const std::string& path) {
    const double d = requireNumber(obj, key, path);
    if (d <= 0) throw ValidationError(join(path, key), "must be positive, got " + describe(obj.at(key)));
    return d;
}

inline std::string requireString(const json& obj, const std::string& key, const std::string& path) {
    const json& v = require(obj, key, path);
    if (!v.is_string()) throw ValidationError(join(path, key), "must be a string, got " + describe(v));
    return v.get<std::string>();
}

inline bool optionalBool(const json& obj, const std::string& key, const std::string& path, bool fallback) {
    if (!obj.contains(key)) return fallback;
    const json& v = obj.at(key);
    if (!v.is_boolean()) throw ValidationError(join(path, key), "must be true or false, got " + describe(v));
    return v.get<bool>();
}

inline const json& requireArray(const json& obj, const std::string& key, const std::string& path) {
    const json& v = require(obj, key, path);
    if (!v.is_array()) throw ValidationError(join(path, key), "must be an array, got " + describe(v));
    return v;
}

inline Eigen::Vector3d toVector3(const json& v, const std::string& field) {
    if (!v.is_array() || v.size() != 3)
        throw ValidationError(field, "must be an array of 3 numbers, got " + describe(v));
    return {toNumber(v[0], index(field, 0)), toNumber(v[1], index(field, 1)), toNumber(v[2], index(field, 2))};
}

inline Eigen::VectorXd toVector(const json& v, const std::string& field, int expectedSize = -1) {
    if (!v.is_array() || (expectedSize >= 0 && static_cast<int>(v.size()) != expectedSize))
        throw ValidationError(field,
                              (expectedSize >= 0 ? "must be an array of " + std::to_string(expectedSize) + " numbers"
                                                 : std::string("must be an array of numbers")) +
                                  ", got " + describe(v));
    Eigen::VectorXd out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = toNumber(v[i], index(field, i));
    return out;
}

// Refuses keys the format does not define, so typos do not pass silently.
inline void rejectUnknownKeys(const json& obj, std::initializer_list<const char*> known, const std::string& path) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
        bool ok = false;
        for (const char* k : known) ok = ok || it.key() == k;
        if (!ok) throw ValidationError(join(path, it.key()), "is not a known field");
    }
}

template <typename Vec>
json toJsonArray(const Vec& v) {
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
    return a;
}

}  // namespace mavrisk::jsonio
