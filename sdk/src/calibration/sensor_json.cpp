#include "slv/calibration/sensor_json.hpp"

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"

// Kept for the callers that need only the geometry; the one parser is calibration_file.cpp.
namespace slv::calibration {

optics::SensorGeometry sensor_geometry_from_json(const nlohmann::json& sensor) {
    return parse_calibration(sensor).geometry;
}

optics::SensorGeometry read_sensor_geometry(const std::filesystem::path& path) {
    return read_calibration(path).geometry;
}

}  // namespace slv::calibration
