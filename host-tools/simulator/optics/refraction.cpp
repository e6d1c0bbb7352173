#include "slv/sim/optics/refraction.hpp"

#include <cmath>

namespace slv::sim::optics {

std::optional<Eigen::Vector3d> refract(const Eigen::Vector3d& incident, const Eigen::Vector3d& normal, double n1,
                                       double n2) {
    const double mu = n1 / n2;
    const double cos_in = incident.dot(normal);
    const double sin2_out = mu * mu * (1.0 - cos_in * cos_in);
    if (sin2_out > 1.0) return std::nullopt;
    // Tangential part scales by mu; the normal part is whatever keeps the result unit.
    const Eigen::Vector3d out = mu * incident + (std::sqrt(1.0 - sin2_out) - mu * cos_in) * normal;
    return out.normalized();
}

std::optional<PortPassage> trace_through_port(const slv::optics::FlatPort& port, const Ray& air_ray) {
    const Eigen::Vector3d& n = port.normal;
    const double along = air_ray.direction.dot(n);
    if (along <= 0.0) return std::nullopt;
    PortPassage passage;
    passage.inner_point = air_ray.origin + ((port.d0_mm - n.dot(air_ray.origin)) / along) * air_ray.direction;
    const auto glass = refract(air_ray.direction, n, port.n_air, port.n_glass);
    if (!glass) return std::nullopt;
    passage.glass_direction = *glass;
    passage.outer_point = passage.inner_point + (port.glass_thickness_mm / glass->dot(n)) * *glass;
    const auto water = refract(*glass, n, port.n_glass, port.n_water);
    if (!water) return std::nullopt;
    passage.water_direction = *water;
    return passage;
}

}  // namespace slv::sim::optics
