#include "scene_fields.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slv::sim::scene::fields {

namespace {

std::string shown(const nlohmann::json& value) {
    std::string text = value.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

std::string shortest(double value) {
    std::ostringstream out;
    out.precision(17);
    out << value;
    return out.str();
}

double in_range(const nlohmann::json& value, const std::string& path, double min, double max) {
    if (!value.is_number()) refuse(path, "must be a number, is " + shown(value));
    const double v = value.get<double>();
    if (!std::isfinite(v)) refuse(path, "must be a finite number");
    if (v < min || v > max) refuse(path, "is " + shortest(v) + ": must be in " + shortest(min) + ".." + shortest(max));
    return v;
}

}  // namespace

void refuse(const std::string& path, const std::string& why) {
    throw std::runtime_error("scene: field '" + path + "' " + why + " (docs/scene-format.md)");
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

void require_object(const nlohmann::json& value, const std::string& path) {
    if (!value.is_object()) refuse(path, "must be an object, is " + shown(value));
}

const nlohmann::json& required(const nlohmann::json& object, const std::string& key, const std::string& path) {
    require_object(object, path.empty() ? "(scene)" : path);
    const auto it = object.find(key);
    if (it == object.end()) refuse(join(path, key), "is missing");
    return *it;
}

const nlohmann::json& object(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = required(parent, key, path);
    require_object(v, join(path, key));
    return v;
}

const nlohmann::json& array(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = required(parent, key, path);
    if (!v.is_array()) refuse(join(path, key), "must be an array, is " + shown(v));
    return v;
}

double number(const nlohmann::json& parent, const std::string& key, const std::string& path, double min, double max) {
    return in_range(required(parent, key, path), join(path, key), min, max);
}

double number_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double fallback, double min, double max) {
    return parent.contains(key) ? number(parent, key, path, min, max) : fallback;
}

double positive(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const double v = number(parent, key, path, -kMaxLengthMm, kMaxLengthMm);
    if (v <= 0.0) refuse(join(path, key), "must be positive, is " + shortest(v));
    return v;
}

double positive_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double fallback) {
    return parent.contains(key) ? positive(parent, key, path) : fallback;
}

std::string text(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = required(parent, key, path);
    if (!v.is_string()) refuse(join(path, key), "must be a string, is " + shown(v));
    return v.get<std::string>();
}

std::string text_or(const nlohmann::json& parent, const std::string& key, const std::string& path, const std::string& fallback) {
    return parent.contains(key) ? text(parent, key, path) : fallback;
}

bool flag_or(const nlohmann::json& parent, const std::string& key, const std::string& path, bool fallback) {
    if (!parent.contains(key)) return fallback;
    const nlohmann::json& v = parent.at(key);
    if (!v.is_boolean()) refuse(join(path, key), "must be true or false, is " + shown(v));
    return v.get<bool>();
}

std::uint64_t count_or(const nlohmann::json& parent, const std::string& key, const std::string& path, std::uint64_t fallback) {
    if (!parent.contains(key)) return fallback;
    const nlohmann::json& v = parent.at(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
        refuse(join(path, key), "must be a whole number >= 0, is " + shown(v));
    }
    return v.get<std::uint64_t>();
}

Eigen::Vector3d point(const nlohmann::json& value, const std::string& path) {
    if (!value.is_array() || value.size() != 3) refuse(path, "must be an array of three numbers, is " + shown(value));
    Eigen::Vector3d p;
    for (std::size_t i = 0; i < 3; ++i) p[static_cast<Eigen::Index>(i)] = in_range(value[i], index(path, i), -kMaxLengthMm, kMaxLengthMm);
    return p;
}

Eigen::Vector3d point(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    return point(required(parent, key, path), join(path, key));
}

Eigen::Vector3d direction(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const Eigen::Vector3d d = point(parent, key, path);
    if (!(d.norm() > 1e-9)) refuse(join(path, key), "must be a direction (not all zero)");
    return d;
}

std::vector<double> numbers_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double min, double max) {
    if (!parent.contains(key)) return {};
    const nlohmann::json& v = array(parent, key, path);
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(in_range(v[i], index(join(path, key), i), min, max));
    return out;
}

}  // namespace slv::sim::scene::fields
