#pragma once
// The sensor geometry alone, from a calibration document (calibration_file.hpp, which does the
// parsing): an "slv-calibration" file or the "sensor" object of the reference frames' format. A
// missing, malformed or impossible field is refused with a std::runtime_error that names it.
#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::calibration {

[[nodiscard]] optics::SensorGeometry sensor_geometry_from_json(const nlohmann::json& sensor);

// A calibration file, a sensor object, or a document with a "sensor" key (a reference frame).
[[nodiscard]] optics::SensorGeometry read_sensor_geometry(const std::filesystem::path& path);

}  // namespace slv::calibration
