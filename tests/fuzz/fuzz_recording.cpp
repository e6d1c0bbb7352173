// libFuzzer target: a recording or a ground-truth sidecar read record by record, each record of
// a known type decoded, as slv-extract and slv-cloud read them. A refusal (std::exception) is a
// clear error and fine; a crash, a sanitizer report or a hang is not.
#include <cstddef>
#include <cstdint>
#include <exception>

#include "fuzz_input_file.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/recording/records.hpp"

namespace {

void decode(const slv::recording::Record& record) {
    using slv::recording::RecordType;
    try {
        if (record.is(RecordType::Metadata)) {
            (void)slv::recording::decode_metadata(record);
        } else if (record.is(RecordType::Frame)) {
            (void)slv::recording::decode_frame(record);
        } else if (record.is(RecordType::DvlLine)) {
            (void)slv::recording::decode_dvl_line(record);
        } else if (record.is(RecordType::GroundTruth)) {
            (void)slv::recording::decode_ground_truth(record);
        } else if (record.is(RecordType::End)) {
            (void)slv::recording::decode_end(record);
        } else if (record.is(RecordType::ImuSample)) {
            (void)slv::recording::decode_imu_sample(record);
        }
    } catch (const std::exception&) {
        // A damaged payload is refused with a message; the reader goes on with the next record.
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const slv::fuzz::InputFile file(data, size, ".slvrec");
    try {
        slv::recording::RecordingReader reader(file.path());
        while (const auto record = reader.next()) {
            decode(*record);
        }
        (void)reader.complete();
        for (const auto& damage : reader.damage()) {
            (void)damage.describe();
        }
    } catch (const std::exception&) {
    }
    return 0;
}
