#include "slv/recording/records.hpp"

#include <stdexcept>

#include "slv/io/json_input.hpp"

namespace slv::recording {
namespace {

#ifndef SLV_VERSION
#define SLV_VERSION "unknown"
#endif

[[noreturn]] void malformed(const Record& record, const std::string& why) {
    const std::string file = record.source.empty() ? std::string() : record.source + ": ";
    throw std::runtime_error("recording: " + file + "record at offset " + std::to_string(record.offset) + ": " + why);
}

void expect_type(const Record& record, RecordType type, const char* name) {
    if (!record.is(type)) {
        malformed(record, std::string("is not a ") + name + " record (type " + std::to_string(record.type) + ")");
    }
}

nlohmann::json parse_json(const Record& record, std::size_t from) {
    const auto* begin = reinterpret_cast<const char*>(record.payload.data() + from);
    const std::string_view text(begin, record.payload.size() - from);
    try {
        return io::parse_json(text, "payload");
    } catch (const io::JsonInputError& e) {
        malformed(record, e.what());
    }
}

std::vector<std::uint8_t> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

}  // namespace

std::vector<std::uint8_t> encode_frame_header(const FrameRecord& frame) {
    std::vector<std::uint8_t> out;
    put_u32(out, frame.frame_index);
    put_u32(out, frame.exposure_duration_us);
    put_u16(out, frame.width);
    put_u16(out, frame.height);
    put_u16(out, kPixelFormatMono8);
    put_u16(out, 0);
    return out;
}

std::vector<std::uint8_t> encode_metadata(const RecordingMetadata& m, FileKind kind) {
    nlohmann::json doc;
    doc["format"] = "slv-recording-metadata";
    doc["version"] = kFormatVersion;
    doc["content"] = kind == FileKind::GroundTruth ? "ground truth" : "sensor recording";
    doc["software_version"] = m.software_version.empty() ? std::string(SLV_VERSION) : m.software_version;
    doc["creator"] = m.creator;
    doc["clock"] = {{"unit", "microseconds"},
                    {"epoch", "1970-01-01T00:00:00Z (Unix)"},
                    {"timescale", "UTC"},
                    {"source", m.clock_source}};
    doc["calibration"] = calibration::calibration_to_json(m.calibration);
    doc["scene"] = m.scene;
    return bytes_of(doc.dump());
}

std::vector<std::uint8_t> encode_ground_truth(std::uint32_t frame_index, const nlohmann::json& truth) {
    std::vector<std::uint8_t> out;
    put_u32(out, frame_index);
    const std::string text = truth.dump();
    out.insert(out.end(), text.begin(), text.end());
    return out;
}

std::vector<std::uint8_t> encode_end(const EndSummary& end) {
    std::vector<std::uint8_t> out;
    for (std::uint64_t v : {end.record_count, end.frame_count, end.dvl_line_count, end.ground_truth_count, end.end_offset})
        put_u64(out, v);
    return out;
}

std::vector<std::uint8_t> encode_imu_sample(const ImuSampleRecord& sample) {
    std::vector<std::uint8_t> out;
    out.reserve(kImuSamplePayloadSize);
    for (double v : sample.specific_force_mps2) put_f64(out, v);
    for (double v : sample.angular_rate_rps) put_f64(out, v);
    return out;
}

FrameRecord decode_frame(const Record& record) {
    expect_type(record, RecordType::Frame, "Frame");
    if (record.payload.size() < kFramePayloadHeaderSize) malformed(record, "frame payload shorter than its header");
    const std::uint8_t* p = record.payload.data();
    FrameRecord frame;
    if (record.timestamp_us < -kMaxTimestampUs || record.timestamp_us > kMaxTimestampUs) {
        malformed(record, "frame timestamp " + std::to_string(record.timestamp_us) +
                              " us is out of range (at most +-2^53 us from 1970, the year 2255)");
    }
    frame.exposure_start_us = record.timestamp_us;
    frame.frame_index = get_u32(p);
    frame.exposure_duration_us = get_u32(p + 4);
    frame.width = get_u16(p + 8);
    frame.height = get_u16(p + 10);
    if (get_u16(p + 12) != kPixelFormatMono8) malformed(record, "unknown pixel format " + std::to_string(get_u16(p + 12)));
    const std::size_t pixel_count = std::size_t{frame.width} * frame.height;
    if (record.payload.size() != kFramePayloadHeaderSize + pixel_count) {
        malformed(record, "frame payload size does not match width x height");
    }
    frame.pixels.assign(record.payload.begin() + static_cast<std::ptrdiff_t>(kFramePayloadHeaderSize), record.payload.end());
    return frame;
}

std::int64_t mid_exposure_us(const FrameRecord& frame) {
    // |start| <= 2^53 and duration / 2 < 2^31: the sum cannot overflow.
    return frame.exposure_start_us + std::int64_t{frame.exposure_duration_us / 2};
}

DvlLineRecord decode_dvl_line(const Record& record) {
    expect_type(record, RecordType::DvlLine, "DvlLine");
    return {record.timestamp_us, std::string(record.payload.begin(), record.payload.end())};
}

GroundTruthRecord decode_ground_truth(const Record& record) {
    expect_type(record, RecordType::GroundTruth, "GroundTruth");
    if (record.payload.size() < 4) malformed(record, "ground-truth payload shorter than its frame index");
    return {record.timestamp_us, get_u32(record.payload.data()), parse_json(record, 4)};
}

nlohmann::json decode_metadata_json(const Record& record) {
    expect_type(record, RecordType::Metadata, "Metadata");
    nlohmann::json doc = parse_json(record, 0);
    if (!doc.is_object() || doc.value("format", "") != "slv-recording-metadata") {
        malformed(record, "metadata is not an slv-recording-metadata object");
    }
    return doc;
}

RecordingMetadata decode_metadata(const Record& record) {
    const nlohmann::json doc = decode_metadata_json(record);
    RecordingMetadata m;
    try {
        m.calibration = calibration::parse_calibration(doc.at("calibration"));
        m.software_version = doc.at("software_version").get<std::string>();
        m.creator = doc.at("creator").get<std::string>();
        m.clock_source = doc.at("clock").at("source").get<std::string>();
        m.scene = doc.at("scene");
    } catch (const std::exception& e) {
        malformed(record, std::string("metadata: ") + e.what());
    }
    return m;
}

EndSummary decode_end(const Record& record) {
    expect_type(record, RecordType::End, "End");
    if (record.payload.size() < kEndPayloadSize) malformed(record, "End payload shorter than 40 bytes");
    const std::uint8_t* p = record.payload.data();
    return {get_u64(p), get_u64(p + 8), get_u64(p + 16), get_u64(p + 24), get_u64(p + 32)};
}

ImuSampleRecord decode_imu_sample(const Record& record) {
    expect_type(record, RecordType::ImuSample, "ImuSample");
    if (record.payload.size() < kImuSamplePayloadSize) malformed(record, "ImuSample payload shorter than 48 bytes");
    const std::uint8_t* p = record.payload.data();
    ImuSampleRecord sample;
    sample.time_us = record.timestamp_us;
    for (std::size_t i = 0; i < 3; ++i) sample.specific_force_mps2[i] = get_f64(p + 8 * i);
    for (std::size_t i = 0; i < 3; ++i) sample.angular_rate_rps[i] = get_f64(p + 24 + 8 * i);
    return sample;
}

}  // namespace slv::recording
