#include "slv/sim/optics/camera_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace slv::sim::optics {
namespace {

struct DistortionWithJacobian {
    Eigen::Vector2d value;
    Eigen::Matrix2d jacobian;
};

DistortionWithJacobian distort_with_jacobian(const slv::optics::CameraIntrinsics& c, const Eigen::Vector2d& xy) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    const double dradial_dr2 = c.k1 + r2 * (2.0 * c.k2 + 3.0 * r2 * c.k3);
    DistortionWithJacobian d;
    d.value = {x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
               y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y};
    d.jacobian << radial + 2.0 * x * x * dradial_dr2 + 2.0 * c.p1 * y + 6.0 * c.p2 * x,
        2.0 * x * y * dradial_dr2 + 2.0 * c.p1 * x + 2.0 * c.p2 * y,
        2.0 * x * y * dradial_dr2 + 2.0 * c.p1 * x + 2.0 * c.p2 * y,
        radial + 2.0 * y * y * dradial_dr2 + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
    return d;
}

// tan of the ray's angle to the normal in a medium of index n, for the invariant s = n sin(angle).
double tan_in_medium(double s, double n) {
    const double sine = s / n;
    return sine / std::sqrt(1.0 - sine * sine);
}
double dtan_ds(double s, double n) {
    const double sine = s / n;
    const double c2 = 1.0 - sine * sine;
    return 1.0 / (n * c2 * std::sqrt(c2));
}

}  // namespace

Eigen::Vector2d distort(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& xy) {
    return distort_with_jacobian(camera, xy).value;
}

Eigen::Vector2d undistort(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& xy_distorted) {
    if (camera.k1 == 0.0 && camera.k2 == 0.0 && camera.p1 == 0.0 && camera.p2 == 0.0 && camera.k3 == 0.0)
        return xy_distorted;
    Eigen::Vector2d xy = xy_distorted;
    for (int i = 0; i < 50; ++i) {
        const auto d = distort_with_jacobian(camera, xy);
        const Eigen::Vector2d step = d.jacobian.inverse() * (d.value - xy_distorted);
        xy -= step;
        if (step.norm() < 1e-16) break;
    }
    return xy;
}

Eigen::Vector3d pixel_to_air_direction(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& uv) {
    const Eigen::Vector2d distorted{(uv.x() - camera.u0) / camera.fx, (uv.y() - camera.v0) / camera.fy};
    const Eigen::Vector2d xy = undistort(camera, distorted);
    return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

Eigen::Vector2d air_direction_to_pixel(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector3d& direction) {
    const Eigen::Vector2d xy = distort(camera, {direction.x() / direction.z(), direction.y() / direction.z()});
    return {camera.fx * xy.x() + camera.u0, camera.fy * xy.y() + camera.v0};
}

std::optional<PortPassage> pixel_to_water_ray(const slv::optics::SensorGeometry& sensor, const Eigen::Vector2d& uv) {
    return trace_through_port(sensor.port, {Eigen::Vector3d::Zero(), pixel_to_air_direction(sensor.camera, uv)});
}

std::optional<ForwardProjection> project_water_point(const slv::optics::SensorGeometry& sensor,
                                                     const Eigen::Vector3d& point_cam) {
    const auto& port = sensor.port;
    const Eigen::Vector3d& n = port.normal;
    const double height = n.dot(point_cam);
    const double water_depth = height - port.d0_mm - port.glass_thickness_mm;
    if (water_depth <= 0.0) return std::nullopt;
    const Eigen::Vector3d lateral = point_cam - height * n;
    const double rho = lateral.norm();
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    if (rho > 0.0) e = lateral / rho;

    // Radial distance reached at the point's height, as a function of s = n_air sin(air angle):
    // monotonic and convex, so Newton is safe once bracketed; bisection guards the steps.
    const auto radial = [&](double s) {
        return port.d0_mm * tan_in_medium(s, port.n_air) + port.glass_thickness_mm * tan_in_medium(s, port.n_glass) +
               water_depth * tan_in_medium(s, port.n_water);
    };
    const auto radial_slope = [&](double s) {
        return port.d0_mm * dtan_ds(s, port.n_air) + port.glass_thickness_mm * dtan_ds(s, port.n_glass) +
               water_depth * dtan_ds(s, port.n_water);
    };
    double lo = 0.0;
    double hi = std::min({port.n_air, port.n_glass, port.n_water}) * (1.0 - 1e-15);
    // Straight-line guess, as if all were water.
    double s = std::min(0.5 * hi, port.n_water * rho / std::hypot(rho, height));
    int iterations = 0;
    for (; iterations < 100 && rho > 0.0; ++iterations) {
        const double residual = radial(s) - rho;
        if (residual == 0.0) break;
        if (residual > 0.0) hi = s; else lo = s;
        const double newton = s - residual / radial_slope(s);
        // Converged when Newton moves s by a few ulps (then ~1e-13 px); test this before the
        // bracket, which a step of one ulp can leave.
        if (std::abs(newton - s) <= 4.0 * std::numeric_limits<double>::epsilon() * s) {
            s = newton;
            break;
        }
        s = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
        if (hi - lo <= 1e-17) break;
    }
    if (rho == 0.0) s = 0.0;

    ForwardProjection result;
    result.iterations = iterations;
    const double sin_air = s / port.n_air;
    result.air_direction = std::sqrt(1.0 - sin_air * sin_air) * n + sin_air * e;
    if (result.air_direction.z() <= 0.0) return std::nullopt;
    result.outer_point = (port.d0_mm + port.glass_thickness_mm) * n +
                         (port.d0_mm * tan_in_medium(s, port.n_air) +
                          port.glass_thickness_mm * tan_in_medium(s, port.n_glass)) * e;
    result.water_path_mm = (point_cam - result.outer_point).norm();
    result.uv = air_direction_to_pixel(sensor.camera, result.air_direction);
    return result;
}

}  // namespace slv::sim::optics
