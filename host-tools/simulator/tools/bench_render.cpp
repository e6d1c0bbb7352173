// Frames per second of the renderer on one core: the reference cases re-rendered at full
// resolution (1280 x 1024), complete (fan trace, ground truth, laser splat, ambient, noise), and
// the parts alone.
#include <string>

#include <benchmark/benchmark.h>

#include "reference_frame.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace {

using namespace slv::sim;

const char* const kCases[] = {"a_flat_seabed_450", "pb_straight_pipe_parallel", "d_plate_700"};

struct Case {
    slv::test::ReferenceFrame frame;
    scene::Scene scene;
    Eigen::Isometry3d pose;
    render::RenderParameters parameters;
};

const Case& load_case(std::size_t index) {
    static Case cases[3];
    static bool loaded[3] = {false, false, false};
    if (!loaded[index]) {
        Case& c = cases[index];
        c.frame = slv::test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + kCases[index]);
        c.scene = scene::scene_from_json(c.frame.document.at("scene"));
        for (int r = 0; r < 4; ++r)
            for (int k = 0; k < 4; ++k)
                c.pose.matrix()(r, k) = c.frame.T_world_cam[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
        c.parameters = render::parameters_from_reference_json(c.frame.document);
        loaded[index] = true;
    }
    return cases[index];
}

void BM_RenderFrame(benchmark::State& state) {
    const Case& c = load_case(static_cast<std::size_t>(state.range(0)));
    std::uint64_t seed = 1;
    render::FrameRenderer renderer(c.frame.geometry, c.parameters);
    render::RenderedFrame frame;
    for (auto _ : state) {
        renderer.render(c.scene, c.pose, seed++, frame);
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    state.SetLabel(kCases[state.range(0)]);
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderLaserOnly(benchmark::State& state) {
    const Case& c = load_case(static_cast<std::size_t>(state.range(0)));
    render::RenderParameters p = c.parameters;
    p.image.ambient = false;
    p.image.noise = false;
    render::FrameRenderer renderer(c.frame.geometry, p);
    render::RenderedFrame frame;
    for (auto _ : state) {
        renderer.render(c.scene, c.pose, 1, frame);
        benchmark::DoNotOptimize(frame.clean.pixels.data());
    }
    state.SetLabel(kCases[state.range(0)]);
}

void BM_FanAndGroundTruth(benchmark::State& state) {
    const Case& c = load_case(static_cast<std::size_t>(state.range(0)));
    const render::LaserSetup setup{c.frame.geometry, c.scene, c.pose};
    for (auto _ : state) {
        std::size_t points = 0;
        for (int l = 0; l < 2; ++l) {
            const auto samples = render::sample_fan(setup, l, c.parameters.fan);
            const auto pieces = render::assign_pieces(samples, c.parameters.fan);
            points += render::ground_truth(setup, l, samples, pieces, c.parameters.fan).size();
        }
        benchmark::DoNotOptimize(points);
    }
    state.SetLabel(kCases[state.range(0)]);
}

// A frame of a simulated survey as slv-sim renders it: the straight-pipe preset, the default
// calibration and render parameters, the camera 450 mm above the pipe's top looking down.
void BM_RenderSurveyFrame(benchmark::State& state) {
    const auto calibration = slv::calibration::default_calibration();
    const scene::Scene scene = scene::preset_scene("straight-pipe");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
    pose.translation() = Eigen::Vector3d(0.0, 0.0, 75.0 + 450.0);
    render::RenderParameters parameters;
    parameters.image.exposure_s = calibration.exposure_s;
    render::FrameRenderer renderer(calibration.geometry, parameters);
    render::RenderedFrame frame;
    std::uint64_t seed = 1;
    for (auto _ : state) {
        renderer.render(scene, pose, seed++, frame);
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    state.SetLabel("straight-pipe survey frame");
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_RenderSurveyFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrame)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderLaserOnly)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FanAndGroundTruth)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
