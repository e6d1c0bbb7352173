// Triangulation speed on one core, in one run: the paper's planar model (the baseline), the exact
// model solved per point, the exact model's lookup table; and whole frames: stripe profiles to
// world points, and raw frames to world points with the extraction on the host.
// Pixels: the stripe centres of the straight-pipe reference frame (ground truth).
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "reference_frame.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/reconstruction/world_points.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/triangulation/sensor_triangulator.hpp"

namespace {

using namespace slv;

struct Setup {
    test::ReferenceFrame frame;
    calibration::SensorCalibration calibration;
    std::vector<float> u, v;
    std::vector<int> laser;
    std::unique_ptr<triangulation::SensorTriangulator> planar, exact, table;
    std::unique_ptr<extraction::SensorExtractor> extractor;
};

const Setup& setup() {
    static const std::unique_ptr<Setup> s = [] {
        auto x = std::make_unique<Setup>();
        x->frame = test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/pb_straight_pipe_parallel");
        x->calibration = calibration::default_calibration();
        x->calibration.geometry = x->frame.geometry;
        for (const auto& g : x->frame.ground_truth) {
            x->u.push_back(static_cast<float>(g.u));
            x->v.push_back(static_cast<float>(g.v));
            x->laser.push_back(g.laser - 1);
        }
        x->planar = std::make_unique<triangulation::SensorTriangulator>(x->calibration, triangulation::SheetModelKind::Planar);
        x->exact = std::make_unique<triangulation::SensorTriangulator>(x->calibration, triangulation::SheetModelKind::Exact);
        x->table = std::make_unique<triangulation::SensorTriangulator>(x->calibration, triangulation::SheetModelKind::Table);
        // From the frame's calibration alone (throws std::invalid_argument saying why it cannot).
        x->extractor = std::make_unique<extraction::SensorExtractor>(x->frame.geometry);
        return x;
    }();
    return *s;
}

void points_per_second(benchmark::State& state, const triangulation::SensorTriangulator& t) {
    const Setup& s = setup();
    for (auto _ : state) {
        for (std::size_t i = 0; i < s.u.size(); ++i) {
            auto p = t.triangulate(s.laser[i], s.u[i], s.v[i]);
            benchmark::DoNotOptimize(p);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.u.size()));
}

void BM_PlanarModel(benchmark::State& state) { points_per_second(state, *setup().planar); }
void BM_ExactDirect(benchmark::State& state) { points_per_second(state, *setup().exact); }
void BM_TableLookup(benchmark::State& state) { points_per_second(state, *setup().table); }

// A frame's extraction result, the stripes as the device reports them.
stripe::FrameResult frame_result() {
    const Setup& s = setup();
    const auto& img = s.frame.image;
    stripe::FrameResult r = s.extractor->extract(image::ImageView{img.pixels.data(), static_cast<std::uint16_t>(img.width),
                                                                  static_cast<std::uint16_t>(img.height),
                                                                  static_cast<std::uint16_t>(img.width)});
    return r;
}

Eigen::Isometry3d camera_pose() {
    const Setup& s = setup();
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) t.matrix()(r, c) = s.frame.T_world_cam[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    return t;
}

// Profiles (centres per column, both lasers) to world points: the host's work per device frame.
void BM_ProfilesToWorld(benchmark::State& state) {
    const Setup& s = setup();
    const stripe::FrameResult r = frame_result();
    const Eigen::Isometry3d pose = camera_pose();
    std::vector<pointcloud::CloudPoint> out;
    std::vector<triangulation::ProfilePoint> scratch;
    out.reserve(4096);
    std::size_t points = 0;
    for (auto _ : state) {
        out.clear();
        points = reconstruction::append_world_points(r, *s.table, pose, {0, 0}, out, scratch);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["points_per_frame"] = static_cast<double>(points);
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["x_realtime_at_90fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()) / 90.0, benchmark::Counter::kIsRate);
}

// Raw frames to world points: extraction on the host, then the same.
void BM_RawFrameToWorld(benchmark::State& state) {
    const Setup& s = setup();
    const auto& img = s.frame.image;
    const image::ImageView view{img.pixels.data(), static_cast<std::uint16_t>(img.width), static_cast<std::uint16_t>(img.height),
                                static_cast<std::uint16_t>(img.width)};
    const Eigen::Isometry3d pose = camera_pose();
    std::vector<pointcloud::CloudPoint> out;
    std::vector<triangulation::ProfilePoint> scratch;
    out.reserve(4096);
    for (auto _ : state) {
        out.clear();
        const stripe::FrameResult& r = s.extractor->extract(view);
        reconstruction::append_world_points(r, *s.table, pose, {0, 0}, out, scratch);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["x_realtime_at_90fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()) / 90.0, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_PlanarModel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactDirect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TableLookup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfilesToWorld)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RawFrameToWorld)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
