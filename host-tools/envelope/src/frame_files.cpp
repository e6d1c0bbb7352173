#include "slv/envelope/frame_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>

#include "slv/envelope/report.hpp"
#include "slv/io/pgm.hpp"
#include "slv/io/stream_error.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace slv::envelope {
namespace {

void write_json(const std::filesystem::path& path, const nlohmann::json& document) {
    errno = 0;
    std::ofstream out(path);
    out << document.dump(1) << "\n";
    out.flush();
    if (!out) {
        throw std::runtime_error("envelope: cannot write " + path.string() + ": " + io::stream_failure_reason(out, errno) +
                                 " (is --frames-dir writable?)");
    }
}

nlohmann::json matrix_json(const Eigen::Isometry3d& t) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({t.matrix()(r, 0), t.matrix()(r, 1), t.matrix()(r, 2), t.matrix()(r, 3)});
    return rows;
}

void write_frame_files(const std::filesystem::path& dir, const FrameRecord& record, const Case& c) {
    const calibration::SensorCalibration calibration = mounting_calibration(record.mounting);
    const sim::scene::Scene scene = sim::scene::scene_from_json(c.scene);
    const sim::render::RenderedFrame frame =
        sim::render::render_frame(calibration.geometry, scene, c.T_world_cam, c.render, c.parameters.seed);
    const std::string stem = frame_stem(record);
    io::write_pgm(dir / (stem + ".pgm"), frame.image);
    io::write_pgm(dir / (stem + "_clean.pgm"), frame.clean);
    nlohmann::json points = {{"laser", nlohmann::json::array()}, {"u", nlohmann::json::array()},
                             {"v", nlohmann::json::array()}, {"surface", nlohmann::json::array()}};
    for (const auto& g : frame.ground_truth) {
        points["laser"].push_back(g.laser);
        points["u"].push_back(g.u);
        points["v"].push_back(g.v);
        points["surface"].push_back(scene.primitives.at(static_cast<std::size_t>(g.primitive))->label.surface);
    }
    nlohmann::json document = record_json(record);
    document["calibration_file"] = std::string(describe(record.mounting)) + "-calibration.json";
    document["images"] = {{"noisy", stem + ".pgm"}, {"clean", stem + "_clean.pgm"}};
    document["T_world_cam"] = matrix_json(c.T_world_cam);
    document["scene"] = c.scene;
    document["truth_points"] = points;
    write_json(dir / (stem + ".json"), document);
}

void write_calibration_file(const std::filesystem::path& dir, Mounting mounting) {
    calibration::write_calibration(dir / (std::string(describe(mounting)) + "-calibration.json"), mounting_calibration(mounting));
}

}  // namespace

std::string frame_stem(const FrameRecord& record) {
    char index[16];
    std::snprintf(index, sizeof index, "%03d", record.index);
    return std::string(describe(record.mounting)) + "-" + record.sweep + "-" + index;
}

std::size_t save_failing_frames(const std::filesystem::path& dir, const std::vector<Sweep>& sweeps,
                                const std::vector<FrameRecord>& records, int limit_per_sweep,
                                const std::function<void(std::size_t done, std::size_t total)>& progress) {
    // The chosen frames first (records are in case order), so the progress knows their number.
    std::vector<std::pair<const FrameRecord*, const Case*>> chosen;
    std::map<std::pair<std::string, Mounting>, int> taken;
    for (const FrameRecord& r : records) {
        if (!breaks_frame_bounds(r)) continue;
        int& count = taken[{r.sweep, r.mounting}];
        if (limit_per_sweep > 0 && count >= limit_per_sweep) continue;
        const auto sweep = std::find_if(sweeps.begin(), sweeps.end(),
                                        [&](const Sweep& s) { return s.name == r.sweep && s.mounting == r.mounting; });
        if (sweep == sweeps.end() || r.index < 0 || static_cast<std::size_t>(r.index) >= sweep->cases.size()) {
            throw std::logic_error("envelope: a record of " + r.sweep + " has no case in the sweeps given");
        }
        ++count;
        chosen.emplace_back(&r, &sweep->cases[static_cast<std::size_t>(r.index)]);
    }
    std::filesystem::create_directories(dir);
    for (const Mounting m : all_mountings()) write_calibration_file(dir, m);
    if (progress) progress(0, chosen.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        write_frame_files(dir, *chosen[i].first, *chosen[i].second);
        if (progress) progress(i + 1, chosen.size());
    }
    return chosen.size();
}

}  // namespace slv::envelope
