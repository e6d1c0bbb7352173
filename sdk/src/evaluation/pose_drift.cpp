#include "slv/evaluation/pose_drift.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slv/reconstruction/recording_cloud.hpp"
#include "slv/recording/recording_reader.hpp"

namespace slv::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

double heading_rad(const Eigen::Matrix3d& world_from_vehicle, const Eigen::Matrix3d& world_from_level) {
    const Eigen::Matrix3d level_from_vehicle = world_from_level.transpose() * world_from_vehicle;
    return std::atan2(level_from_vehicle(1, 0), level_from_vehicle(0, 0));
}

}  // namespace

std::optional<PoseDrift> evaluate_pose_drift(navigation::PoseSource& estimate, std::span<const TruthPose> truth,
                                             std::int64_t anchor_time_us, const Eigen::Matrix3d& world_from_level,
                                             std::int64_t window_us) {
    const auto first = std::find_if(truth.begin(), truth.end(), [&](const TruthPose& p) { return p.time_us >= anchor_time_us; });
    if (first == truth.end()) return std::nullopt;
    if (!estimate.anchor(first->time_us, first->world_from_vehicle_m, world_from_level)) return std::nullopt;
    PoseDrift d;
    d.anchor_time_us = first->time_us;
    d.window_us = window_us;
    struct Pair {
        std::int64_t t;
        Eigen::Isometry3d truth;
        Eigen::Isometry3d estimate;
    };
    std::vector<Pair> pairs;
    double travelled = 0.0;
    double sum_sq = 0.0;
    double sum_sq_heading = 0.0;
    const Eigen::Vector3d down_level = Eigen::Vector3d::UnitZ();
    for (auto it = first; it != truth.end(); ++it) {
        if (it != first) travelled += (it->world_from_vehicle_m.translation() - (it - 1)->world_from_vehicle_m.translation()).norm();
        const std::optional<Eigen::Isometry3d> est = estimate.world_from_vehicle_m(it->time_us);
        if (!est) {
            ++d.refused;
            continue;
        }
        ++d.compared;
        pairs.push_back({it->time_us, it->world_from_vehicle_m, *est});
        const double error = (est->translation() - it->world_from_vehicle_m.translation()).norm();
        const double heading_error =
            std::remainder(heading_rad(est->linear(), world_from_level) - heading_rad(it->world_from_vehicle_m.linear(), world_from_level),
                           2.0 * 3.14159265358979323846) * kDegPerRad;
        // Tilt: the level frame's down axis seen from each body.
        const Eigen::Vector3d down_est = est->linear().transpose() * world_from_level * down_level;
        const Eigen::Vector3d down_true = it->world_from_vehicle_m.linear().transpose() * world_from_level * down_level;
        const double tilt_error = std::acos(std::clamp(down_est.dot(down_true), -1.0, 1.0)) * kDegPerRad;
        d.distance_m = travelled;
        d.end_error_m = error;
        d.end_heading_error_deg = heading_error;
        d.max_error_m = std::max(d.max_error_m, error);
        d.max_heading_error_deg = std::max(d.max_heading_error_deg, std::abs(heading_error));
        d.max_tilt_error_deg = std::max(d.max_tilt_error_deg, tilt_error);
        sum_sq += error * error;
        sum_sq_heading += heading_error * heading_error;
    }
    double sum_sq_rt = 0.0;
    double sum_sq_rr = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < pairs.size() && window_us > 0; ++i) {
        while (j < pairs.size() && pairs[j].t < pairs[i].t + window_us) ++j;
        if (j >= pairs.size()) break;
        if (pairs[j].t != pairs[i].t + window_us) continue;  // only exact windows (a refused instant breaks one)
        const Eigen::Isometry3d true_motion = pairs[i].truth.inverse() * pairs[j].truth;
        const Eigen::Isometry3d est_motion = pairs[i].estimate.inverse() * pairs[j].estimate;
        const Eigen::Isometry3d e = true_motion.inverse() * est_motion;
        const double t_mm = e.translation().norm() * 1000.0;
        const double r_deg = Eigen::AngleAxisd(e.linear()).angle() * kDegPerRad;
        ++d.relative_pairs;
        sum_sq_rt += t_mm * t_mm;
        sum_sq_rr += r_deg * r_deg;
        d.relative_translation_max_mm = std::max(d.relative_translation_max_mm, t_mm);
        d.relative_rotation_max_deg = std::max(d.relative_rotation_max_deg, r_deg);
    }
    if (d.relative_pairs > 0) {
        d.relative_translation_rms_mm = std::sqrt(sum_sq_rt / static_cast<double>(d.relative_pairs));
        d.relative_rotation_rms_deg = std::sqrt(sum_sq_rr / static_cast<double>(d.relative_pairs));
    }
    if (d.compared > 0) {
        d.rms_error_m = std::sqrt(sum_sq / static_cast<double>(d.compared));
        d.rms_heading_error_deg = std::sqrt(sum_sq_heading / static_cast<double>(d.compared));
    }
    return d;
}

std::vector<TruthPose> read_truth_poses(const std::filesystem::path& sidecar) {
    recording::RecordingReader reader(sidecar);
    std::optional<Eigen::Isometry3d> camera_from_vehicle_mm;
    std::vector<TruthPose> out;
    while (auto record = reader.next()) {
        if (record->is(recording::RecordType::Metadata) && !camera_from_vehicle_mm) {
            camera_from_vehicle_mm = recording::decode_metadata(*record).calibration.T_vehicle_camera.inverse();
        } else if (record->is(recording::RecordType::GroundTruth)) {
            if (!camera_from_vehicle_mm) throw std::runtime_error("truth: " + sidecar.string() + ": ground truth before metadata");
            const recording::GroundTruthRecord g = recording::decode_ground_truth(*record);
            if (!g.truth.is_object() || !g.truth.contains("T_world_cam")) continue;
            const Eigen::Isometry3d world_from_cam =
                reconstruction::true_camera_pose(g.truth, sidecar.string() + ": ground truth of frame " + std::to_string(g.frame_index));
            TruthPose p;
            p.time_us = g.timestamp_us;
            p.world_from_vehicle_m = world_from_cam * *camera_from_vehicle_mm;
            p.world_from_vehicle_m.translation() /= 1000.0;
            out.push_back(p);
        }
    }
    if (out.empty()) throw std::runtime_error("truth: " + sidecar.string() + " holds no ground-truth poses");
    std::sort(out.begin(), out.end(), [](const TruthPose& a, const TruthPose& b) { return a.time_us < b.time_us; });
    return out;
}

}  // namespace slv::evaluation
