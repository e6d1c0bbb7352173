#pragma once
// The payloads of the record types (docs/recording.md) and their encoding. Timestamps are int64
// microseconds on the recording's one clock (kClock*).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/recording/record_format.hpp"

namespace slv::recording {

// Every timestamp: microseconds since the Unix epoch (1970-01-01T00:00:00Z), UTC.
// A live recording stamps with the host's realtime clock; the simulator starts its clock at
// kSimulatorEpochUs so that the same seed gives the same bytes.
inline constexpr std::int64_t kSimulatorEpochUs = 1'767'225'600'000'000;  // 2026-01-01T00:00:00Z
inline constexpr const char* kClockHostRealtime = "host realtime clock (CLOCK_REALTIME)";
inline constexpr const char* kClockSimulated = "simulated: starts at 2026-01-01T00:00:00Z";

struct RecordingMetadata {
    calibration::SensorCalibration calibration = calibration::default_calibration();
    std::string software_version;  // filled by the writer when empty
    std::string creator;           // the program that wrote the file
    std::string clock_source = kClockHostRealtime;
    nlohmann::json scene = nlohmann::json::object();  // free form (simulator scene, site notes)
};

// No timestamp of real data comes near it (2^53 us after 1970 is the year 2255); beyond it, sums
// such as the mid-exposure time could overflow int64, and float64 (the cloud's time) is inexact.
// decode_frame and the navigation readers refuse times outside +-kMaxTimestampUs.
inline constexpr std::int64_t kMaxTimestampUs = std::int64_t{1} << 53;

inline constexpr std::uint32_t kNoFrameIndex = 0xFFFFFFFFu;
inline constexpr std::uint16_t kPixelFormatMono8 = 1;
inline constexpr std::size_t kFramePayloadHeaderSize = 16;

struct FrameRecord {
    std::int64_t exposure_start_us = 0;
    std::uint32_t exposure_duration_us = 0;
    std::uint32_t frame_index = kNoFrameIndex;  // kNoFrameIndex: not numbered
    std::uint16_t width = 0;
    std::uint16_t height = 0;
    std::vector<std::uint8_t> pixels;  // row major, no padding: width * height bytes
};

// The middle of the exposure: start + duration / 2 (exact for every frame decode_frame accepts).
[[nodiscard]] std::int64_t mid_exposure_us(const FrameRecord& frame);

struct DvlLineRecord {
    std::int64_t receive_time_us = 0;
    std::string line;  // exactly as received, line terminator included if it was received
};

struct GroundTruthRecord {
    std::int64_t timestamp_us = 0;  // the frame's exposure start
    std::uint32_t frame_index = kNoFrameIndex;
    nlohmann::json truth;
};

// One IMU sample (RecordType::ImuSample). Body frame FRD (x forward, y starboard, z down).
// Payload: 48 bytes, six IEEE-754 binary64 little-endian values: specific force x, y, z (m/s^2;
// a level IMU at rest reads (0, 0, -g)), then angular rate x, y, z (rad/s). A reader accepts
// longer payloads and ignores the bytes after the 48 (room for later fields).
inline constexpr std::size_t kImuSamplePayloadSize = 48;
struct ImuSampleRecord {
    std::int64_t time_us = 0;  // the instant the sample describes, on the recording's clock
    std::array<double, 3> specific_force_mps2{};
    std::array<double, 3> angular_rate_rps{};
};

inline constexpr std::size_t kEndPayloadSize = 40;  // five u64

struct EndSummary {
    std::uint64_t record_count = 0;  // records before the End record, of every type
    std::uint64_t frame_count = 0;
    std::uint64_t dvl_line_count = 0;
    std::uint64_t ground_truth_count = 0;
    std::uint64_t end_offset = 0;  // file offset of the End record
};

// A record as read: its type is a plain number, since a newer writer may use types this build
// does not know.
struct Record {
    std::uint16_t type = 0;
    std::uint16_t flags = 0;
    std::int64_t timestamp_us = 0;
    std::uint64_t offset = 0;  // of its header in the file
    std::vector<std::uint8_t> payload;
    std::string source;        // the file it was read from (RecordingReader): decode errors name it

    [[nodiscard]] bool is(RecordType t) const { return type == static_cast<std::uint16_t>(t); }
};

// Encoding (writer side). The frame's pixels are written by the writer without a copy.
[[nodiscard]] std::vector<std::uint8_t> encode_frame_header(const FrameRecord& frame);
[[nodiscard]] std::vector<std::uint8_t> encode_metadata(const RecordingMetadata& metadata, FileKind kind);
[[nodiscard]] std::vector<std::uint8_t> encode_ground_truth(std::uint32_t frame_index, const nlohmann::json& truth);
[[nodiscard]] std::vector<std::uint8_t> encode_end(const EndSummary& end);
[[nodiscard]] std::vector<std::uint8_t> encode_imu_sample(const ImuSampleRecord& sample);

// Decoding. A record of the wrong type or a malformed payload throws std::runtime_error naming the
// record's offset (its CRC was good, so that is a writer's bug, not damage).
[[nodiscard]] FrameRecord decode_frame(const Record& record);
[[nodiscard]] DvlLineRecord decode_dvl_line(const Record& record);
[[nodiscard]] GroundTruthRecord decode_ground_truth(const Record& record);
[[nodiscard]] RecordingMetadata decode_metadata(const Record& record);
[[nodiscard]] nlohmann::json decode_metadata_json(const Record& record);
[[nodiscard]] EndSummary decode_end(const Record& record);
[[nodiscard]] ImuSampleRecord decode_imu_sample(const Record& record);

}  // namespace slv::recording
