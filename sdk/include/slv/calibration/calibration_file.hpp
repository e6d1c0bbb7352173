#pragma once
// The sensor's calibration file (docs/calibration-format.md): one versioned JSON format that holds
// everything the SDK and the simulator need to know about one sensor: camera and lens, flat port,
// both lasers with their emission, exposure, and where the camera sits on the vehicle.
// Readers refuse a malformed or physically impossible file with a message that names the field.
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::calibration {

inline constexpr const char* kCalibrationFormat = "slv-calibration";
inline constexpr int kCalibrationVersion = 1;

// What a laser emits (its geometry is in SensorGeometry::lasers).
struct LaserEmission {
    int id = 1;                             // as printed on the housing; laser 1 is lasers[0]
    double sheet_half_width_1e2_mm = 0.5;   // Gaussian 1/e^2 half-width across the sheet
    double power_w = 0.08;
    double wavelength_nm = 450.0;
};

struct SensorCalibration {
    std::string name = "slv default (system.md)";
    std::string serial;  // empty: not a calibrated unit
    optics::SensorGeometry geometry;
    std::array<LaserEmission, 2> lasers{LaserEmission{1}, LaserEmission{2}};
    double exposure_s = 0.001;
    // X_vehicle = R X_cam + t, t in millimetres; vehicle frame FRD (x forward, y starboard, z down).
    Eigen::Isometry3d T_vehicle_camera = Eigen::Isometry3d::Identity();
};

// The first problem found: the field's path in the file ("port.d0_mm", "lasers[1].fan_dir") and why.
struct CalibrationProblem {
    std::string field;
    std::string reason;
    [[nodiscard]] std::string message() const;  // "sensor calibration: field 'x' <reason>"
};

// system.md's sensor: 1280 x 1024, fx = fy = 2500 px (12 mm lens, 4.8 um pixels), 3 mm glass port
// 10 mm from the optical centre, two parallel 450 nm lasers at y = -30 and -80 mm tilted 8 deg
// towards +y (the reference pb frame's mounting), camera looking down from the vehicle.
[[nodiscard]] SensorCalibration default_calibration();

// Physical plausibility of a calibration; empty if it is acceptable.
[[nodiscard]] std::optional<CalibrationProblem> validate(const SensorCalibration& calibration);

// Parses an "slv-calibration" document, or a version-less "sensor" object of the reference frames
// (the keys it lacks take default_calibration()'s values). Throws std::runtime_error naming the
// field on a malformed, unknown or physically impossible content.
[[nodiscard]] SensorCalibration parse_calibration(const nlohmann::json& document);

// Reads a calibration file; a reference frame's JSON (a document with a "sensor" key) is accepted too.
[[nodiscard]] SensorCalibration read_calibration(const std::filesystem::path& path);

// The document of the current version; parse_calibration(to_json(c)) == c exactly.
[[nodiscard]] nlohmann::json calibration_to_json(const SensorCalibration& calibration);

// Writes the file (refuses, by throwing, a calibration that does not validate).
void write_calibration(const std::filesystem::path& path, const SensorCalibration& calibration);

// Exact equality of every stored value (for round-trip checks).
[[nodiscard]] bool same_calibration(const SensorCalibration& a, const SensorCalibration& b);

}  // namespace slv::calibration
