// libFuzzer target: a scene file as `slv-sim --scene` reads it: the document, every object's values
// (scene_from_json) and the axis the survey follows along each pipeline.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_input_file.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/sim/survey/survey_runner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const slv::fuzz::InputFile file(data, size, ".json");
    try {
        const nlohmann::json scene = slv::sim::read_scene_file(file.path());
        (void)slv::sim::scene::scene_from_json(scene);
        const nlohmann::json& objects = scene.at("objects");
        for (std::size_t i = 0; i < objects.size(); ++i) {
            if (objects[i].at("type") == "pipeline") {
                (void)slv::sim::scene::pipeline_axis_vertices(objects[i], "objects[" + std::to_string(i) + "]");
            }
        }
    } catch (const std::exception&) {
    }
    return 0;
}
