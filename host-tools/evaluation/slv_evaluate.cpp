// slv-evaluate: the paper's accuracy measures on a point cloud of a simulated recording: plate
// plane fit and edge lengths, starfish ICP, pipe diameters from cylinder fits along the pipe, bend
// angles and the rise of a sloping leg. The scene (the truth) comes from the recording's metadata.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "scene_measures.hpp"
#include "slv/pointcloud/cloud_reader.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"

using namespace slv;

namespace {

// Exit status when the evaluation ran but some measure could not be computed (1: it could not run).
constexpr int kIncomplete = 3;

// Every measure of every object that could not be computed: {"object", "measure", "reason"}. An
// object whose measuring failed as a whole ("error") counts as one.
nlohmann::json missing_measures(const nlohmann::json& results) {
    nlohmann::json missing = nlohmann::json::array();
    for (const auto& o : results) {
        const std::string object = o.at("object");
        if (o.contains("error")) missing.push_back({{"object", object}, {"measure", o.at("type")}, {"reason", o.at("error")}});
        for (const auto& m : o.value("not_computed", nlohmann::json::array()))
            missing.push_back({{"object", object}, {"measure", m.at("measure")}, {"reason", m.at("reason")}});
    }
    return missing;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"slv-evaluate: accuracy of a point cloud against the simulated scene it was recorded from"};
    std::string cloud_path, recording_path, json_path;
    app.add_option("cloud", cloud_path, "the cloud (.ply or .pcd, as slv-cloud writes it)")->required()->check(tools::input_file());
    app.add_option("-r,--recording", recording_path, "the recording the cloud came from (its metadata holds the scene)")
        ->required()
        ->check(tools::input_file());
    app.add_option("--json", json_path, "write the measures as JSON to this file")->check(tools::output_file());
    CLI11_PARSE(app, argc, argv);
    try {
        recording::RecordingReader reader(recording_path);
        nlohmann::json scene;
        while (auto record = reader.next()) {
            if (!record->is(recording::RecordType::Metadata)) continue;
            const auto metadata = recording::decode_metadata(*record);
            if (!metadata.scene.contains("scene")) {
                throw std::runtime_error(recording_path + " holds no simulated scene: it is not a simulator recording");
            }
            scene = metadata.scene.at("scene");
            break;
        }
        if (scene.is_null())
            throw std::runtime_error(recording_path +
                                     " has no metadata record: check it is the recording (.slvrec) the cloud was made from");
        std::vector<Eigen::Vector3d> points;
        std::vector<std::uint64_t> lines;
        pointcloud::CloudReader cloud(cloud_path);
        pointcloud::CloudPoint p;
        while (cloud.next(p)) {
            points.push_back(p.position_m * 1000.0);
            lines.push_back(std::uint64_t{p.frame_index} * 2 + p.laser);
        }
        if (points.empty()) {
            throw std::runtime_error(cloud_path + " holds no point: nothing to measure (check it is slv-cloud's output of " +
                                     recording_path + " and that slv-cloud reported points)");
        }
        const nlohmann::json results = evaluation::measure_scene(scene, points, lines);
        if (results.empty()) {
            throw std::runtime_error(recording_path + ": its scene has no plate, starfish or pipeline: nothing to measure");
        }
        const nlohmann::json missing = missing_measures(results);
        const nlohmann::json document = {{"cloud", cloud_path}, {"recording", recording_path}, {"points", points.size()},
                                         {"objects", results},  {"complete", missing.empty()}, {"not_computed", missing}};
        // One line per object with the paper's measures; everything else is in the JSON.
        std::printf("%s: %zu points\n", cloud_path.c_str(), points.size());
        for (const auto& o : results) {
            const std::string type = o.at("type");
            if (o.contains("error")) {
                std::printf("  %s %s: not computed, %s\n", type.c_str(), o.at("object").get<std::string>().c_str(),
                            o.at("error").get<std::string>().c_str());
            } else if (type == "plate") {
                std::printf("  plate %s: plane-fit RMSE %.3f mm, sides %.2f x %.2f mm (edge-length error %.3f mm), %zu points\n",
                            o.at("object").get<std::string>().c_str(), o.at("plane_rmse_mm").get<double>(),
                            o.at("measured_sides_mm")[0].get<double>(), o.at("measured_sides_mm")[1].get<double>(),
                            o.at("edge_length_error_mm").get<double>(), o.at("points").get<std::size_t>());
            } else if (type == "starfish") {
                std::printf("  starfish %s: ICP RMSE %.3f mm, mean error %.3f mm (before ICP %.3f / %.3f mm), %zu points, "
                            "%zu beyond %.0f mm of the surface\n",
                            o.at("object").get<std::string>().c_str(), o.at("icp_rmse_mm").get<double>(),
                            o.at("icp_mean_error_mm").get<double>(), o.at("before_icp_rmse_mm").get<double>(),
                            o.at("before_icp_mean_error_mm").get<double>(), o.at("points").get<std::size_t>(),
                            o.at("icp_outliers").get<std::size_t>(), o.at("correspondence_distance_mm").get<double>());
            } else if (type == "pipeline") {
                if (o.at("diameter_error_mean_abs_mm").is_null())
                    std::printf("  pipe %s: diameter error: not computed, no station could be fitted\n",
                                o.at("object").get<std::string>().c_str());
                else
                    std::printf("  pipe %s: diameter error mean |e| %.3f mm, max |e| %.3f mm over %zu stations\n",
                                o.at("object").get<std::string>().c_str(), o.at("diameter_error_mean_abs_mm").get<double>(),
                                o.at("diameter_error_max_abs_mm").get<double>(), o.at("station_count").get<std::size_t>());
                for (const auto& b : o.at("bends")) {
                    if (b.contains("not_computed")) {
                        std::printf("    bend at vertex %d: not computed, %s\n", b.at("vertex").get<int>(),
                                    b.at("not_computed").get<std::string>().c_str());
                    } else {
                        std::printf("    bend at vertex %d: %.3f deg measured, %.3f deg true (error %.3f deg)\n", b.at("vertex").get<int>(),
                                    b.at("measured_angle_deg").get<double>(), b.at("true_angle_deg").get<double>(),
                                    b.at("angle_error_deg").get<double>());
                    }
                }
                for (const auto& l : o.at("legs")) {
                    if (std::abs(l.at("true_rise_mm").get<double>()) <= 1.0) continue;
                    if (l.contains("not_computed")) {
                        std::printf("    leg %d rise: not computed, %s\n", l.at("leg").get<int>(),
                                    l.at("not_computed").get<std::string>().c_str());
                    } else {
                        std::printf("    leg %d rise: %.2f mm measured, %.2f mm true (error %.2f mm)\n", l.at("leg").get<int>(),
                                    l.at("rise_mm").get<double>(), l.at("true_rise_mm").get<double>(), l.at("rise_error_mm").get<double>());
                    }
                }
            }
        }
        if (!json_path.empty()) tools::write_text_file(json_path, document.dump(2) + "\n");
        if (!missing.empty()) {
            std::fprintf(stderr, "slv-evaluate: incomplete: %zu measures not computed (listed above%s)\n", missing.size(),
                         json_path.empty() ? "" : " and under \"not_computed\" in the JSON");
            return tools::finish_output(kIncomplete, "slv-evaluate");
        }
        return tools::finish_output(0, "slv-evaluate");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slv-evaluate: %s\n", e.what());
        return 1;
    }
}
