// libFuzzer target: a ground-truth sidecar (*.slvgt) as slv-extract, slv-cloud --pose truth and
// slv-nav-eval use it: every GroundTruth record decoded, its camera pose and its stripe points
// checked (true_camera_pose, truth_stripe_rows).
#include <cstddef>
#include <cstdint>
#include <exception>

#include "fuzz_input_file.hpp"
#include "slv/evaluation/stripe_score.hpp"
#include "slv/reconstruction/recording_cloud.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/recording/records.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const slv::fuzz::InputFile file(data, size, ".slvgt");
    try {
        slv::recording::RecordingReader reader(file.path(), slv::recording::FileKind::GroundTruth);
        while (const auto record = reader.next()) {
            if (!record->is(slv::recording::RecordType::GroundTruth)) {
                continue;
            }
            try {
                const auto truth = slv::recording::decode_ground_truth(*record);
                try {
                    (void)slv::reconstruction::true_camera_pose(truth.truth, "fuzz");
                } catch (const std::exception&) {
                }
                (void)slv::evaluation::truth_stripe_rows(truth.truth, 1280, "fuzz");
            } catch (const std::exception&) {
            }
        }
    } catch (const std::exception&) {
    }
    return 0;
}
