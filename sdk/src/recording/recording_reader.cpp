#include "slv/recording/recording_reader.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "slv/recording/crc32.hpp"

namespace slv::recording {
namespace {

constexpr std::size_t kScanChunk = 64 * 1024;

}  // namespace

const char* to_string(DamageKind kind) {
    switch (kind) {
        case DamageKind::MissingFileHeader: return "missing file header";
        case DamageKind::Garbage: return "bytes that are no record";
        case DamageKind::LengthTooLarge: return "record length above the 64 MiB limit";
        case DamageKind::TruncatedRecord: return "truncated record";
        case DamageKind::PayloadCrcMismatch: return "record CRC mismatch";
    }
    return "unknown damage";
}

std::string Damage::describe() const {
    return std::string(to_string(kind)) + " at byte " + std::to_string(offset) + " (" + std::to_string(bytes_skipped) +
           " bytes skipped)";
}

RecordingReader::RecordingReader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error("recording: cannot open " + path.string());
    size_ = std::filesystem::file_size(path);
    std::array<std::uint8_t, kFileHeaderSize> header{};
    const bool whole = read_at(0, header.data(), header.size()) == header.size();
    // A damaged file header is not trusted at all (not even its version): it is damage like any other.
    has_file_header_ = whole && std::equal(kFileMagic.begin(), kFileMagic.end(), header.begin()) &&
                       crc32(std::span<const std::uint8_t>(header).first(12)) == get_u32(header.data() + 12);
    if (has_file_header_) {
        version_ = get_u16(header.data() + 8);
        if (version_ > kFormatVersion) {
            throw std::runtime_error("recording: " + path.string() + " is format version " + std::to_string(version_) +
                                     ": this build reads version " + std::to_string(kFormatVersion));
        }
        kind_ = static_cast<FileKind>(get_u16(header.data() + 10));
        position_ = kFileHeaderSize;
    } else if (size_ > 0) {
        report_and_resync(DamageKind::MissingFileHeader, 0);
    }
}

std::size_t RecordingReader::read_at(std::uint64_t offset, std::uint8_t* into, std::size_t count) {
    if (offset >= size_) return 0;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(into), static_cast<std::streamsize>(count));
    return static_cast<std::size_t>(in_.gcount());
}

std::optional<std::uint64_t> RecordingReader::find_next_header(std::uint64_t from) {
    // Chunks overlap by a header's size less one, so that no header straddling two is missed.
    std::vector<std::uint8_t> chunk(kScanChunk + kRecordHeaderSize - 1);
    std::uint64_t base = from;
    while (base + kRecordHeaderSize <= size_) {
        const std::size_t n = read_at(base, chunk.data(), chunk.size());
        if (n < kRecordHeaderSize) return std::nullopt;
        const std::uint8_t* const first = chunk.data();
        const std::uint8_t* const last = first + (n - kRecordHeaderSize);  // last candidate start
        for (const std::uint8_t* p = first; p <= last; ++p) {
            p = static_cast<const std::uint8_t*>(std::memchr(p, kRecordSync[0], static_cast<std::size_t>(last - p) + 1));
            if (p == nullptr) break;
            if (check_record_header(std::span<const std::uint8_t, kRecordHeaderSize>(p, kRecordHeaderSize)) ==
                HeaderCheck::Valid) {
                return base + static_cast<std::uint64_t>(p - first);
            }
        }
        if (n < chunk.size()) return std::nullopt;
        base += n - (kRecordHeaderSize - 1);
    }
    return std::nullopt;
}

void RecordingReader::report_and_resync(DamageKind kind, std::uint64_t damaged_at) {
    const std::optional<std::uint64_t> next_header = find_next_header(damaged_at + 1);
    const std::uint64_t resume = next_header.value_or(size_);
    damage_.push_back({damaged_at, resume - damaged_at, kind});
    position_ = resume;
}

std::optional<Record> RecordingReader::next() {
    while (position_ < size_) {
        const std::uint64_t at = position_;
        std::array<std::uint8_t, kRecordHeaderSize> header_bytes{};
        if (read_at(at, header_bytes.data(), header_bytes.size()) < header_bytes.size()) {
            // Fewer bytes left than a header: a cut inside a header, or trailing garbage.
            const bool starts_like_record = header_bytes[0] == kRecordSync[0];
            damage_.push_back({at, size_ - at, starts_like_record ? DamageKind::TruncatedRecord : DamageKind::Garbage});
            position_ = size_;
            break;
        }
        switch (check_record_header(header_bytes)) {
            case HeaderCheck::Valid: break;
            case HeaderCheck::LengthTooLarge: report_and_resync(DamageKind::LengthTooLarge, at); continue;
            case HeaderCheck::NoSync:
            case HeaderCheck::BadHeaderCrc: report_and_resync(DamageKind::Garbage, at); continue;
        }
        const RecordHeader header = decode_record_header(header_bytes);
        const std::uint64_t record_size = kRecordHeaderSize + std::uint64_t{header.length} + kRecordTrailerSize;
        if (at + record_size > size_) {
            report_and_resync(DamageKind::TruncatedRecord, at);
            continue;
        }
        Record record;
        record.type = header.type;
        record.flags = header.flags;
        record.timestamp_us = header.timestamp_us;
        record.offset = at;
        record.payload.resize(header.length);  // bounded by kMaxPayloadBytes (checked above)
        std::array<std::uint8_t, kRecordTrailerSize> trailer{};
        const bool read_ok = read_at(at + kRecordHeaderSize, record.payload.data(), header.length) == header.length &&
                             read_at(at + kRecordHeaderSize + header.length, trailer.data(), trailer.size()) == trailer.size();
        Crc32 crc;
        crc.update(header_bytes);
        crc.update(record.payload);
        if (!read_ok || crc.value() != get_u32(trailer.data())) {
            // Resync from the next byte, not from the claimed end: the damage may be anywhere.
            report_and_resync(read_ok ? DamageKind::PayloadCrcMismatch : DamageKind::TruncatedRecord, at);
            continue;
        }
        position_ = at + record_size;
        if (record.is(RecordType::End)) {
            if (!end_) {
                end_ = decode_end(record);
                records_before_end_ = records_read_;
            }
        } else {
            ++records_read_;
        }
        return record;
    }
    return std::nullopt;
}

bool RecordingReader::complete() const {
    return has_file_header_ && end_.has_value() && end_->record_count == records_before_end_ && damage_.empty();
}

ReadResult read_all_records(const std::filesystem::path& path) {
    RecordingReader reader(path);
    ReadResult result;
    while (auto record = reader.next()) result.records.push_back(std::move(*record));
    result.damage = reader.damage();
    result.end = reader.end();
    result.complete = reader.complete();
    return result;
}

}  // namespace slv::recording
