#include "slv/envelope/frame_files.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "slv/envelope/report.hpp"
#include "slv/io/pgm.hpp"

namespace slv::envelope {
namespace {

void write_json(const std::filesystem::path& path, const nlohmann::json& document) {
    std::ofstream out(path);
    out << document.dump(1) << "\n";
    if (!out) throw std::runtime_error("envelope: cannot write " + path.string() + " (is --frames-dir writable?)");
}

nlohmann::json matrix_json(const Eigen::Isometry3d& t) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({t.matrix()(r, 0), t.matrix()(r, 1), t.matrix()(r, 2), t.matrix()(r, 3)});
    return rows;
}

}  // namespace

std::string frame_stem(const FrameRecord& record) {
    char index[16];
    std::snprintf(index, sizeof index, "%03d", record.index);
    return std::string(describe(record.mounting)) + "-" + record.sweep + "-" + index;
}

void write_frame_files(const std::filesystem::path& dir, const FrameRecord& record, const Case& c,
                       const sim::render::RenderedFrame& frame, const sim::scene::Scene& scene) {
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

}  // namespace slv::envelope
