#pragma once
// A complete simulated survey: the vehicle follows the pipeline (or flies over the object) at the
// working distance, the sensor renders frames at the camera rate, the DVL reports as the device
// does, the IMU samples at 200 Hz, and everything goes into a recording (*.slvrec) with its ground
// truth beside it (*.slvgt).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"

namespace slv::sim {

struct SurveySettings {
    std::string preset = "straight-pipe";  // a scene preset (scene::preset_names())
    std::filesystem::path scene_file;      // a scene JSON file instead (docs/scene-format.md)
    double frame_rate_hz = 20.0;           // camera frames (the paper's point clouds come at about 20 Hz)
    double speed_mps = 0.15;               // along the pipe
    double working_distance_m = 0.45;      // camera to the pipe's top (or to the object)
    double run_in_m = 0.2;                 // start this far before the path's first point
    std::uint64_t seed = 1;
    int max_frames = 0;                    // 0: until the end of the path
    // false: no Frame records and no stripe points in the truth (each frame time still gets its
    // GroundTruth record with the poses): the vehicle, DVL and IMU only, for navigation studies
    // (a whole long survey in seconds instead of minutes).
    bool render_frames = true;
    bool record_imu = true;                // ImuSample records at the IMU rate (200 Hz)
};

struct SurveySummary {
    int frames = 0;
    int dvl_lines = 0;
    int imu_samples = 0;
    int ground_truth_points = 0;
    double duration_s = 0.0;
    double distance_m = 0.0;
};

// Called after every frame with (frames done, frames planned).
using SurveyProgress = std::function<void(int, int)>;

// A scene file (a scene object, or a document holding one under "scene"; docs/scene-format.md) as
// the survey reads it, named after the file when it has no name. Throws std::runtime_error naming
// the file when it is no JSON, nests too deep or holds no scene; scene_from_json checks the values.
[[nodiscard]] nlohmann::json read_scene_file(const std::filesystem::path& path);

// Writes <output>.slvrec and <output>.slvgt (output without extension). Throws on a bad preset,
// settings or an unwritable file.
SurveySummary run_survey(const SurveySettings& settings, const calibration::SensorCalibration& calibration,
                         const std::filesystem::path& output, const SurveyProgress& progress = {});

}  // namespace slv::sim
