#pragma once
// Snell refraction in vector form and the trace of one ray from air through the flat port's two
// surfaces into water. The simulator's own forward optics: independent of the SDK's inverse model.
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::sim::optics {

struct Ray {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
};

// Refracts the unit direction `incident` at an interface with unit normal `normal` oriented along
// the propagation (incident.dot(normal) > 0), from index n1 into index n2. Empty on total internal
// reflection. The result is unit, coplanar with incident and normal, and n1 sin t1 = n2 sin t2.
[[nodiscard]] std::optional<Eigen::Vector3d> refract(const Eigen::Vector3d& incident,
                                                     const Eigen::Vector3d& normal, double n1, double n2);

// A ray's three legs through the port: air (origin -> inner surface), glass, water.
struct PortPassage {
    Eigen::Vector3d inner_point;   // on n.x = d0
    Eigen::Vector3d glass_direction;
    Eigen::Vector3d outer_point;   // on n.x = d0 + thickness
    Eigen::Vector3d water_direction;
    [[nodiscard]] Ray water_ray() const { return {outer_point, water_direction}; }
};

// Traces a ray that starts in air (n.origin < d0) through both port surfaces. Empty if the ray
// does not head into the port or is totally reflected.
[[nodiscard]] std::optional<PortPassage> trace_through_port(const slv::optics::FlatPort& port, const Ray& air_ray);

}  // namespace slv::sim::optics
