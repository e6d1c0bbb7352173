#include "slv/calibration/sensor_json.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace slv::calibration {
namespace {

[[noreturn]] void refuse(const std::string& field, const std::string& why) {
    throw std::runtime_error("sensor calibration: field '" + field + "' " + why);
}

const nlohmann::json& member(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    if (!parent.is_object() || !parent.contains(key)) {
        refuse(path + key, "is missing");
    }
    return parent.at(key);
}

double number(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = member(parent, key, path);
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
        refuse(path + key, "must be a finite number");
    }
    return v.get<double>();
}

double positive(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const double value = number(parent, key, path);
    if (value <= 0.0) {
        refuse(path + key, "must be positive");
    }
    return value;
}

Eigen::Vector3d unit_vector(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = member(parent, key, path);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
        refuse(path + key, "must be an array of three numbers");
    }
    const Eigen::Vector3d vector(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (std::abs(vector.norm() - 1.0) > 1e-6) {
        refuse(path + key, "must be a unit vector (its length is " + std::to_string(vector.norm()) + ")");
    }
    return vector;
}

Eigen::Vector3d point(const nlohmann::json& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& v = member(parent, key, path);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
        refuse(path + key, "must be an array of three numbers");
    }
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace

optics::SensorGeometry sensor_geometry_from_json(const nlohmann::json& sensor) {
    optics::SensorGeometry g;
    const nlohmann::json& image = member(sensor, "image", "");
    const double width = positive(image, "width", "image.");
    const double height = positive(image, "height", "image.");
    if (width > 1280 || height > 1024 || width != std::floor(width) || height != std::floor(height)) {
        refuse("image", "must be whole pixels, at most 1280 x 1024");
    }
    g.camera.width = static_cast<int>(width);
    g.camera.height = static_cast<int>(height);
    const nlohmann::json& k = member(sensor, "intrinsics", "");
    g.camera.fx = positive(k, "fx", "intrinsics.");
    g.camera.fy = positive(k, "fy", "intrinsics.");
    g.camera.u0 = number(k, "u0", "intrinsics.");
    g.camera.v0 = number(k, "v0", "intrinsics.");
    const nlohmann::json& d = member(sensor, "distortion", "");
    g.camera.k1 = number(d, "k1", "distortion.");
    g.camera.k2 = number(d, "k2", "distortion.");
    g.camera.p1 = number(d, "p1", "distortion.");
    g.camera.p2 = number(d, "p2", "distortion.");
    g.camera.k3 = number(d, "k3", "distortion.");
    const nlohmann::json& port = member(sensor, "port", "");
    g.port.normal = unit_vector(port, "normal", "port.");
    g.port.d0_mm = positive(port, "d0_mm", "port.");
    g.port.glass_thickness_mm = positive(port, "glass_thickness_mm", "port.");
    g.port.n_air = positive(port, "n_air", "port.");
    g.port.n_glass = positive(port, "n_glass", "port.");
    g.port.n_water = positive(port, "n_water", "port.");
    if (g.port.normal.z() <= 0.0) {
        refuse("port.normal", "must point away from the camera (positive z)");
    }
    const nlohmann::json& lasers = member(sensor, "lasers", "");
    if (!lasers.is_array() || lasers.size() != 2) {
        refuse("lasers", "must hold exactly two lasers");
    }
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string path = "lasers[" + std::to_string(i) + "].";
        const nlohmann::json& l = lasers[i];
        optics::LineLaser& laser = g.lasers[i];
        laser.origin_mm = point(l, "origin_mm", path);
        laser.central_dir = unit_vector(l, "central_dir", path);
        laser.fan_dir = unit_vector(l, "fan_dir", path);
        laser.fan_half_angle_deg = positive(l, "fan_half_angle_deg", path);
        if (std::abs(laser.central_dir.dot(laser.fan_dir)) > 1e-6) {
            refuse(path + "fan_dir", "must be perpendicular to central_dir");
        }
    }
    return g;
}

optics::SensorGeometry read_sensor_geometry(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error("sensor calibration: cannot open " + path.string());
    }
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw std::runtime_error("sensor calibration: " + path.string() + " is not valid JSON: " + e.what());
    }
    return sensor_geometry_from_json(doc.contains("sensor") ? doc.at("sensor") : doc);
}

}  // namespace slv::calibration
