#pragma once
// Loads one folder of the reference frames (shared/reference/frames/<case>/, see its README.md):
// the noisy and clean images, the ground-truth CSV and, from the JSON, the sensor, the camera pose
// and the pipe's pose relative to the camera.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pgm.hpp"
#include "slv/optics/sensor_geometry.hpp"

namespace slv::test {

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<std::array<double, 4>, 4>;  // row-major, m[row][col]

struct ReferenceIntrinsics {
    double fx = 0.0;
    double fy = 0.0;
    double u0 = 0.0;
    double v0 = 0.0;
};

// OpenCV (k1, k2, p1, p2, k3) on normalised air-side coordinates.
struct ReferenceDistortion {
    double k1 = 0.0;
    double k2 = 0.0;
    double p1 = 0.0;
    double p2 = 0.0;
    double k3 = 0.0;
};

// Flat port: inner glass surface n.x = d0, outer n.x = d0 + thickness (camera frame, mm).
struct ReferencePort {
    Vec3 normal{};
    double d0_mm = 0.0;
    double glass_thickness_mm = 0.0;
    double n_air = 0.0;
    double n_glass = 0.0;
    double n_water = 0.0;
};

// Fan rays d(a) = cos(a) central_dir + sin(a) fan_dir from origin, |a| <= fan_half_angle.
struct ReferenceLaser {
    int id = 0;
    Vec3 origin_mm{};
    Vec3 central_dir{};
    Vec3 fan_dir{};
    double fan_half_angle_deg = 0.0;
    double sheet_half_width_1e2_mm = 0.0;  // Gaussian sheet thickness, 1/e^2 half width
};

struct ReferenceSensor {
    int image_width = 0;
    int image_height = 0;
    ReferenceIntrinsics intrinsics;
    ReferenceDistortion distortion;
    ReferencePort port;
    std::vector<ReferenceLaser> lasers;  // in file order (ids 1, 2)
};

// One row of frame_NNNN_gt.csv: a point on the centre of a laser sheet, one per integer column u
// crossed by each continuous stripe piece; (u, v) its exact image position.
struct ReferenceGtPoint {
    int laser = 0;
    int piece = 0;
    double u = 0.0;
    double v = 0.0;
    std::string surface;      // e.g. "seabed", "pipe0/seg0"
    std::string object;       // e.g. "seabed", "pipe0"
    std::string object_type;  // e.g. "seabed", "pipe", "plate"
    Vec3 p_cam_mm{};
    Vec3 p_world_mm{};
};

// ground_truth.pipe_relative[i]: the pipe's pose relative to the camera.
struct ReferencePipeRelative {
    std::string pipe;
    double lateral_mm = 0.0;
    double heading_deg = 0.0;
    double height_above_axis_mm = 0.0;
    double height_above_top_mm = 0.0;
    double perpendicular_mm = 0.0;
    double horizontal_distance_mm = 0.0;
    double arc_length_mm = 0.0;
    Vec3 axis_point_cam_mm{};
    Vec3 axis_tangent_cam{};
    Vec3 axis_point_world_mm{};
    Vec3 axis_tangent_world{};
};

struct ReferenceFrame {
    std::filesystem::path folder;
    std::string case_name;  // JSON "case", e.g. "pb_straight_pipe_parallel"
    GrayImage image;        // frame_NNNN.pgm, with noise
    GrayImage image_clean;  // frame_NNNN_clean.pgm
    std::vector<ReferenceGtPoint> ground_truth;  // CSV rows in file order
    ReferenceSensor sensor;
    optics::SensorGeometry geometry;  // the same sensor, read by the SDK's calibration reader
    Mat4 T_world_cam{};  // X_world = R X_cam + t
    std::vector<ReferencePipeRelative> pipe_relative;  // empty if the scene has no pipe
    nlohmann::json pipe_relative_json;                 // ground_truth.pipe_relative as stored (null if absent)
    nlohmann::json document;                           // the whole JSON

    [[nodiscard]] const ReferenceLaser& laser(int id) const;  // throws std::out_of_range
};

// Loads <folder>/frame_NNNN{.pgm,_clean.pgm,_gt.csv,.json}. Throws std::runtime_error naming the
// file and what is missing or malformed.
[[nodiscard]] ReferenceFrame load_reference_frame(const std::filesystem::path& folder, int frame_index = 0);

// The CSV alone (same errors).
[[nodiscard]] std::vector<ReferenceGtPoint> read_reference_gt_csv(const std::filesystem::path& path);

}  // namespace slv::test
