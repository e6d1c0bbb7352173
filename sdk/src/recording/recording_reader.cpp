#include "slv/recording/recording_reader.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "slv/recording/crc32.hpp"

namespace slv::recording {
namespace {

constexpr std::size_t kScanChunk = 64 * 1024;
constexpr std::size_t kPassChunk = 64 * 1024;
// One register value kept per this many bytes of the pass: a candidate's CRC then costs at most
// twice this many bytes read, and the checkpoints of the largest record (64 MiB) take 2 MiB.
constexpr std::uint64_t kCheckpointSpacing = 128;

}  // namespace

const char* to_string(DamageKind kind) {
    switch (kind) {
        case DamageKind::MissingFileHeader: return "missing file header";
        case DamageKind::Garbage: return "bytes that are no record";
        case DamageKind::LengthTooLarge: return "record length above the 64 MiB limit";
        case DamageKind::TruncatedRecord: return "truncated record";
        case DamageKind::PayloadCrcMismatch: return "record CRC mismatch";
        case DamageKind::MalformedEnd: return "End record with a payload shorter than 40 bytes";
    }
    return "unknown damage";
}

std::string Damage::describe() const {
    return std::string(to_string(kind)) + " at byte " + std::to_string(offset) + " (" + std::to_string(bytes_skipped) +
           " bytes skipped)";
}

RecordingReader::RecordingReader(const std::filesystem::path& path, std::optional<FileKind> expected)
    : name_(path.string()), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error("recording: cannot open " + name_);
    std::error_code ec;
    size_ = std::filesystem::file_size(path, ec);
    if (ec) throw std::runtime_error("recording: cannot read " + name_ + ": " + ec.message());
    open(expected);
}

RecordingReader::RecordingReader(std::span<const std::uint8_t> bytes, std::string name, std::optional<FileKind> expected)
    : name_(std::move(name)), memory_(bytes), from_memory_(true), size_(bytes.size()) {
    open(expected);
}

void RecordingReader::open(std::optional<FileKind> expected) {
    checkpoints_.push_back(0);
    std::array<std::uint8_t, kFileHeaderSize> header{};
    const std::size_t got = read_at(0, header.data(), header.size());
    // A damaged file header is not trusted at all (not even its version): it is damage like any other.
    has_file_header_ = got == header.size() && std::equal(kFileMagic.begin(), kFileMagic.end(), header.begin()) &&
                       crc32(std::span<const std::uint8_t>(header).first(12)) == get_u32(header.data() + 12);
    if (has_file_header_) {
        version_ = get_u16(header.data() + 8);
        if (version_ > kFormatVersion) {
            throw std::runtime_error("recording: " + name_ + " is format version " + std::to_string(version_) +
                                     ": this build reads version " + std::to_string(kFormatVersion));
        }
        const std::uint16_t kind = get_u16(header.data() + 10);
        if (kind != static_cast<std::uint16_t>(FileKind::Recording) && kind != static_cast<std::uint16_t>(FileKind::GroundTruth)) {
            throw std::runtime_error("recording: " + name_ + " names the file kind " + std::to_string(kind) +
                                     ", which this build does not know (1 = recording, 2 = ground-truth sidecar)");
        }
        kind_ = static_cast<FileKind>(kind);
        position_ = kFileHeaderSize;
    } else if (size_ > 0) {
        report_and_resync(DamageKind::MissingFileHeader, 0);
        // A cut inside the file header, or a damaged magic with records after it, is a damaged
        // recording; bytes with neither are some other file, and an empty result would hide that.
        const std::size_t magic_bytes = std::min(got, kFileMagic.size());
        const bool magic_so_far =
            std::equal(kFileMagic.begin(), kFileMagic.begin() + static_cast<std::ptrdiff_t>(magic_bytes), header.begin());
        if (position_ >= size_ && !magic_so_far) {
            throw std::runtime_error("recording: " + name_ +
                                     " is not an SLV recording: no header magic (\"SLVREC\") and "
                                     "no valid record in its " +
                                     std::to_string(size_) +
                                     " bytes; give a .slvrec recording (or a .slvgt sidecar where one is asked for)");
        }
    }
    if (expected && has_file_header_ && kind_ != *expected) {
        throw std::runtime_error("recording: " + name_ +
                                 (kind_ == FileKind::GroundTruth
                                      ? " is a ground-truth sidecar (file kind 2), not a recording: give the .slvrec file beside it"
                                      : " is a recording (file kind 1), not a ground-truth sidecar: give the .slvgt file beside it"));
    }
}

std::size_t RecordingReader::read_at(std::uint64_t offset, std::uint8_t* into, std::size_t count) {
    if (offset >= size_ || count == 0) return 0;  // (an empty payload's data() may be null)
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count, size_ - offset));
    std::size_t got = n;
    if (from_memory_) {
        std::memcpy(into, memory_.data() + offset, n);
    } else {
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(offset));
        in_.read(reinterpret_cast<char*>(into), static_cast<std::streamsize>(n));
        got = static_cast<std::size_t>(in_.gcount());
    }
    bytes_read_ += got;
    return got;
}

