// Example: a recording to a world point cloud with the SDK, step by step (docs/sdk.md).
//
//   slv_example_recording_to_cloud RECORDING.slvrec CLOUD.ply   (or CLOUD.pcd)
//
// Prints one line per frame (the extraction's status, the pipe's features in the image, the
// points it gave), then a summary, and writes every stripe centre as a point of the cloud.
//
// Where the vehicle was: the SDK's fusion of the recording's own DVL lines and IMU samples
// (navigation::pose_from_recording, PoseEstimator::Fused), which is what a real survey has. A
// simulated recording's ground-truth sidecar (.slvgt) is not used. The cloud is therefore in the
// DVL's local frame (level, z down, x = the heading at the DVL's last reset, origin where it was
// reset), in metres. Frames outside the fused track (before the DVL's first dead-reckoning report,
// which starts it; after its last IMU sample; across a gap) have no pose and give no points: the
// SDK never guesses a pose.
//
// Today the SDK reads recordings; live sources (USB, serial, TCP) are later work (issue 11).
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <vector>

#include "slv/extraction/sensor_extractor.hpp"
#include "slv/navigation/pose/pose_estimation.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/reconstruction/world_points.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/triangulation/sensor_triangulator.hpp"

using namespace slv;

namespace {

// Image points are Q23.8 pixels (1/256 px) in the extraction's result.
double px(std::int32_t q8) { return q8 / 256.0; }

void print_features(const stripe::FrameResult& r) {
    std::printf("%s", stripe::describe(r.status));
    if (r.status != stripe::FrameStatus::FeaturesFound) return;
    // Eq. 8's centroid of the pipe's four boundary points, and the points (eq. 5): where the
    // pipe's edges cross laser stripe 1 (p1l, p1r) and stripe 2 (p2l, p2r).
    const auto& b = r.boundary;
    std::printf("; centroid (%.2f, %.2f) px; p1l (%.2f, %.2f) p1r (%.2f, %.2f) p2l (%.2f, %.2f) p2r (%.2f, %.2f)", px(r.centroid.u_q8),
                px(r.centroid.v_q8), px(b.p1l.u_q8), px(b.p1l.v_q8), px(b.p1r.u_q8), px(b.p1r.v_q8), px(b.p2l.u_q8), px(b.p2l.v_q8),
                px(b.p2r.u_q8), px(b.p2r.v_q8));
}

int run(const char* recording_path, const char* cloud_path) {
    // 1. The vehicle's poses over the whole recording (reads its DVL and IMU records once).
    const std::unique_ptr<navigation::PoseTrack> poses = navigation::pose_from_recording(recording_path, navigation::PoseEstimator::Fused);
    std::printf("poses: %s\n", poses->describe().c_str());

    // 2. The cloud: created now, written in checkpoints, valid at every instant.
    pointcloud::CloudWriterOptions options;
    options.comments = {"slv_example_recording_to_cloud", "DVL local frame (fused poses), metres"};
    const std::unique_ptr<pointcloud::CloudFileWriter> cloud = pointcloud::open_cloud_writer(cloud_path, options);

    // 3. The recording, record by record. The metadata record (first) holds the calibration that
    //    sets up the extraction and the triangulation; frames follow, among DVL and IMU records.
    recording::RecordingReader reader(recording_path, recording::FileKind::Recording);
    calibration::SensorCalibration calibration;
    std::unique_ptr<extraction::SensorExtractor> extractor;
    std::unique_ptr<triangulation::SensorTriangulator> triangulator;
    std::vector<pointcloud::CloudPoint> points;        // one frame's, reused
    std::vector<triangulation::ProfilePoint> scratch;  // reused by append_world_points
    unsigned long frames = 0, with_features = 0, without_pose = 0;
    while (const std::optional<recording::Record> record = reader.next()) {
        if (record->is(recording::RecordType::Metadata)) {
            calibration = recording::decode_metadata(*record).calibration;
            extractor = std::make_unique<extraction::SensorExtractor>(calibration);
            // The exact refracted-sheet model, tabulated (built once here: the slow step).
            triangulator = std::make_unique<triangulation::SensorTriangulator>(calibration, triangulation::SheetModelKind::Table);
            continue;
        }
        if (!record->is(recording::RecordType::Frame)) continue;  // DVL, IMU, types this build does not know
        if (!extractor) {
            std::fprintf(stderr, "%s: a frame before the metadata record: not a recording this SDK reads\n", recording_path);
            return 1;
        }
        const recording::FrameRecord frame = recording::decode_frame(*record);
        ++frames;

        // The extraction the sensor itself runs (shared/ core); the result lives until the next call.
        const image::ImageView view{frame.pixels.data(), frame.width, frame.height, frame.width};
        const stripe::FrameResult& result = extractor->extract(view);
        if (result.status == stripe::FrameStatus::FeaturesFound) ++with_features;
        std::printf("frame %u t=%lld us: ", frame.frame_index, static_cast<long long>(frame.exposure_start_us));
        print_features(result);

        // The vehicle moves during the exposure: its pose at the exposure's middle, in mm.
        // Camera -> world = world <- vehicle (the poses) * vehicle <- camera (the calibration).
        const std::optional<Eigen::Isometry3d> world_from_vehicle = poses->world_from_vehicle(recording::mid_exposure_us(frame));
        if (!world_from_vehicle) {
            ++without_pose;
            std::printf("; no pose: no points\n");
            continue;
        }
        points.clear();
        const std::size_t n = reconstruction::append_world_points(result, *triangulator, *world_from_vehicle * calibration.T_vehicle_camera,
                                                                  {frame.exposure_start_us, frame.frame_index}, points, scratch);
        cloud->add(points);
        std::printf("; %zu points\n", n);
    }
    cloud->close();

    std::printf("frames: %lu, with the pipe's features: %lu, without a pose: %lu\n", frames, with_features, without_pose);
    std::printf("points: %llu\n", static_cast<unsigned long long>(cloud->points_checkpointed()));
    // Damage (a cut, a bad CRC) is skipped and reported; the rest of the file is used.
    for (const auto& d : reader.damage()) std::printf("damage: %s\n", d.describe().c_str());
    if (!reader.complete()) std::printf("the recording is incomplete: the cloud holds what it had\n");
    std::printf("wrote %s\n", cloud_path);
    return frames > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s RECORDING.slvrec CLOUD.ply|CLOUD.pcd\n", argv[0]);
        return 2;
    }
    // The SDK reports bad input (a missing file, a damaged calibration, no navigation in the
    // recording) with exceptions whose message names the file and what to do.
    try {
        return run(argv[1], argv[2]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
