// slv-cloud: a recording to a world point cloud (binary PLY and/or PCD), with a progress bar and
// a report. Every stripe centre of every frame: extraction, triangulation (exact table by
// default), camera -> vehicle -> world with the vehicle's pose at the frame's exposure.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/navigation/pose/pose_estimation.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/reconstruction/recording_cloud.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"
#include "slv/tools/progress_bar.hpp"

namespace fs = std::filesystem;
using namespace slv;

namespace {

triangulation::SheetModelKind model_from_name(const std::string& name) {
    if (name == "table") return triangulation::SheetModelKind::Table;
    if (name == "exact") return triangulation::SheetModelKind::Exact;
    if (name == "planar") return triangulation::SheetModelKind::Planar;
    throw std::invalid_argument("--model must be table, exact or planar (got '" + name + "')");
}

nlohmann::json report_json(const reconstruction::CloudJobReport& r, const fs::path& recording, const std::vector<std::string>& outputs) {
    return {{"recording", recording.string()},
            {"outputs", outputs},
            {"model", r.model},
            {"pose", r.pose},
            {"frames", r.frames},
            {"frames_with_points", r.frames_with_points},
            {"frames_without_pose", r.frames_without_pose},
            {"points", r.points},
            {"points_laser1", r.points_per_laser[0]},
            {"points_laser2", r.points_per_laser[1]},
            {"pipe_points", r.pipe_points},
            {"frame_statuses", r.frame_statuses},
            {"damage", r.damage},
            {"recording_complete", r.recording_complete},
            {"seconds", r.seconds}};
}

// Ties a pose estimate to the true vehicle pose (metres) of the first frame it covers, from the
// ground-truth sidecar. Returns that frame's time, or empty if it covers none.
std::optional<std::int64_t> anchor_to_first_true_pose(navigation::PoseTrack& track, const fs::path& sidecar,
                                                      const Eigen::Isometry3d& T_vehicle_camera_mm) {
    recording::RecordingReader reader(sidecar);
    while (auto record = reader.next()) {
        if (!record->is(recording::RecordType::GroundTruth)) continue;
        const auto truth = recording::decode_ground_truth(*record);
        Eigen::Isometry3d world_from_vehicle = reconstruction::true_camera_pose(truth.truth, sidecar.string() + ": ground truth of frame " +
                                                                                                 std::to_string(truth.frame_index)) *
                                               T_vehicle_camera_mm.inverse();
        world_from_vehicle.translation() *= 1e-3;
        if (track.anchor(truth.timestamp_us, world_from_vehicle, navigation::enu_from_ned())) return truth.timestamp_us;
    }
    return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"slv-cloud: turns a recording (.slvrec) into a world point cloud (binary PLY / PCD)"};
    std::string recording;
    std::vector<std::string> outputs;
    std::string model = "table";
    std::string calibration_path;
    std::string report_path;
    std::uint64_t checkpoint_every = 200000;
    bool quiet = false;
    std::string pose = "auto";
    bool no_anchor = false;
    app.add_option("recording", recording, "the recording (.slvrec); its .slvgt beside it gives the poses")
        ->required()
        ->check(tools::input_file());
    app.add_option("-o,--output", outputs, "cloud file(s): .ply and/or .pcd (repeat -o for both)")->required()->check(tools::output_file());
    app.add_option("-m,--model", model, "sheet model: table (exact, tabulated), exact (solved per point), planar (the paper's)")
        ->check(CLI::IsMember({"table", "exact", "planar"}));
    app.add_option("-c,--calibration", calibration_path, "calibration file overriding the recording's")->check(tools::input_file());
    app.add_option("--report", report_path, "write the report as JSON to this file")->check(tools::output_file());
    app.add_option("--checkpoint-every", checkpoint_every, "points between checkpoints (a killed run keeps every checkpointed point)")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
    app.add_option("-p,--pose", pose,
                   "vehicle poses: truth (the .slvgt sidecar), dr (the DVL's dead reckoning, interpolated), fused (DVL + IMU); "
                   "auto: truth when the sidecar is there, else fused")
        ->check(CLI::IsMember({"truth", "dr", "fused", "auto"}));
    app.add_flag("--no-anchor", no_anchor,
                 "dr/fused: keep the DVL's own local frame instead of tying it to the first frame's true pose");
    app.add_flag("-q,--quiet", quiet, "no progress bar");
    CLI11_PARSE(app, argc, argv);
    try {
        {
            const recording::RecordingReader check(recording);
            if (check.has_file_header() && check.kind() == recording::FileKind::GroundTruth) {
                throw std::runtime_error(recording + " is a ground-truth sidecar, not a recording: give the .slvrec beside it");
            }
        }
        reconstruction::CloudJobSettings settings;
        settings.model = model_from_name(model);
        if (!calibration_path.empty()) settings.calibration = calibration::read_calibration(calibration_path);
        const fs::path sidecar = fs::path(recording).replace_extension(".slvgt");
        if (pose == "auto") pose = fs::exists(sidecar) ? "truth" : "fused";
        std::unique_ptr<navigation::PoseTrack> track;
        if (pose == "dr" || pose == "fused") {
            navigation::PoseEstimationReport nav_report;
            track = navigation::pose_from_recording(
                recording, pose == "dr" ? navigation::PoseEstimator::DeadReckoning : navigation::PoseEstimator::Fused, {}, &nav_report);
            settings.pose_description = track->describe();
            if (!no_anchor && fs::exists(sidecar)) {
                // A simulated survey: place the estimate in the scene's frame with the start pose
                // only, as a real survey ties its dead reckoning to a known start.
                calibration::SensorCalibration c = settings.calibration ? *settings.calibration : calibration::default_calibration();
                if (!settings.calibration) {
                    recording::RecordingReader r(recording);
                    while (auto record = r.next())
                        if (record->is(recording::RecordType::Metadata)) { c = recording::decode_metadata(*record).calibration; break; }
                }
                if (!anchor_to_first_true_pose(*track, sidecar, c.T_vehicle_camera)) {
                    throw std::runtime_error("cannot tie the " + pose + " poses to a true pose: they cover no frame of the recording");
                }
                settings.pose_description += "; tied to the true pose of the first frame it covers";
            }
            const navigation::PoseTrack* source = track.get();
            settings.vehicle_pose = [source](std::int64_t t) { return source->world_from_vehicle(t); };
        } else if (pose != "truth") {
            throw std::invalid_argument("--pose must be truth, dr, fused or auto (got '" + pose + "')");
        }
        pointcloud::CloudWriterOptions options;
        options.checkpoint_every_points = checkpoint_every;
        options.comments = {"slv-cloud from " + fs::path(recording).filename().string(), "world frame of the recording, metres"};
        pointcloud::MultiCloudWriter writer;
        for (const auto& out : outputs) writer.attach(pointcloud::open_cloud_writer(out, options));
        const std::uint64_t total = reconstruction::count_frames(recording);
        std::unique_ptr<tools::ProgressBar> bar;
        if (!quiet) bar = std::make_unique<tools::ProgressBar>("frames", total);
        const auto report = reconstruction::recording_to_cloud(recording, settings, writer, [&](std::uint64_t done) {
            if (bar) bar->update(done);
        });
        if (bar) bar->finish();
        writer.close();
        std::printf("%s: %llu frames -> %llu points (laser 1: %llu, laser 2: %llu; on the pipe: %llu) in %.1f s\n",
                    recording.c_str(), static_cast<unsigned long long>(report.frames),
                    static_cast<unsigned long long>(report.points), static_cast<unsigned long long>(report.points_per_laser[0]),
                    static_cast<unsigned long long>(report.points_per_laser[1]), static_cast<unsigned long long>(report.pipe_points),
                    report.seconds);
        std::printf("  model: %s; poses: %s\n", report.model.c_str(), report.pose.c_str());
        for (const auto& [status, count] : report.frame_statuses) {
            std::printf("  %6llu  %s\n", static_cast<unsigned long long>(count), status.c_str());
        }
        if (report.frames_without_pose > 0) {
            std::printf("  %llu frames had no pose and gave no points\n", static_cast<unsigned long long>(report.frames_without_pose));
        }
        for (const auto& d : report.damage) std::printf("  damage: %s\n", d.c_str());
        if (!report.recording_complete) std::printf("  the recording is incomplete (cut short or damaged): the cloud holds what it had\n");
        for (const auto& out : outputs) std::printf("  wrote %s\n", out.c_str());
        if (!report_path.empty()) tools::write_text_file(report_path, report_json(report, recording, outputs).dump(2) + "\n");
        // Nothing to show is a failure, not an empty result: most often a file of the wrong kind.
        if (report.frames == 0) {
            throw std::runtime_error(recording +
                                     ": no frame could be read: check it is a recording (.slvrec) from slv-sim or the "
                                     "sensor, not a calibration or a .slvgt sidecar");
        }
        if (report.points == 0) {
            throw std::runtime_error(recording + ": " + std::to_string(report.frames) +
                                     " frames gave no point, the cloud is empty: check the frame statuses above, the calibration "
                                     "and that the poses (--pose) cover the frames");
        }
        return tools::finish_output(0, "slv-cloud");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slv-cloud: %s\n", e.what());
        return 1;
    }
}
