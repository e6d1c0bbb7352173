#include "bench_frames.hpp"

#include <stdexcept>

#include "pgm_mat.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/calibration/sensor_json.hpp"

namespace slv::bench {

// The reference frames with the settings the product derives from each frame's calibration.
std::vector<BenchFrame> load_reference_frames() {
    std::vector<BenchFrame> frames;
    const struct {
        const char* name;
        double camera_height_mm;  // camera_pose in the frame's JSON
    } cases[] = {{"pb_straight_pipe_parallel", 525.0}, {"a_flat_seabed_450", 450.0}, {"d_plate_700", 700.0}};
    for (const auto& c : cases) {
        const std::string folder = std::string(SLV_REFERENCE_DIR) + "/frames/" + c.name;
        calibration::SurveyGeometry survey;
        survey.working_distance_mm = c.camera_height_mm;
        const auto settings =
            calibration::derive_extraction_settings(calibration::read_sensor_geometry(folder + "/frame_0000.json"), survey);
        if (!settings) {
            throw std::runtime_error(std::string("no extraction settings derivable for ") + c.name);
        }
        BenchFrame frame{c.name, opencv_reference::read_pgm(folder + "/frame_0000.pgm"), *settings, {}};
        const std::size_t copies = kStreamBytes / frame.image.total() / 3 + 1;  // three frames share the budget
        for (std::size_t i = 0; i < copies; ++i) {
            frame.stream.push_back(frame.image.clone());
        }
        frames.push_back(std::move(frame));
    }
    return frames;
}

}  // namespace slv::bench
