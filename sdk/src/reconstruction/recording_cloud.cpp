#include "slv/reconstruction/recording_cloud.hpp"

#include <chrono>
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
            pending_.emplace(truth.frame_index, true_camera_pose(truth.truth));
        }
    }
    const recording::RecordingReader& reader() const { return reader_; }

private:
    recording::RecordingReader reader_;
    std::optional<std::pair<std::uint32_t, Eigen::Isometry3d>> pending_;
};

}  // namespace

Eigen::Isometry3d true_camera_pose(const nlohmann::json& truth) {
    const auto& rows = truth.at("T_world_cam");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) t.matrix()(r, c) = rows.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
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
