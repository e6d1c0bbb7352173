#include "slv/envelope/case_scene.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace slv::envelope {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;
// Half the pipe's length either side of the crossing: its ends stay far outside the view.
constexpr double kHalfLength = 1500.0;

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Seabed frame -> world: the rotation taking +z to the tilted seabed normal.
Eigen::Matrix3d seabed_rotation(const CaseParameters& p) {
    const double a = p.slope_azimuth_deg * kRad;
    const Eigen::Vector3d axis(-std::sin(a), std::cos(a), 0.0);
    return Eigen::AngleAxisd(p.slope_deg * kRad, axis).toRotationMatrix();
}

// The axis polyline in the seabed frame (x along the track, z along the seabed normal).
std::vector<Eigen::Vector3d> axis_vertices(const CaseParameters& p) {
    const double r = 0.5 * p.diameter_mm;
    const double yaw = p.yaw_deg * kRad;
    const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    // Where the axis crosses the camera's track line (x = 0); starboard is world -y.
    const Eigen::Vector3d crossing(0.0, -p.lateral_mm, 0.0);
    const auto at = [&](double s, double axis_height) -> Eigen::Vector3d { return crossing + s * along + axis_height * up; };
    const double axis_height = p.top_mm - r;
    switch (p.shape) {
        case PipeShape::None:
            return {};
        case PipeShape::Straight:
        case PipeShape::FreeSpan:
            return {at(-kHalfLength, axis_height), at(kHalfLength, axis_height)};
        case PipeShape::RisingLeg: {
            // Resting up to s0, rising at the rise angle, the top at the crossing is top_mm; level
            // again well beyond the view.
            const double slope = std::tan(p.rise_angle_deg * kRad);
            const double s0 = -(p.top_mm - p.diameter_mm) / slope;
            const double s1 = 250.0;
            const double top1 = p.diameter_mm + (s1 - s0) * slope;
            return {at(std::min(s0 - 500.0, -kHalfLength), r), at(s0, r), at(s1, top1 - r), at(s1 + kHalfLength, top1 - r)};
        }
        case PipeShape::HorizontalBend: {
            const Eigen::Vector3d vertex = at(p.bend_position_mm, axis_height);
            const Eigen::Vector3d out = Eigen::AngleAxisd(p.bend_angle_deg * kRad, up) * along;
            return {at(-kHalfLength, axis_height), vertex, vertex + kHalfLength * out};
        }
        case PipeShape::VerticalBend: {
            const Eigen::Vector3d vertex = at(p.bend_position_mm, axis_height);
            const double b = p.bend_angle_deg * kRad;
            const Eigen::Vector3d out = std::cos(b) * along + std::sin(b) * up;
            return {at(-kHalfLength, axis_height), vertex, vertex + 800.0 * out};
        }
    }
    return {};
}

// A block under a free span, beside the stripes, from the seabed up to the pipe's bottom.
json support_json(const CaseParameters& p, const Eigen::Matrix3d& to_world) {
    const double r = 0.5 * p.diameter_mm;
    const double yaw = p.yaw_deg * kRad;
    const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d across(-std::sin(yaw), std::cos(yaw), 0.0);
    const double bottom = p.top_mm - p.diameter_mm;
    const double s = p.support_position_mm;
    const Eigen::Vector3d centre(s * along.x(), -p.lateral_mm + s * along.y(), 0.5 * bottom - 5.0);
    const Eigen::Vector3d half(60.0, 1.4 * r, 0.5 * bottom + 5.0);  // sunk 10 mm into the seabed
    json axes = json::array({vec_json(to_world * along), vec_json(to_world * across), vec_json(to_world * Eigen::Vector3d::UnitZ())});
    return {{"type", "support"},
            {"name", "support0"},
            {"albedo", 0.45},
            {"primitives", json::array({{{"type", "box"},
                                         {"name", "support0/box"},
                                         {"centre_mm", vec_json(to_world * centre)},
                                         {"axes", axes},
                                         {"half_extents_mm", vec_json(half)}}})}};
}

}  // namespace

json case_scene_json(const CaseParameters& p) {
    const Eigen::Matrix3d to_world = seabed_rotation(p);
    json scene = {
        {"name", std::string("envelope-") + describe(p.shape)},
        {"seabed",
         {{"type", "plane"},
          {"name", "seabed"},
          {"z_mm", 0.0},
          {"normal", vec_json(to_world * Eigen::Vector3d::UnitZ())},
          {"albedo_mean", 0.3},
          {"texture",
           {{"amplitude", 0.15}, {"scales_mm", {60.0, 17.0, 5.0, 1.5}}, {"weights", {0.4, 0.3, 0.2, 0.1}}, {"seed", p.seed % 1000003ULL}}}}},
        {"objects", json::array()},
        {"water", {{"attenuation_per_m", p.attenuation_per_m}, {"backscatter_per_m", p.backscatter_per_m}}},
        {"ambient", {{"downwelling_irradiance_W_m2", 20.0}}},
    };
    const std::vector<Eigen::Vector3d> axis = axis_vertices(p);
    if (!axis.empty()) {
        json vertices = json::array();
        for (const auto& v : axis) vertices.push_back(vec_json(to_world * v));
        scene["objects"].push_back({{"type", "pipeline"},
                                    {"name", "pipe0"},
                                    {"axis_vertices_mm", vertices},
                                    {"radius_mm", 0.5 * p.diameter_mm},
                                    {"bend_radius_mm", p.bend_radius_mm},
                                    {"albedo", 0.5},
                                    {"end_caps", true}});
    }
    if (p.support && p.top_mm - p.diameter_mm > 10.0) scene["objects"].push_back(support_json(p, to_world));
    return scene;
}

Eigen::Isometry3d case_camera_pose(const CaseParameters& p, const calibration::SensorCalibration& calibration) {
    // Vehicle FRD axes in the world for heading +x: forward +x, starboard -y, down -z.
    Eigen::Matrix3d level;
    level << 1.0, 0.0, 0.0,  //
        0.0, -1.0, 0.0,      //
        0.0, 0.0, -1.0;
    Eigen::Isometry3d world_vehicle = Eigen::Isometry3d::Identity();
    world_vehicle.linear() = level * Eigen::AngleAxisd(p.pitch_deg * kRad, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             Eigen::AngleAxisd(p.roll_deg * kRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Eigen::Isometry3d world_cam = world_vehicle * calibration.T_vehicle_camera;
    world_cam.translation() = Eigen::Vector3d(0.0, 0.0, p.altitude_mm);
    return world_cam;
}

sim::render::RenderParameters case_render_parameters(const CaseParameters& p, const calibration::SensorCalibration& c) {
    sim::render::RenderParameters r;
    r.image.exposure_s = c.exposure_s;
    for (std::size_t i = 0; i < 2; ++i) {
        r.lasers[i].power_W = c.lasers[i].power_w;
        r.lasers[i].sheet_half_width_1e2_mm = c.lasers[i].sheet_half_width_1e2_mm;
        r.lasers[i].wavelength_nm = c.lasers[i].wavelength_nm;
    }
    r.image.marine_snow_count = p.marine_snow;
    return r;
}

}  // namespace slv::envelope
