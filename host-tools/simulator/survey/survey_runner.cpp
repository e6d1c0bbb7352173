#include "slv/sim/survey/survey_runner.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/io/json_input.hpp"
#include "slv/recording/recording_writer.hpp"
#include "slv/sim/navigation/dvl_a50.hpp"
#include "slv/sim/navigation/imu.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/sim/survey/path_follower.hpp"
#include "slv/sim/vehicle/vehicle_simulator.hpp"

namespace slv::sim {
namespace {

using nlohmann::json;

struct SurveyPath {
    std::vector<Eigen::Vector3d> points_m;  // world frame, metres
    double top_above_points_m = 0.0;        // the surface the camera keeps its distance from
};

// The pipeline's axis, or a straight pass over the scene's origin for the object scans.
// scene_from_json has checked the scene already; a pipeline given as listed primitives must still
// have an axis to follow.
SurveyPath survey_path(const json& scene) {
    const json& objects = scene.at("objects");
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const json& object = objects[i];
        if (object.at("type") == "pipeline") {
            const std::string where = "objects[" + std::to_string(i) + "]";
            SurveyPath path;
            for (const Eigen::Vector3d& v : scene::pipeline_axis_vertices(object, where)) path.points_m.push_back(v / 1000.0);
            if (!object.contains("radius_mm") || !object.at("radius_mm").is_number() ||
                !(object.at("radius_mm").get<double>() > 0.0 && object.at("radius_mm").get<double>() <= 1e8)) {
                throw std::runtime_error("scene: field '" + where +
                                         ".radius_mm' must be a positive number: the survey "
                                         "keeps its distance from the pipe's top (docs/scene-format.md)");
            }
            path.top_above_points_m = object.at("radius_mm").get<double>() / 1000.0;
            return path;
        }
    }
    return SurveyPath{{{-0.3, 0.0, 0.0}, {0.3, 0.0, 0.0}}, 0.0};
}

render::RenderParameters render_parameters(const calibration::SensorCalibration& c) {
    render::RenderParameters p;
    p.image.exposure_s = c.exposure_s;
    for (std::size_t i = 0; i < 2; ++i) {
        p.lasers[i].power_W = c.lasers[i].power_w;
        p.lasers[i].sheet_half_width_1e2_mm = c.lasers[i].sheet_half_width_1e2_mm;
        p.lasers[i].wavelength_nm = c.lasers[i].wavelength_nm;
    }
    return p;
}

json matrix_json(const Eigen::Isometry3d& t) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) {
        rows.push_back({t.matrix()(r, 0), t.matrix()(r, 1), t.matrix()(r, 2), t.matrix()(r, 3)});
    }
    return rows;
}

// The frame's ground truth: the camera pose, the pipe's pose relative to the vehicle in eq. 6's
// terms, and every stripe-centre point (columns as in the reference frames' CSV).
json frame_truth(const render::RenderedFrame& frame, const scene::Scene& scene, const Eigen::Isometry3d& T_world_cam,
                 const VehicleState& vehicle, const PathFollower& follower, double height_m) {
    PathProgress progress;
    static_cast<void>(follower.command(vehicle, &progress));
    const Eigen::Vector3d tangent = follower.tangent_at(progress.along_m);
    const double pipe_heading = std::atan2(tangent.x(), tangent.y());
    const Eigen::Vector3d on_path = follower.point_at(progress.along_m);
    json points = {{"laser", json::array()}, {"piece", json::array()}, {"u", json::array()}, {"v", json::array()},
                   {"surface", json::array()}, {"object_type", json::array()},
                   {"x_cam", json::array()}, {"y_cam", json::array()}, {"z_cam", json::array()},
                   {"x_world", json::array()}, {"y_world", json::array()}, {"z_world", json::array()}};
    for (const auto& g : frame.ground_truth) {
        const auto& label = scene.primitives.at(static_cast<std::size_t>(g.primitive))->label;
        points["laser"].push_back(g.laser);
        points["piece"].push_back(g.piece);
        points["u"].push_back(g.u);
        points["v"].push_back(g.v);
        points["surface"].push_back(label.surface);
        points["object_type"].push_back(label.object_type);
        points["x_cam"].push_back(g.p_cam.x());
        points["y_cam"].push_back(g.p_cam.y());
        points["z_cam"].push_back(g.p_cam.z());
        points["x_world"].push_back(g.p_world.x());
        points["y_world"].push_back(g.p_world.y());
        points["z_world"].push_back(g.p_world.z());
    }
    return {{"T_world_cam", matrix_json(T_world_cam)},
            {"vehicle",
             {{"position_world_m", {vehicle.position_world.x(), vehicle.position_world.y(), vehicle.position_world.z()}},
              {"heading_deg", vehicle.heading_rad * 180.0 / M_PI},
              {"body_velocity_mps", {vehicle.body_velocity.x(), vehicle.body_velocity.y(), vehicle.body_velocity.z()}}}},
            // Eq. 6: lateral (positive: the pipe lies to port), vertical (positive: the vehicle is
            // above its reference height) and heading deviation (pipe heading - vehicle heading).
            {"pipe_relative",
             {{"along_mm", progress.along_m * 1000.0},
              {"lateral_mm", progress.cross_track_m * 1000.0},
              {"vertical_mm", (vehicle.position_world.z() - on_path.z() - height_m) * 1000.0},
              {"heading_deg", wrapAngle(pipe_heading - vehicle.heading_rad) * 180.0 / M_PI}}},
            {"saturated_pixels", frame.saturated_pixels},
            {"points", points}};
}

