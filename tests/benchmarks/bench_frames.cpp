#include "bench_frames.hpp"

#include <stdexcept>

#include "pgm_mat.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/calibration/sensor_json.hpp"

namespace slv::bench {

// The reference frames with the settings and sheet tables the product derives from each frame's
// calibration alone (no working distance).
std::vector<BenchFrame> load_reference_frames() {
    std::vector<BenchFrame> frames;
    for (const char* name : {"pb_straight_pipe_parallel", "a_flat_seabed_450", "d_plate_700"}) {
        const std::string folder = std::string(SLV_REFERENCE_DIR) + "/frames/" + name;
        std::shared_ptr<const calibration::ExtractionSetup> setup;
        try {
            setup = calibration::derive_extraction_setup(calibration::read_sensor_geometry(folder + "/frame_0000.json"));
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(std::string("no extraction setup derivable for ") + name + ": " + e.what());
        }
        BenchFrame frame{name, opencv_reference::read_pgm(folder + "/frame_0000.pgm"), setup->settings, setup,
                         setup->geometry(), {}};
        const std::size_t copies = kStreamBytes / frame.image.total() / 3 + 1;  // three frames share the budget
        for (std::size_t i = 0; i < copies; ++i) {
            frame.stream.push_back(frame.image.clone());
        }
        frames.push_back(std::move(frame));
    }
    return frames;
}

}  // namespace slv::bench
