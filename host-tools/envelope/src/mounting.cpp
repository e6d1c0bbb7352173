#include "slv/envelope/mounting.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "slv/optics/refraction.hpp"

namespace slv::envelope {

const char* describe(Mounting mounting) {
    switch (mounting) {
        case Mounting::Parallel: return "parallel";
        case Mounting::Converging: return "converging";
    }
    return "unknown";
}

std::optional<Mounting> parse_mounting(const std::string& name) {
    for (const Mounting m : all_mountings())
        if (name == describe(m)) return m;
    return std::nullopt;
}

std::vector<Mounting> all_mountings() { return {Mounting::Parallel, Mounting::Converging}; }

calibration::SensorCalibration mounting_calibration(Mounting mounting) {
    if (mounting == Mounting::Parallel) return calibration::default_calibration();
    return calibration::parse_calibration(nlohmann::json::parse(converging_calibration_json()));
}

double field_half_width_mm(const optics::SensorGeometry& sensor, double depth_mm) {
    double half = INFINITY;
    for (const double u : {0.0, sensor.camera.width - 1.0}) {
        const auto ray = optics::camera_ray_in_water(sensor, u, sensor.camera.v0);
        if (!ray || ray->direction.z() <= 0.0) continue;
        const double t = (depth_mm - ray->origin.z()) / ray->direction.z();
        half = std::min(half, std::abs(ray->origin.x() + t * ray->direction.x()));
    }
    return std::isfinite(half) ? half : 0.0;
}

}  // namespace slv::envelope