std::optional<std::uint64_t> RecordingReader::find_next_header(std::uint64_t from) {
    while (from + kRecordHeaderSize <= size_) {
        // The window must hold a whole header at `from`; else it is refilled from there (the
        // bytes of the previous window are not fetched again, but for a header's size less one).
        if (from < scan_base_ || from + kRecordHeaderSize > scan_base_ + scan_size_) {
            scan_.resize(kScanChunk);
            scan_base_ = from;
            scan_size_ = read_at(from, scan_.data(), scan_.size());
            if (scan_size_ < kRecordHeaderSize) return std::nullopt;
        }
        const std::uint8_t* const window = scan_.data();
        const std::uint8_t* const last = window + (scan_size_ - kRecordHeaderSize);  // last candidate start
        for (const std::uint8_t* p = window + (from - scan_base_); p <= last; ++p) {
            p = static_cast<const std::uint8_t*>(std::memchr(p, kRecordSync[0], static_cast<std::size_t>(last - p) + 1));
            if (p == nullptr) break;
            if (check_record_header(std::span<const std::uint8_t, kRecordHeaderSize>(p, kRecordHeaderSize)) ==
                HeaderCheck::Valid) {
                return scan_base_ + static_cast<std::uint64_t>(p - window);
            }
        }
        from = scan_base_ + (scan_size_ - kRecordHeaderSize) + 1;
    }
    return std::nullopt;
}

void RecordingReader::report_and_resync(DamageKind kind, std::uint64_t damaged_at) {
    const std::optional<std::uint64_t> next_header = find_next_header(damaged_at + 1);
    const std::uint64_t resume = next_header.value_or(size_);
    damage_.push_back({damaged_at, resume - damaged_at, kind});
    position_ = resume;
}

void RecordingReader::restart_pass(std::uint64_t at) {
    pass_base_ = at;
    pass_end_ = at;
    pass_register_ = 0;
    checkpoints_.assign(1, 0);
    checkpoint_first_ = 0;
}

void RecordingReader::feed_pass(std::span<const std::uint8_t> bytes) {
    while (!bytes.empty()) {
        const std::uint64_t next_mark = ((pass_end_ - pass_base_) / kCheckpointSpacing + 1) * kCheckpointSpacing + pass_base_;
        const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(bytes.size(), next_mark - pass_end_));
        pass_register_ = crc32_register_update(pass_register_, bytes.first(take));
        pass_end_ += take;
        bytes = bytes.subspan(take);
        if (pass_end_ == next_mark) checkpoints_.push_back(pass_register_);
    }
}

void RecordingReader::advance_pass(std::uint64_t to) {
    pass_buffer_.resize(kPassChunk);
    while (pass_end_ < to) {
        const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(kPassChunk, to - pass_end_));
        const std::size_t got = read_at(pass_end_, pass_buffer_.data(), want);
        if (got == 0) return;
        feed_pass(std::span<const std::uint8_t>(pass_buffer_).first(got));
    }
}

std::uint32_t RecordingReader::register_at(std::uint64_t offset) {
    if (offset == pass_end_) return pass_register_;
    const std::uint64_t index = (offset - pass_base_) / kCheckpointSpacing;
    const std::uint64_t mark = pass_base_ + index * kCheckpointSpacing;
    std::array<std::uint8_t, kCheckpointSpacing> between{};
    const std::size_t count = static_cast<std::size_t>(offset - mark);
    const std::size_t got = read_at(mark, between.data(), count);
    return crc32_register_update(checkpoints_[static_cast<std::size_t>(index - checkpoint_first_)],
                                 std::span<const std::uint8_t>(between).first(got));
}

void RecordingReader::drop_checkpoints_before(std::uint64_t offset) {
    if (offset < pass_base_) return;
    const std::uint64_t keep_from = (offset - pass_base_) / kCheckpointSpacing;
    while (checkpoint_first_ < keep_from && checkpoints_.size() > 1) {
        checkpoints_.pop_front();
        ++checkpoint_first_;
    }
}

std::optional<Record> RecordingReader::next() {
    while (position_ < size_) {
        const std::uint64_t at = position_;
        drop_checkpoints_before(at);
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
        const std::uint64_t payload_end = at + kRecordHeaderSize + std::uint64_t{header.length};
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
        record.source = name_;
        std::array<std::uint8_t, kRecordTrailerSize> trailer{};
        bool read_ok = true;
        bool crc_ok = false;
        if (at >= pass_end_) {
            // The usual case, records back to back: read the record once, and let the pass follow.
            restart_pass(at);
            record.payload.resize(header.length);  // bounded by kMaxPayloadBytes and the file (checked above)
            read_ok = read_at(at + kRecordHeaderSize, record.payload.data(), header.length) == header.length &&
                      read_at(payload_end, trailer.data(), trailer.size()) == trailer.size();
            feed_pass(header_bytes);
            feed_pass(record.payload);
            feed_pass(trailer);
            Crc32 crc;
            crc.update(header_bytes);
            crc.update(record.payload);
            crc_ok = read_ok && crc.value() == get_u32(trailer.data());
        } else {
            // A candidate inside bytes the pass has already read (the record before it failed):
            // its CRC from the register at both ends, its payload read only if that CRC is right.
            advance_pass(payload_end);
            read_ok = pass_end_ >= payload_end && read_at(payload_end, trailer.data(), trailer.size()) == trailer.size();
            crc_ok = read_ok && crc32_between(register_at(at), register_at(payload_end), payload_end - at) == get_u32(trailer.data());
            if (crc_ok) {
                record.payload.resize(header.length);
                read_ok = read_at(at + kRecordHeaderSize, record.payload.data(), header.length) == header.length;
                crc_ok = read_ok;
            }
        }
        if (!crc_ok) {
            // Resync from the next byte, not from the claimed end: the damage may be anywhere.
            report_and_resync(read_ok ? DamageKind::PayloadCrcMismatch : DamageKind::TruncatedRecord, at);
            continue;
        }
        position_ = at + record_size;
        if (record.is(RecordType::End)) {
            if (record.payload.size() < kEndPayloadSize) {
                // Intact but malformed: damage like any other, not the end of the job.
                damage_.push_back({at, record_size, DamageKind::MalformedEnd});
                continue;
            }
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
