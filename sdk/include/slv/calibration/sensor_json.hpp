#pragma once
// Reads the sensor geometry from JSON: the "sensor" object of the reference frames' format
// (intrinsics, distortion, port, lasers; millimetres). A missing or malformed field is refused
// with a std::runtime_error that names it.
#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::calibration {

[[nodiscard]] optics::SensorGeometry sensor_geometry_from_json(const nlohmann::json& sensor);

// A JSON file holding either a sensor object or a document with a "sensor" key.
[[nodiscard]] optics::SensorGeometry read_sensor_geometry(const std::filesystem::path& path);

}  // namespace slv::calibration
