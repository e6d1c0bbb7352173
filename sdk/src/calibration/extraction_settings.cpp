#include "slv/calibration/extraction_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "slv/optics/refraction.hpp"
#include "slv/triangulation/compact_table_builder.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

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

std::optional<DepthRange> visible_depth_range(const optics::SensorGeometry& sensor) {
    // 1 mm steps from just beyond the port: the first and the last depth of the first run where
    // both central rays are imaged.
    std::optional<DepthRange> range;
    for (double z = 20.0; z <= kMaxExtractionDepthMm; z += 1.0) {
        const bool both = stripe_row_at_depth(sensor, 0, z) && stripe_row_at_depth(sensor, 1, z);
        if (both && !range) {
            range = DepthRange{z, z};
        } else if (both) {
            range->max_mm = z;
        } else if (range) {
            break;
        }
    }
    return range;
}

DepthRange stripe_depth_range(const optics::SensorGeometry& sensor, const DepthRange& visible) {
    DepthRange range = visible;
    for (double z = visible.min_mm - 1.0; z >= 20.0; z -= 1.0) {
        if (!stripe_row_at_depth(sensor, 0, z) && !stripe_row_at_depth(sensor, 1, z)) break;
        range.min_mm = z;
    }
    return range;
}

namespace {

// A derived setting as the extraction's 16-bit field, range-checked before the cast (a cast of an
// out-of-range double is undefined and printed nonsense such as "-2147483648 mm").
std::uint16_t setting_u16(double value, const char* setting, const char* fields) {
    if (!std::isfinite(value) || value < 0.0 || value > 65535.0) {
        throw std::invalid_argument(std::string("stripe extraction: the calibration gives ") + setting + " = " + std::to_string(value) +
                                    ", outside 0..65535; check the calibration's " + fields);
    }
    return static_cast<std::uint16_t>(value);
}

// Lateral position (camera y) of a laser's central ray at depth z, in water.
std::optional<double> central_ray_y(const optics::SensorGeometry& sensor, int laser, double z) {
    const optics::LineLaser& l = sensor.lasers[static_cast<std::size_t>(laser)];
    const auto ray = optics::trace_into_water(sensor.port, l.origin_mm, l.central_dir);
    if (!ray || ray->direction.z() <= 0.0 || z <= ray->origin.z()) return std::nullopt;
    return ray->origin.y() + (z - ray->origin.z()) / ray->direction.z() * ray->direction.y();
}

}  // namespace

std::unique_ptr<ExtractionSetup> derive_extraction_setup(const optics::SensorGeometry& sensor, stripe::ExtractionSettings base) {
    const auto range = visible_depth_range(sensor);
    if (!range || range->max_mm - range->min_mm < 10.0) {
        throw std::invalid_argument(
            "stripe extraction: there is no depth at which both lasers' stripes are in the image; check the calibration's "
            "lasers (origin_mm, central_dir) and intrinsics");
    }
    // Two sheets that give the same stripe at every depth cannot be told apart (a laser's origin or
    // direction copied from the other): no row peak could ever be attributed to one of them.
    double widest_row_gap = 0.0;
    for (double z = range->min_mm; z <= range->max_mm; z += 1.0) {
        const auto row1 = stripe_row_at_depth(sensor, 0, z), row2 = stripe_row_at_depth(sensor, 1, z);
        if (row1 && row2) widest_row_gap = std::max(widest_row_gap, std::abs(*row1 - *row2));
    }
    if (widest_row_gap < kMinStripeSeparationPx) {
        throw std::invalid_argument(
            "stripe extraction: the two lasers' stripes lie within " + std::to_string(static_cast<int>(kMinStripeSeparationPx)) +
            " px of each other at every depth, so no stripe can be told to be laser 1's or laser 2's; check that "
            "lasers[0] and lasers[1] (origin_mm, central_dir) are two different lasers");
    }
    // The device's table holds depths from kMinCompactTableDepthMm: stripes already in the image closer to
    // the port than that mean intrinsics or lasers that no sensor of this design has.
    if (stripe_depth_range(sensor, *range).min_mm <= triangulation::kMinCompactTableDepthMm) {
        throw std::invalid_argument(
            "stripe extraction: the calibration puts the lasers' stripes in the image already " +
            std::to_string(static_cast<int>(stripe_depth_range(sensor, *range).min_mm)) + " mm from the camera, closer than the " +
            std::to_string(static_cast<int>(triangulation::kMinCompactTableDepthMm)) +
            " mm the device's triangulation holds; check the calibration's intrinsics (fx, fy: focal lengths in pixels) and "
            "lasers (origin_mm, central_dir)");
    }
    base.image_width = static_cast<std::uint16_t>(sensor.camera.width);
    base.image_height = static_cast<std::uint16_t>(sensor.camera.height);
    // Eq. 2's ROI around the brightest row must reach every row a stripe can be in: at the ends of
    // the depth range the two stripes (and a raised pipe's) span nearly the whole image.
    base.roi_half_width = static_cast<std::uint16_t>(sensor.camera.height - 1);
    const DepthRange stripe_range = stripe_depth_range(sensor, *range);
    constexpr const char* kLaserFields = "lasers (origin_mm, central_dir) and intrinsics";
    base.min_depth_mm = setting_u16(std::ceil(stripe_range.min_mm), "min_depth_mm", kLaserFields);
    base.max_depth_mm = setting_u16(std::floor(stripe_range.max_mm), "max_depth_mm", kLaserFields);
    base.pair_min_depth_mm = setting_u16(std::ceil(range->min_mm), "pair_min_depth_mm", kLaserFields);
    // Both stripes on one seabed: their depths differ by the sheets' distance on the seabed times
    // the tangent of the steepest tilt (slope with roll or pitch), plus a margin for the row peaks'
    // depth being read at one column.
    double widest = 0.0;
    for (double z = range->min_mm; z <= range->max_mm; z += 10.0) {
        const auto y1 = central_ray_y(sensor, 0, z), y2 = central_ray_y(sensor, 1, z);
        if (y1 && y2) widest = std::max(widest, std::abs(*y1 - *y2));
    }
    base.max_seabed_step_mm = setting_u16(std::ceil(widest * std::tan(kMaxSeabedTiltDeg * M_PI / 180.0)) + 20.0,
                                          "max_seabed_step_mm (the lasers' spacing times the steepest seabed tilt)",
                                          "lasers[0].origin_mm and lasers[1].origin_mm (their spacing), central_dir");
    auto setup = std::make_unique<ExtractionSetup>();
    setup->depth_range = *range;
    setup->stripe_range = stripe_range;
    triangulation::CompactTableSettings table_settings;
    table_settings.min_depth_mm = base.min_depth_mm;
    table_settings.max_depth_mm = base.max_depth_mm;
    try {
        const triangulation::ExactSheetModel model(sensor);
        for (int laser = 0; laser < 2; ++laser) {
            setup->tables[static_cast<std::size_t>(laser)] = triangulation::build_compact_table(model, laser, table_settings);
        }
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("stripe extraction: ") + e.what());
    }
    const stripe::SettingsCheck check = stripe::validate(base);
    if (!check.ok) {
        throw std::invalid_argument(std::string("stripe extraction: the calibration gives an invalid setting ") + check.field +
                                    ": " + check.reason);
    }
    setup->settings = base;
    return setup;
}

}  // namespace slv::calibration
