#pragma once
// Traces each laser's fan from its origin through the port into the scene, and finds what the
// camera sees of it: first hit (laser shadows), visibility (surface facing the camera, water path to
// the port unobstructed, inside the image) and the exact sub-pixel image position. The fan is
// sampled adaptively: neighbouring visible samples are less than `fan_step_px` apart in the image,
// and every change of what is seen is located by bisection in the fan angle.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slv/optics/sensor_geometry.hpp"
#include "slv/sim/scene/scene.hpp"

namespace slv::sim::render {

struct FanTraceSettings {
    int coarse_rays = 2048;          // uniform samples over the whole fan before refinement
    double fan_step_px = 0.25;       // max image distance between neighbouring visible samples
    double visibility_eps_mm = 1e-4; // ray start offset for hits and occlusion tests
    double gt_max_gap_px = 1.5;      // neighbours further apart than this start a new stripe piece
    double gt_tol_px = 1e-9;         // column roots
    double boundary_tol_rad = 1e-13; // bisection of visibility changes
    double image_margin_px = 4.0;    // samples this far outside the image are still drawn (their blur reaches in)
};

// What one ray of a fan (one fan angle, one offset across the sheet) does.
struct FanSample {
    double fan_angle = 0.0;
    bool hit = false;
    int primitive = -1;
    bool visible = false;   // hit, facing the camera, unobstructed, and inside the image
    bool drawn = false;     // the same, but inside the image grown by the margin
    Eigen::Vector3d p_cam = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d laser_dir_world = Eigen::Vector3d::UnitZ();  // in water
    Eigen::Vector3d camera_air_dir = Eigen::Vector3d::UnitZ();   // from the optical centre (camera frame)
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    double laser_water_path_mm = 0.0;
    double camera_water_path_mm = 0.0;
    double laser_air_glass_cos = 1.0;  // cos of the laser's incidence on the inner port surface
    double camera_air_glass_cos = 1.0;
    // The class that groups samples into stripe pieces: the primitive if visible, else -1.
    [[nodiscard]] int piece_class() const { return visible ? primitive : -1; }
    [[nodiscard]] int draw_class() const { return drawn ? primitive : -1; }
};

struct LaserSetup {
    const slv::optics::SensorGeometry& sensor;
    const scene::Scene& scene;
    Eigen::Isometry3d T_world_cam;
};

// One fan ray of laser `laser_index` (0 or 1), offset `sheet_offset_mm` along m = c x f (the
// sheet's thickness direction, collimated) from the origin. Without check_visibility the hit is
// only projected (visible and drawn stay false).
[[nodiscard]] FanSample trace_fan_ray(const LaserSetup& setup, int laser_index, double fan_angle,
                                      double sheet_offset_mm = 0.0, double visibility_eps_mm = 1e-4,
                                      double image_margin_px = 4.0, bool check_visibility = true);

// The fan's centre sheet, sampled adaptively, in increasing fan angle.
[[nodiscard]] std::vector<FanSample> sample_fan(const LaserSetup& setup, int laser_index, const FanTraceSettings& settings);

// A ground-truth point: one per integer column crossed by each continuous stripe piece.
struct GroundTruthPoint {
    int laser = 0;  // id, 1 or 2
    int piece = 0;
    double u = 0.0, v = 0.0;
    int primitive = -1;
    double fan_angle = 0.0;
    Eigen::Vector3d p_cam, p_world, normal_world;
    double incidence_deg = 0.0;
    double laser_water_path_mm = 0.0;
};

// Pieces: consecutive visible samples on the same primitive, closer than gt_max_gap_px. Returns the
// piece index of every sample (-1 where not visible). for_drawing: group the `drawn` samples instead.
[[nodiscard]] std::vector<int> assign_pieces(const std::vector<FanSample>& samples, const FanTraceSettings& settings,
                                             bool for_drawing = false);

// The exact ground truth of one laser from its samples (roots of u(a) = integer column).
[[nodiscard]] std::vector<GroundTruthPoint> ground_truth(const LaserSetup& setup, int laser_index,
                                                         const std::vector<FanSample>& samples,
                                                         const std::vector<int>& pieces, const FanTraceSettings& settings);

}  // namespace slv::sim::render
