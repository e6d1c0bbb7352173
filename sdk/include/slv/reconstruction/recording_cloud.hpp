#pragma once
// A recording turned into a world point cloud: every frame's stripes extracted (shared/ core),
// triangulated (the chosen sheet model) and placed in the world with the vehicle's pose at the
// frame's exposure, streamed to a cloud writer (bounded memory: one frame's points at a time).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/triangulation/sensor_triangulator.hpp"

namespace slv::reconstruction {

// The vehicle's pose in the world (mm, X_world = R X_vehicle + t) at a time on the recording's
// clock; empty where it is not known (no navigation yet, a gap): that frame gives no points.
using VehiclePoseAt = std::function<std::optional<Eigen::Isometry3d>(std::int64_t time_us)>;

struct CloudJobSettings {
    triangulation::SheetModelKind model = triangulation::SheetModelKind::Table;
    // Empty: the ground-truth sidecar's camera poses (simulated recordings: OUT.slvgt beside OUT.slvrec).
    VehiclePoseAt vehicle_pose;
    std::string pose_description = "ground truth (.slvgt)";
    std::optional<calibration::SensorCalibration> calibration;  // overrides the recording's
    // The extraction needs no working distance. A camera-to-seabed depth (mm, from the DVL) may be
    // given as a hint for frames whose stripes fit either laser; 0: none.
    double camera_to_seabed_hint_mm = 0.0;
    // The exposure's middle is the pose's time (the vehicle moves during the exposure).
    bool pose_at_mid_exposure = true;
};

struct CloudJobReport {
    std::uint64_t frames = 0;
    std::uint64_t frames_with_points = 0;
    std::uint64_t frames_without_pose = 0;
    std::uint64_t points = 0;
    std::uint64_t points_per_laser[2] = {0, 0};
    std::uint64_t pipe_points = 0;
    std::map<std::string, std::uint64_t> frame_statuses;
    std::vector<std::string> damage;  // of the recording and of the sidecar
    bool recording_complete = false;
    std::string model;
    std::string pose;
    double seconds = 0.0;
};

using CloudJobProgress = std::function<void(std::uint64_t frames_done)>;

// Throws std::runtime_error (a recording without metadata, a sidecar missing when it is needed,
// a calibration that cannot triangulate) with what to do; damage inside the files is reported
// and skipped, the rest is used.
[[nodiscard]] CloudJobReport recording_to_cloud(const std::filesystem::path& recording, const CloudJobSettings& settings,
                                                pointcloud::CloudWriter& writer, const CloudJobProgress& progress = {});

// The camera's true pose (mm, X_world = R X_cam + t) in a simulator's ground-truth record. Throws
// std::runtime_error starting with `where` (the sidecar and the frame) unless "T_world_cam" is a
// 4 x 4 array of finite numbers with a rotation (orthonormal, determinant 1, within 1e-6) and a
// last row of 0 0 0 1: a damaged pose would silently move every point of the frame.
[[nodiscard]] Eigen::Isometry3d true_camera_pose(const nlohmann::json& truth, const std::string& where = "ground truth");

// The number of frames a recording holds (from its End record, else by reading it through).
[[nodiscard]] std::uint64_t count_frames(const std::filesystem::path& recording);

}  // namespace slv::reconstruction