// The scene: a file (a scene object, or a document holding one under "scene") or a preset.
json load_scene_json(const SurveySettings& settings) {
    if (settings.scene_file.empty()) {
        return scene::preset_scene_json(settings.preset);
    }
    return read_scene_file(settings.scene_file);
}

}  // namespace

json read_scene_file(const std::filesystem::path& path) {
    json document;
    try {
        document = io::read_json_file(path);
    } catch (const io::JsonInputError& e) {
        throw std::runtime_error(std::string("survey: scene file ") + e.what());
    }
    json scene = document.is_object() && document.contains("scene") ? document.at("scene") : document;
    if (!scene.is_object() || !scene.contains("objects")) {
        throw std::runtime_error("survey: " + path.string() + " holds no scene (no \"objects\")");
    }
    if (!scene.contains("name")) {
        scene["name"] = path.stem().string();
    }
    return scene;
}

SurveySummary run_survey(const SurveySettings& settings, const calibration::SensorCalibration& calibration,
                         const std::filesystem::path& output, const SurveyProgress& progress) {
    if (!(settings.frame_rate_hz > 0.0 && settings.frame_rate_hz <= 200.0)) {
        throw std::invalid_argument("survey: frame_rate_hz must be in (0, 200]");
    }
    if (!(settings.speed_mps > 0.0 && settings.speed_mps <= 2.0)) {
        throw std::invalid_argument("survey: speed_mps must be in (0, 2] m/s");
    }
    const json scene_json = load_scene_json(settings);
    const scene::Scene scene = scene::scene_from_json(scene_json);
    SurveyPath path = survey_path(scene_json);
    // Run-in: start a little before the first point, along the first leg.
    const Eigen::Vector3d first_leg = (path.points_m[1] - path.points_m[0]).normalized();
    path.points_m.insert(path.points_m.begin(), path.points_m.front() - settings.run_in_m * first_leg);

    // The vehicle's reference point flies so that the camera is the working distance above the top.
    const double camera_below_vehicle_m = calibration.T_vehicle_camera.translation().z() / 1000.0;  // FRD z down
    PathFollowerSettings follow;
    follow.speed_mps = settings.speed_mps;
    follow.height_m = path.top_above_points_m + settings.working_distance_m + camera_below_vehicle_m;
    const PathFollower follower(path.points_m, follow);

    VehicleSimulatorConfig vehicle_config;
    vehicle_config.start_position_world = path.points_m.front() + Eigen::Vector3d(0.0, 0.0, follow.height_m);
    vehicle_config.start_heading_rad = std::atan2(first_leg.x(), first_leg.y());
    vehicle_config.current.mean_world = Eigen::Vector3d(scene.water.current_mm_s[0], scene.water.current_mm_s[1],
                                                        scene.water.current_mm_s[2]) / 1000.0;
    VehicleSimulator vehicle(vehicle_config);
    DvlA50 dvl(DvlA50Params{}, settings.seed ^ 0xD71ULL);
    // The vehicle's own IMU (not the DVL's internal one): its own seed, uncalibrated turn-on bias.
    ImuModel imu(ImuParams{}, settings.seed * 0x9E3779B97F4A7C15ULL + 0x1A0ULL);

    render::FrameRenderer renderer(calibration.geometry, render_parameters(calibration));
    render::RenderedFrame frame;

    recording::RecordingWriter recording(std::filesystem::path(output).replace_extension(".slvrec"));
    recording::RecordingWriter truth(std::filesystem::path(output).replace_extension(".slvgt"), recording::FileKind::GroundTruth);
    recording::RecordingMetadata metadata;
    metadata.calibration = calibration;
    metadata.creator = "slv-sim";
    metadata.clock_source = recording::kClockSimulated;
    metadata.scene = {{"preset", settings.scene_file.empty() ? settings.preset : std::string()},
                      {"scene_file", settings.scene_file.string()}, {"scene", scene_json}, {"seed", settings.seed},
                      {"frame_rate_hz", settings.frame_rate_hz}, {"speed_mps", settings.speed_mps},
                      {"working_distance_m", settings.working_distance_m},
                      {"frames_rendered", settings.render_frames}, {"imu_rate_hz", imu.params().rate_hz}};
    recording.write_metadata(vehicle.nowUs(), metadata);
    truth.write_metadata(vehicle.nowUs(), metadata);

    const auto frame_period_us = static_cast<SimTimeUs>(std::llround(1e6 / settings.frame_rate_hz));
    const auto exposure_us = static_cast<std::uint32_t>(std::llround(calibration.exposure_s * 1e6));
    const double planned_s = follower.length_m() / settings.speed_mps + 2.0;
    const int planned_frames = settings.max_frames > 0 ? settings.max_frames
                                                       : static_cast<int>(planned_s * settings.frame_rate_hz);
    SurveySummary summary;
    const SimTimeUs start_us = vehicle.nowUs();
    SimTimeUs next_frame_us = start_us;
    const Eigen::Vector3d start_position = vehicle.state().position_world;
    SimTimeUs next_imu_us = start_us + imu.periodUs();
    PathProgress where;
    while (summary.frames < planned_frames) {
        vehicle.setCommand(follower.command(vehicle.state(), &where));
        vehicle.step();
        dvl.update(vehicle.state());
        // The IMU on its 200 Hz grid (the vehicle steps at 1 kHz, so every grid instant is a step).
        while (settings.record_imu && next_imu_us <= vehicle.nowUs()) {
            const ImuSample sample = imu.sample(vehicle.state());
            recording::ImuSampleRecord record;
            record.time_us = sample.time_us;
            for (int i = 0; i < 3; ++i) {
                record.specific_force_mps2[static_cast<std::size_t>(i)] = sample.specific_force(i);
                record.angular_rate_rps[static_cast<std::size_t>(i)] = sample.angular_rate(i);
            }
            recording.write_imu_sample(record);
            ++summary.imu_samples;
            next_imu_us += imu.periodUs();
        }
        for (const DvlOutputLine& line : dvl.takeTransmittedLines()) {
            recording.write_dvl_line(line.receive_time_us, line.json_line + "\n");
            ++summary.dvl_lines;
        }
        if (vehicle.nowUs() < next_frame_us) {
            continue;
        }
        // The pose at the middle of the exposure (the vehicle moves < 0.2 mm during 1 ms).
        const Eigen::Isometry3d T_world_body_mm = [&] {
            Eigen::Isometry3d t = vehicle.state().worldFromBodyPose();
            t.translation() *= 1000.0;
            return t;
        }();
        const Eigen::Isometry3d T_world_cam = T_world_body_mm * calibration.T_vehicle_camera;
        const auto index = static_cast<std::uint32_t>(summary.frames);
        if (settings.render_frames) {
            renderer.render(scene, T_world_cam, settings.seed * 1000003ULL + index, frame);
            recording.write_frame(next_frame_us, exposure_us, index, static_cast<std::uint16_t>(frame.image.width),
                                  static_cast<std::uint16_t>(frame.image.height), frame.image.pixels);
        }
        truth.write_ground_truth(next_frame_us, index,
                                 frame_truth(frame, scene, T_world_cam, vehicle.state(), follower, follow.height_m));
        summary.ground_truth_points += static_cast<int>(frame.ground_truth.size());
        ++summary.frames;
        next_frame_us += frame_period_us;
        if (progress) {
            progress(summary.frames, planned_frames);
        }
        if (where.finished && settings.max_frames == 0) {
            break;
        }
    }
    summary.duration_s = static_cast<double>(vehicle.nowUs() - start_us) * 1e-6;
    summary.distance_m = (vehicle.state().position_world - start_position).norm();
    recording.finish(vehicle.nowUs());
    truth.finish(vehicle.nowUs());
    return summary;
}

}  // namespace slv::sim
