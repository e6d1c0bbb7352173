#include "slv/calibration/extraction_settings.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "slv/optics/refraction.hpp"

namespace slv::calibration {
namespace {

// The point in water at depth z (camera frame) on the camera ray of pixel (u, v).
std::optional<Eigen::Vector2d> camera_ray_at_depth(const optics::SensorGeometry& sensor, double u, double v, double z) {
    const auto ray = optics::camera_ray_in_water(sensor, u, v);
    if (!ray || ray->direction.z() <= 0.0) {
        return std::nullopt;
    }
    const double t = (z - ray->origin.z()) / ray->direction.z();
    return (ray->origin + t * ray->direction).head<2>();
}

// Pixel of a point in water: Newton's method on the closed-form inverse (pixel -> ray).
std::optional<Eigen::Vector2d> project(const optics::SensorGeometry& sensor, const Eigen::Vector3d& p) {
    const auto& c = sensor.camera;
    Eigen::Vector2d pixel(c.u0 + c.fx * p.x() / p.z(), c.v0 + c.fy * p.y() / p.z());
    for (int i = 0; i < 30; ++i) {
        const auto at = camera_ray_at_depth(sensor, pixel.x(), pixel.y(), p.z());
        const auto du = camera_ray_at_depth(sensor, pixel.x() + 1.0, pixel.y(), p.z());
        const auto dv = camera_ray_at_depth(sensor, pixel.x(), pixel.y() + 1.0, p.z());
        if (!at || !du || !dv) {
            return std::nullopt;
        }
        Eigen::Matrix2d jacobian;
        jacobian.col(0) = *du - *at;
        jacobian.col(1) = *dv - *at;
        const Eigen::Vector2d step = jacobian.inverse() * (p.head<2>() - *at);
        pixel += step;
        if (step.norm() < 1e-9) {
            break;
        }
    }
    return pixel;
}

}  // namespace

std::optional<double> stripe_row_at_depth(const optics::SensorGeometry& sensor, int laser, double depth_mm) {
    const optics::LineLaser& l = sensor.lasers[static_cast<std::size_t>(laser)];
    const auto ray = optics::trace_into_water(sensor.port, l.origin_mm, l.central_dir);
    if (!ray || ray->direction.z() <= 0.0 || depth_mm <= ray->origin.z()) {
        return std::nullopt;
    }
    const Eigen::Vector3d hit = ray->origin + (depth_mm - ray->origin.z()) / ray->direction.z() * ray->direction;
    const auto pixel = project(sensor, hit);
    if (!pixel || pixel->y() < 0.0 || pixel->y() > sensor.camera.height - 1.0) {
        return std::nullopt;
    }
    return pixel->y();
}

std::optional<stripe::ExtractionSettings> derive_extraction_settings(const optics::SensorGeometry& sensor,
                                                                     const SurveyGeometry& survey,
                                                                     stripe::ExtractionSettings base) {
    base.image_width = static_cast<std::uint16_t>(sensor.camera.width);
    base.image_height = static_cast<std::uint16_t>(sensor.camera.height);
    double largest_offset = 0.0;
    for (int laser = 0; laser < 2; ++laser) {
        const auto seabed = stripe_row_at_depth(sensor, laser, survey.working_distance_mm);
        const auto pipe_top = stripe_row_at_depth(sensor, laser, survey.working_distance_mm - survey.max_pipe_height_mm);
        if (!seabed || !pipe_top) {
            return std::nullopt;
        }
        auto& layout = base.layout.lasers[static_cast<std::size_t>(laser)];
        layout.nominal_row = static_cast<std::uint16_t>(std::lround(*seabed));
        layout.pipe_side = *pipe_top < *seabed ? stripe::PipeSide::Above : stripe::PipeSide::Below;
        largest_offset = std::max(largest_offset, std::abs(*pipe_top - *seabed));
    }
    // Peaks of one stripe lie at most the pipe's offset apart (a quarter more for range changes).
    // A stripe's region spans from its pipe peak (the pipe's top, the extreme row) to its seabed
    // peak, widened by h_t: enough for the stripe's thickness, a little roll and a pipe top a bit
    // beyond the peak row, so h_t grows only slowly with the offset.
    base.max_pipe_offset = static_cast<std::uint16_t>(std::ceil(1.25 * largest_offset) + 2.0);
    base.region_half_width = static_cast<std::uint16_t>(std::clamp(std::ceil(0.1 * largest_offset) + 12.0, 24.0, 64.0));
    return base;
}

}  // namespace slv::calibration
