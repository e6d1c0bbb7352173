#pragma once
// Rays through the flat port (paper eqs. 14-16): Snell's law in vector form at the air-glass and
// glass-water surfaces. Pixel -> ray in water is closed form; so is a laser ray into the water.
#include <optional>

#include <Eigen/Core>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::optics {

struct Ray {
    Eigen::Vector3d origin;
    Eigen::Vector3d direction;  // unit
};

// Refracts unit direction d at a surface of unit normal n (pointing along the travel direction)
// from index n1 into n2. Empty on total internal reflection.
[[nodiscard]] std::optional<Eigen::Vector3d> refract(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double n1,
                                                     double n2);

// The normalised, undistorted air-side direction of pixel (u, v) (OpenCV model inverted by
// fixed-point iteration).
[[nodiscard]] Eigen::Vector3d pixel_direction(const CameraIntrinsics& camera, double u, double v);

// A ray from `origin` in air (inside the housing) along `direction`, traced through both port
// surfaces: the returned ray starts on the outer surface, in water. Empty if it misses the port
// (travels away from it) or is totally reflected.
[[nodiscard]] std::optional<Ray> trace_into_water(const FlatPort& port, const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction);

// The camera ray of pixel (u, v), in water.
[[nodiscard]] std::optional<Ray> camera_ray_in_water(const SensorGeometry& sensor, double u, double v);

}  // namespace slv::optics
