// slv-sim: renders a simulated survey (a scene preset, the vehicle following the pipe, the sensor
// and the DVL) to a recording (<out>.slvrec) with its ground truth (<out>.slvgt).
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/sim/survey/survey_runner.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"
#include "slv/tools/progress_bar.hpp"

int main(int argc, char** argv) {
    CLI::App app{"Renders a simulated pipeline survey to a recording (docs/recording.md)."};
    slv::sim::SurveySettings settings;
    std::string output = "survey";
    std::string calibration_path;
    bool list = false;
    std::string scene_file;
    app.add_option("-p,--preset", settings.preset, "scene preset (--list shows them)")
        ->check(CLI::IsMember(slv::sim::scene::preset_names()));
    app.add_option("-s,--scene", scene_file, "scene JSON file instead of a preset (docs/scene-format.md)")->check(slv::tools::input_file());
    app.add_option("-o,--output", output, "output path without extension: writes .slvrec and .slvgt")->check(slv::tools::output_stem());
    app.add_option("-c,--calibration", calibration_path, "sensor calibration file (default: the built-in one)")
        ->check(slv::tools::input_file());
    app.add_option("--seed", settings.seed, "random seed: the same seed gives the same recording, bit for bit");
    app.add_option("--frame-rate", settings.frame_rate_hz, "camera frames per second")->check(slv::tools::finite_in(0.1, 200.0));
    app.add_option("--speed", settings.speed_mps, "survey speed along the pipe, m/s")->check(slv::tools::finite_in(0.01, 2.0));
    app.add_option("--working-distance", settings.working_distance_m, "camera to the pipe's top, m")
        ->check(slv::tools::finite_in(0.1, 3.0));
    app.add_option("--max-frames", settings.max_frames, "stop after this many frames (0: the whole path)")
        ->check(CLI::NonNegativeNumber);
    bool no_render = false;
    app.add_flag("--no-render", no_render,
                 "simulate the vehicle, DVL and IMU only: no frames, truth poses at the frame times (seconds, not minutes)");
    app.add_flag("--list", list, "list the scene presets and exit");
    CLI11_PARSE(app, argc, argv);
    if (list) {
        for (const auto& name : slv::sim::scene::preset_names()) {
            std::printf("%s\n", name.c_str());
        }
        return 0;
    }
    settings.scene_file = scene_file;
    settings.render_frames = !no_render;
    const std::string what = scene_file.empty() ? settings.preset : scene_file;
    try {
        const auto calibration =
            calibration_path.empty() ? slv::calibration::default_calibration() : slv::calibration::read_calibration(calibration_path);
        slv::tools::ProgressBar bar("rendering " + what, 1);
        const slv::sim::SurveySummary summary = slv::sim::run_survey(settings, calibration, output, [&](int done, int planned) {
            static int last_planned = 0;
            if (planned != last_planned) {
                bar = slv::tools::ProgressBar("rendering " + what, static_cast<std::uint64_t>(planned));
                last_planned = planned;
            }
            bar.update(static_cast<std::uint64_t>(done));
        });
        bar.finish();
        if (summary.frames == 0) {
            throw std::runtime_error(output +
                                     ".slvrec holds no frame: the path gave none (check --max-frames, the scene's path and "
                                     "--speed / --frame-rate)");
        }
        std::printf("%s.slvrec: %d frames%s, %d DVL lines, %d IMU samples, %.1f s simulated, %.2f m travelled\n",
                    output.c_str(), summary.frames, no_render ? " (not rendered)" : "", summary.dvl_lines,
                    summary.imu_samples, summary.duration_s, summary.distance_m);
        std::printf("%s.slvgt: %d ground-truth stripe points\n", output.c_str(), summary.ground_truth_points);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return slv::tools::finish_output(0, "slv-sim");
}
