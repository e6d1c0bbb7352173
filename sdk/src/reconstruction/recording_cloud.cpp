#include "slv/reconstruction/recording_cloud.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "slv/extraction/sensor_extractor.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/reconstruction/world_points.hpp"
#include "slv/stripe/extractor.hpp"

namespace slv::reconstruction {
namespace {

// The sidecar's camera poses, read in step with the frames (both are in frame order).
class TruthPoses {
public:
    explicit TruthPoses(const std::filesystem::path& path) : reader_(path, recording::FileKind::GroundTruth) {}
    std::optional<Eigen::Isometry3d> camera_pose(std::uint32_t frame_index) {
        while (true) {
            if (pending_ && pending_->first >= frame_index) {
                if (pending_->first == frame_index) return pending_->second;
                return std::nullopt;  // this frame has no truth
            }
            auto record = reader_.next();
            if (!record) return std::nullopt;
            if (!record->is(recording::RecordType::GroundTruth)) continue;
            const auto truth = recording::decode_ground_truth(*record);
            pending_.emplace(truth.frame_index, true_camera_pose(truth.truth, record->source + ": ground truth of frame " +
                                                                                  std::to_string(truth.frame_index)));
        }
    }
    const recording::RecordingReader& reader() const { return reader_; }

private:
    recording::RecordingReader reader_;
    std::optional<std::pair<std::uint32_t, Eigen::Isometry3d>> pending_;
};

}  // namespace

Eigen::Isometry3d true_camera_pose(const nlohmann::json& truth, const std::string& where) {
    const std::string what_to_do = " (the sidecar is damaged or not slv-sim's: regenerate it)";
    if (!truth.is_object() || !truth.contains("T_world_cam")) {
        throw std::runtime_error(where + ": no T_world_cam" + what_to_do);
    }
    const nlohmann::json& rows = truth["T_world_cam"];
    Eigen::Matrix4d m;
    if (!rows.is_array() || rows.size() != 4) throw std::runtime_error(where + ": T_world_cam is not 4 rows" + what_to_do);
    for (std::size_t r = 0; r < 4; ++r) {
        if (!rows[r].is_array() || rows[r].size() != 4) {
            throw std::runtime_error(where + ": T_world_cam[" + std::to_string(r) + "] is not 4 numbers" + what_to_do);
        }
        for (std::size_t c = 0; c < 4; ++c) {
            const nlohmann::json& value = rows[r][c];
            if (!value.is_number() || !std::isfinite(value.get<double>())) {
                throw std::runtime_error(where + ": T_world_cam[" + std::to_string(r) + "][" + std::to_string(c) + "] is " + value.dump() +
                                         ", not a finite number" + what_to_do);
            }
            m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = value.get<double>();
        }
    }
    const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
    const bool rigid = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
                       std::abs(rotation.determinant() - 1.0) < 1e-6 &&
                       m.bottomRows<1>().isApprox(Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0), 0.0);
    if (!rigid) {
        throw std::runtime_error(
            where + ": T_world_cam is not a rigid transform (rotation orthonormal with determinant 1, last row 0 0 0 1)" + what_to_do);
    }
    Eigen::Isometry3d t;
    t.matrix() = m;
    return t;
}

std::uint64_t count_frames(const std::filesystem::path& path) {
    recording::RecordingReader reader(path);
    std::uint64_t frames = 0;
    while (auto record = reader.next()) {
        if (record->is(recording::RecordType::Frame)) ++frames;
        if (record->is(recording::RecordType::End)) {
            if (const auto& end = reader.end()) return end->frame_count;
        }
    }
    return frames;
}

CloudJobReport recording_to_cloud(const std::filesystem::path& path, const CloudJobSettings& settings,
                                  pointcloud::CloudWriter& writer, const CloudJobProgress& progress) {
    const auto start = std::chrono::steady_clock::now();
    recording::RecordingReader reader(path, recording::FileKind::Recording);
    std::unique_ptr<TruthPoses> truth;
    if (!settings.vehicle_pose) {
        const auto sidecar = std::filesystem::path(path).replace_extension(".slvgt");
        if (!std::filesystem::exists(sidecar)) {
            throw std::runtime_error("no poses for " + path.string() + ": its ground-truth sidecar " + sidecar.string() +
                                     " is missing; give the navigation instead (dead reckoning or fused)");
        }
        truth = std::make_unique<TruthPoses>(sidecar);
    }
    CloudJobReport report;
    report.model = triangulation::describe(settings.model);
    report.pose = settings.pose_description;
    std::unique_ptr<extraction::SensorExtractor> extractor;
    std::unique_ptr<triangulation::SensorTriangulator> triangulator;
    calibration::SensorCalibration calibration;
    std::vector<pointcloud::CloudPoint> points;
    std::vector<triangulation::ProfilePoint> scratch;
    while (auto record = reader.next()) {
        if (record->is(recording::RecordType::Metadata)) {
            const auto metadata = recording::decode_metadata(*record);
            calibration = settings.calibration ? *settings.calibration : metadata.calibration;
            try {
                extractor = std::make_unique<extraction::SensorExtractor>(calibration.geometry);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error("cannot extract the stripes of " + path.string() + ": " + e.what());
            }
            if (settings.camera_to_seabed_hint_mm > 0.0) extractor->set_altitude_hint(settings.camera_to_seabed_hint_mm);
            try {
                triangulator = std::make_unique<triangulation::SensorTriangulator>(calibration, settings.model);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(std::string("cannot triangulate with the calibration of ") + path.string() + ": " + e.what());
            }
            continue;
        }
        if (!record->is(recording::RecordType::Frame)) continue;
        if (!triangulator) throw std::runtime_error(path.string() + " has no metadata (calibration) before its first frame");
        const recording::FrameRecord frame = recording::decode_frame(*record);
        ++report.frames;
        const image::ImageView view{frame.pixels.data(), frame.width, frame.height, frame.width};
        const stripe::FrameResult& result = extractor->extract(view);
        ++report.frame_statuses[stripe::describe(result.status)];
        std::optional<Eigen::Isometry3d> T_world_camera;
        const std::int64_t pose_time = settings.pose_at_mid_exposure ? recording::mid_exposure_us(frame) : frame.exposure_start_us;
        if (truth) {
            T_world_camera = truth->camera_pose(frame.frame_index);
        } else if (const auto vehicle = settings.vehicle_pose(pose_time)) {
            T_world_camera = *vehicle * calibration.T_vehicle_camera;
        }
        if (!T_world_camera) {
            ++report.frames_without_pose;
        } else {
            points.clear();
            const std::size_t n = append_world_points(result, *triangulator, *T_world_camera,
                                                      FrameStamp{frame.exposure_start_us, frame.frame_index}, points, scratch);
            if (n > 0) ++report.frames_with_points;
            for (const auto& p : points) {
                ++report.points_per_laser[p.laser - 1];
                if (p.surface == pointcloud::SurfaceClass::Pipe) ++report.pipe_points;
            }
            report.points += n;
            writer.add(std::span<const pointcloud::CloudPoint>(points));
        }
        if (progress) progress(report.frames);
    }
    for (const auto& d : reader.damage()) report.damage.push_back(path.filename().string() + ": " + d.describe());
    if (truth) {
        for (const auto& d : truth->reader().damage()) report.damage.push_back("ground truth: " + d.describe());
    }
    report.recording_complete = reader.complete();
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace slv::reconstruction
