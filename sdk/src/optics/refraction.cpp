#include "slv/optics/refraction.hpp"

#include <cmath>

namespace slv::optics {

std::optional<Eigen::Vector3d> refract(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double n1, double n2) {
    // Eq. 15: r' = rho r + phi n with rho = n1/n2, phi = sqrt(1 - rho^2 (1 - (r.n)^2)) - rho r.n,
    // written for a normal pointing along the travel direction.
    const double rho = n1 / n2;
    const double cos_in = d.dot(n);
    const double radicand = 1.0 - rho * rho * (1.0 - cos_in * cos_in);
    if (radicand < 0.0) {
        return std::nullopt;
    }
    return (rho * d + (std::sqrt(radicand) - rho * cos_in) * n).normalized();
}

Eigen::Vector3d pixel_direction(const CameraIntrinsics& c, double u, double v) {
    const double xd = (u - c.u0) / c.fx;
    const double yd = (v - c.v0) / c.fy;
    double x = xd;
    double y = yd;
    if (c.k1 != 0.0 || c.k2 != 0.0 || c.p1 != 0.0 || c.p2 != 0.0 || c.k3 != 0.0) {
        for (int i = 0; i < 50; ++i) {  // converges to ~1e-15 in a few iterations for lens-like distortion
            const double r2 = x * x + y * y;
            const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
            const double dx = 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
            const double dy = c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
            x = (xd - dx) / radial;
            y = (yd - dy) / radial;
        }
    }
    return Eigen::Vector3d(x, y, 1.0).normalized();
}

std::optional<Ray> trace_into_water(const FlatPort& port, const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d& direction) {
    const Eigen::Vector3d d = direction.normalized();
    const double towards_port = d.dot(port.normal);
    if (towards_port <= 0.0) {
        return std::nullopt;
    }
    // Inner surface n.x = d0, outer surface n.x = d0 + thickness.
    const Eigen::Vector3d p1 = origin + (port.d0_mm - origin.dot(port.normal)) / towards_port * d;
    const auto in_glass = refract(d, port.normal, port.n_air, port.n_glass);
    if (!in_glass) {
        return std::nullopt;
    }
    const Eigen::Vector3d p2 = p1 + port.glass_thickness_mm / in_glass->dot(port.normal) * *in_glass;  // eq. 16
    const auto in_water = refract(*in_glass, port.normal, port.n_glass, port.n_water);
    if (!in_water) {
        return std::nullopt;
    }
    return Ray{p2, *in_water};
}

std::optional<Ray> camera_ray_in_water(const SensorGeometry& sensor, double u, double v) {
    return trace_into_water(sensor.port, Eigen::Vector3d::Zero(), pixel_direction(sensor.camera, u, v));
}

}  // namespace slv::optics
