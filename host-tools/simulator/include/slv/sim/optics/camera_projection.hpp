#pragma once
// The camera seen through the flat port: pixel -> ray in water (pinhole, OpenCV distortion
// inverted by Newton's method, Snell at both port surfaces) and its exact inverse, a 3-D point in
// water -> sub-pixel (u, v), solved as a 1-D root in the plane of the port normal and the point.
#include <optional>

#include <Eigen/Core>

#include "slv/optics/sensor_geometry.hpp"
#include "slv/sim/optics/refraction.hpp"

namespace slv::sim::optics {

// OpenCV distortion of normalised air-side coordinates.
[[nodiscard]] Eigen::Vector2d distort(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& xy);
// Inverse of distort() by Newton's method (analytic Jacobian), to ~1e-15.
[[nodiscard]] Eigen::Vector2d undistort(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& xy_distorted);

// Unit direction in air (camera frame) of pixel position (u, v).
[[nodiscard]] Eigen::Vector3d pixel_to_air_direction(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& uv);
// Pixel position of an air-side direction (direction.z() > 0).
[[nodiscard]] Eigen::Vector2d air_direction_to_pixel(const slv::optics::CameraIntrinsics& camera,
                                                     const Eigen::Vector3d& direction);

// The camera's ray for pixel (u, v) through the port; empty on total internal reflection.
[[nodiscard]] std::optional<PortPassage> pixel_to_water_ray(const slv::optics::SensorGeometry& sensor,
                                                            const Eigen::Vector2d& uv);

// The exact refracted path from the optical centre to a point in water.
struct ForwardProjection {
    Eigen::Vector2d uv;                 // sub-pixel image position
    Eigen::Vector3d air_direction;      // unit, leaves the optical centre
    Eigen::Vector3d outer_point;        // where the path leaves the port into water
    double water_path_mm = 0.0;         // outer_point -> point
    int iterations = 0;
};

// Forward projection of point_cam (camera frame, beyond the outer port surface). Empty if the point
// is not in water or the path leaves the camera's front hemisphere.
[[nodiscard]] std::optional<ForwardProjection> project_water_point(const slv::optics::SensorGeometry& sensor,
                                                                   const Eigen::Vector3d& point_cam);

}  // namespace slv::sim::optics
