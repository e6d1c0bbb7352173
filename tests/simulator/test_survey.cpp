// The simulator end to end: a survey recording is reproducible bit for bit from its seed, and the
// sensor's extraction core finds the rendered stripes where the simulator's truth puts them.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include "slv/calibration/calibration_file.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/sim/survey/survey_runner.hpp"
#include "temp_dir.hpp"

using namespace slv;

namespace {

std::string file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("survey: the same seed gives the same recording, bit for bit", "[survey]") {
    test::TempDir dir;
    sim::SurveySettings settings;
    settings.max_frames = 3;
    settings.seed = 7;
    const auto calibration = calibration::default_calibration();
    const sim::SurveySummary a = sim::run_survey(settings, calibration, dir / "a");
    sim::run_survey(settings, calibration, dir / "b");
    settings.seed = 8;
    sim::run_survey(settings, calibration, dir / "c");
    REQUIRE(a.frames == 3);
    REQUIRE(a.ground_truth_points > 1000);
    REQUIRE(file_bytes(dir / "a.slvrec") == file_bytes(dir / "b.slvrec"));
    REQUIRE(file_bytes(dir / "a.slvgt") == file_bytes(dir / "b.slvgt"));
    REQUIRE(file_bytes(dir / "a.slvrec") != file_bytes(dir / "c.slvrec"));

    // The recording reads back complete, with its frames, DVL lines and calibration.
    recording::RecordingReader reader(dir / "a.slvrec");
    std::map<std::uint16_t, int> counts;
    while (auto r = reader.next()) {
        ++counts[r->type];
    }
    REQUIRE(reader.complete());
    REQUIRE(counts[static_cast<std::uint16_t>(recording::RecordType::Frame)] == 3);
    REQUIRE(counts[static_cast<std::uint16_t>(recording::RecordType::Metadata)] == 1);
}

TEST_CASE("survey: a scene file renders like its preset; a bad one is refused", "[survey]") {
    test::TempDir dir;
    {
        std::ofstream out(dir / "scene.json");
        out << nlohmann::json{{"scene", sim::scene::preset_scene_json("curved-pipe")}}.dump();
        std::ofstream bad(dir / "bad.json");
        bad << "{\"objects\": [";
    }
    sim::SurveySettings from_file;
    from_file.scene_file = dir / "scene.json";
    from_file.max_frames = 2;
    sim::SurveySettings from_preset;
    from_preset.preset = "curved-pipe";
    from_preset.max_frames = 2;
    const auto calibration = calibration::default_calibration();
    sim::run_survey(from_file, calibration, dir / "file");
    sim::run_survey(from_preset, calibration, dir / "preset");
    // Same frames and the same truth (the metadata differs: it names the scene's source).
    const auto frames_of = [](const std::filesystem::path& path) {
        recording::RecordingReader reader(path);
        std::vector<std::vector<std::uint8_t>> payloads;
        while (auto r = reader.next()) {
            if (r->is(recording::RecordType::Frame) || r->is(recording::RecordType::GroundTruth)) {
                payloads.push_back(r->payload);
            }
        }
        return payloads;
    };
    REQUIRE(frames_of(dir / "file.slvrec") == frames_of(dir / "preset.slvrec"));
    REQUIRE(frames_of(dir / "file.slvgt") == frames_of(dir / "preset.slvgt"));
    REQUIRE(frames_of(dir / "file.slvrec").size() == 2);
    sim::SurveySettings bad;
    bad.scene_file = dir / "bad.json";
    REQUIRE_THROWS_WITH(sim::run_survey(bad, calibration, dir / "bad"), Catch::Contains("not valid JSON"));
    bad.scene_file = dir / "missing.json";
    REQUIRE_THROWS_WITH(sim::run_survey(bad, calibration, dir / "bad"), Catch::Contains("cannot open"));
}

TEST_CASE("survey: noise-free flat target, extraction within 0.1 px of the simulator's truth", "[survey]") {
    const auto calibration = calibration::default_calibration();
    nlohmann::json scene_json = sim::scene::preset_scene_json("straight-pipe");
    scene_json["objects"] = nlohmann::json::array();  // the flat seabed alone
    const sim::scene::Scene scene = sim::scene::scene_from_json(scene_json);
    // Camera 450 mm above the seabed, looking straight down.
    Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
    T_world_cam.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
    T_world_cam.translation() = Eigen::Vector3d(0, 0, 450);
    sim::render::RenderParameters parameters;
    parameters.image.exposure_s = calibration.exposure_s;
    const sim::render::RenderedFrame frame = sim::render::render_frame(calibration.geometry, scene, T_world_cam, parameters, 3);

    // The extraction from the calibration alone: it is not told the camera's height.
    extraction::SensorExtractor extractor(calibration);
    const stripe::FrameResult& r = extractor.extract(frame.clean.view());
    INFO(stripe::describe(r.status) << ", " << stripe::describe(r.attribution));
    REQUIRE(r.status == stripe::FrameStatus::PipeNotInView);
    REQUIRE(r.attribution == stripe::Attribution::Unique);
    int compared = 0;
    double worst = 0.0;
    for (const auto& g : frame.ground_truth) {
        const auto u = static_cast<std::size_t>(std::lround(g.u));
        const auto& s = r.stripes[static_cast<std::size_t>(g.laser - 1)];
        if (std::abs(g.u - static_cast<double>(u)) > 1e-6 || s.column_class[u] == stripe::ColumnClass::None) {
            continue;
        }
        worst = std::max(worst, std::abs(s.centre_v_q8[u] / 256.0 - g.v));
        ++compared;
    }
    INFO("compared " << compared << " columns, worst " << worst << " px");
    REQUIRE(compared >= 0.98 * 2 * 1280);
    REQUIRE(worst <= 0.1);
}

TEST_CASE("survey: a pipeline of listed primitives needs a two-vertex axis to be followed", "[survey][robustness]") {
    test::TempDir dir;
    nlohmann::json scene = sim::scene::preset_scene_json("straight-pipe");
    auto& pipe = scene["objects"][0];
    pipe["primitives"] = nlohmann::json::array({{{"type", "cylinder"},
                                                 {"name", "pipe0/seg0"},
                                                 {"p0_mm", {-700.0, 0.0, 37.5}},
                                                 {"p1_mm", {700.0, 0.0, 37.5}},
                                                 {"radius_mm", 37.5}}});
    pipe["axis_vertices_mm"] = nlohmann::json::array({{0.0, 0.0, 37.5}});  // one vertex: no leg to follow
    {
        std::ofstream out(dir / "one_vertex.json");
        out << scene.dump();
    }
    sim::SurveySettings settings;
    settings.scene_file = dir / "one_vertex.json";
    settings.max_frames = 1;
    REQUIRE_THROWS_WITH(sim::run_survey(settings, calibration::default_calibration(), dir / "out"),
                        Catch::Contains("objects[0].axis_vertices_mm") && Catch::Contains("at least two vertices"));
    pipe.erase("axis_vertices_mm");
    {
        std::ofstream out(dir / "no_axis.json");
        out << scene.dump();
    }
    settings.scene_file = dir / "no_axis.json";
    REQUIRE_THROWS_WITH(sim::run_survey(settings, calibration::default_calibration(), dir / "out"),
                        Catch::Contains("objects[0].axis_vertices_mm") && Catch::Contains("missing"));
}

TEST_CASE("survey: a scene file nested 200,000 levels deep is refused, naming the file", "[survey][robustness]") {
    test::TempDir dir;
    {
        std::ofstream out(dir / "deep.json");
        out << R"({"objects":[],"name":)" << std::string(200'000, '[') << std::string(200'000, ']') << "}";
    }
    sim::SurveySettings settings;
    settings.scene_file = dir / "deep.json";
    REQUIRE_THROWS_WITH(sim::run_survey(settings, calibration::default_calibration(), dir / "out"),
                        Catch::Contains("deep.json") && Catch::Contains("nested deeper than 64"));
}
