#include "slv/recording/recording_writer.hpp"

#include <cerrno>
#include <stdexcept>

#include "slv/io/stream_error.hpp"
#include "slv/recording/crc32.hpp"

namespace slv::recording {

RecordingWriter::RecordingWriter(const std::filesystem::path& path, FileKind kind) : path_(path), kind_(kind) {
    errno = 0;
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) {
        const int error = errno;
        throw std::runtime_error("recording: cannot create " + path.string() + ": " + io::stream_failure_reason(out_, error));
    }
    std::vector<std::uint8_t> header(kFileMagic.begin(), kFileMagic.end());
    put_u16(header, kFormatVersion);
    put_u16(header, static_cast<std::uint16_t>(kind));
    put_u32(header, crc32(header));
    write_bytes(header);
}

RecordingWriter::~RecordingWriter() {
    if (finished_) return;
    try {
        finish();
    } catch (...) {  // a destructor must not throw; the reader will see the file as cut short
    }
}

void RecordingWriter::write_bytes(std::span<const std::uint8_t> bytes) {
    errno = 0;
    out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out_) {
        const int error = errno;
        throw std::runtime_error("recording: writing " + path_.string() + " failed at byte " + std::to_string(offset_) + ": " +
                                 io::stream_failure_reason(out_, error));
    }
    offset_ += bytes.size();
}

void RecordingWriter::write_record(std::uint16_t type, std::int64_t timestamp_us,
                                   std::initializer_list<std::span<const std::uint8_t>> parts, std::uint16_t flags) {
    if (finished_) throw std::runtime_error("recording: " + path_.string() + " is already finished");
    std::size_t length = 0;
    for (const auto& part : parts) length += part.size();
    if (length > kMaxPayloadBytes) {
        throw std::runtime_error("recording: a record of " + std::to_string(length) + " bytes exceeds the 64 MiB limit");
    }
    const auto header = encode_record_header({type, flags, static_cast<std::uint32_t>(length), timestamp_us});
    Crc32 crc;
    crc.update(header);
    write_bytes(header);
    for (const auto& part : parts) {
        crc.update(part);
        write_bytes(part);
    }
    std::vector<std::uint8_t> trailer;
    put_u32(trailer, crc.value());
    write_bytes(trailer);
    last_timestamp_us_ = timestamp_us;
    if (type != static_cast<std::uint16_t>(RecordType::End)) ++counts_.record_count;
}

void RecordingWriter::write_metadata(std::int64_t timestamp_us, const RecordingMetadata& metadata) {
    const std::vector<std::uint8_t> payload = encode_metadata(metadata, kind_);
    write_record(static_cast<std::uint16_t>(RecordType::Metadata), timestamp_us, {payload});
}

void RecordingWriter::write_frame(std::int64_t exposure_start_us, std::uint32_t exposure_duration_us,
                                  std::uint32_t frame_index, std::uint16_t width, std::uint16_t height,
                                  std::span<const std::uint8_t> pixels) {
    if (pixels.size() != std::size_t{width} * height) {
        throw std::runtime_error("recording: frame of " + std::to_string(width) + " x " + std::to_string(height) +
                                 " given " + std::to_string(pixels.size()) + " pixels");
    }
    FrameRecord frame;
    frame.exposure_duration_us = exposure_duration_us;
    frame.frame_index = frame_index;
    frame.width = width;
    frame.height = height;
    const std::vector<std::uint8_t> header = encode_frame_header(frame);
    write_record(static_cast<std::uint16_t>(RecordType::Frame), exposure_start_us, {header, pixels});
    ++counts_.frame_count;
}

void RecordingWriter::write_frame(const FrameRecord& frame) {
    write_frame(frame.exposure_start_us, frame.exposure_duration_us, frame.frame_index, frame.width, frame.height,
                frame.pixels);
}

void RecordingWriter::write_dvl_line(std::int64_t receive_time_us, std::string_view line) {
    const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(line.data()), line.size());
    write_record(static_cast<std::uint16_t>(RecordType::DvlLine), receive_time_us, {bytes});
    ++counts_.dvl_line_count;
}

void RecordingWriter::write_ground_truth(std::int64_t timestamp_us, std::uint32_t frame_index,
                                         const nlohmann::json& truth) {
    const std::vector<std::uint8_t> payload = encode_ground_truth(frame_index, truth);
    write_record(static_cast<std::uint16_t>(RecordType::GroundTruth), timestamp_us, {payload});
    ++counts_.ground_truth_count;
}

void RecordingWriter::write_imu_sample(const ImuSampleRecord& sample) {
    const std::vector<std::uint8_t> payload = encode_imu_sample(sample);
    write_record(static_cast<std::uint16_t>(RecordType::ImuSample), sample.time_us, {payload});
    ++imu_sample_count_;
}

void RecordingWriter::finish(std::int64_t timestamp_us) {
    if (finished_) return;
    counts_.end_offset = offset_;
    const std::vector<std::uint8_t> payload = encode_end(counts_);
    write_record(static_cast<std::uint16_t>(RecordType::End), timestamp_us, {payload});
    finished_ = true;
    errno = 0;
    out_.close();
    if (!out_) {
        const int error = errno;
        throw std::runtime_error("recording: closing " + path_.string() +
                                 " failed (its last bytes may be lost): " + io::stream_failure_reason(out_, error));
    }
}

void RecordingWriter::finish() { finish(last_timestamp_us_); }

}  // namespace slv::recording
