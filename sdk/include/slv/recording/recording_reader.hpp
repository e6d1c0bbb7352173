#pragma once
// Reads a recording or a ground-truth sidecar record by record, streaming (one record in memory at
// a time, never more than kMaxPayloadBytes). Damage (a cut, a bad CRC, garbage) is reported with
// its byte offset; the reader then scans for the next valid record header and goes on, so the
// rest of the file stays readable. Records of unknown types are returned as they are: callers
// skip what they do not know. The work is linear in the file's size whatever the damage: a
// candidate record whose CRC fails is not read again for the candidates inside it (their CRCs
// come from register checkpoints of one forward pass, crc32_between).
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slv/recording/records.hpp"

namespace slv::recording {

enum class DamageKind {
    MissingFileHeader,   // the file does not start with a recording's header
    Garbage,             // bytes that are no record (no sync word, or the header's CRC fails)
    LengthTooLarge,      // a header claims a payload above kMaxPayloadBytes
    TruncatedRecord,     // the file ends (or was cut) inside a record
    PayloadCrcMismatch,  // the record's CRC does not match its bytes
    MalformedEnd,        // an End record (CRC intact) whose payload is shorter than its 40 bytes
};

[[nodiscard]] const char* to_string(DamageKind kind);

struct Damage {
    std::uint64_t offset = 0;         // where the damaged bytes start
    std::uint64_t bytes_skipped = 0;  // up to the next valid record (or the end of the file)
    DamageKind kind = DamageKind::Garbage;
    [[nodiscard]] std::string describe() const;
};

class RecordingReader {
public:
    // Throws std::runtime_error (naming the file) if the file cannot be opened; if it is no SLV
    // file at all (no file header magic and no valid record anywhere); if its header names a format
    // version newer than this build reads, or a kind this build does not know; or if `expected` is
    // given and the file is of the other kind (a sidecar where a recording belongs, or the reverse).
    // Anything else is reported as damage.
    explicit RecordingReader(const std::filesystem::path& path, std::optional<FileKind> expected = std::nullopt);
    // The same on bytes in memory (fuzzing, tests); `bytes` must outlive the reader, `name` stands
    // for the file name in messages.
    RecordingReader(std::span<const std::uint8_t> bytes, std::string name, std::optional<FileKind> expected = std::nullopt);

    // The next intact record (End included), or empty at the end of the file.
    [[nodiscard]] std::optional<Record> next();

    [[nodiscard]] bool has_file_header() const { return has_file_header_; }
    [[nodiscard]] FileKind kind() const { return kind_; }
    [[nodiscard]] std::uint16_t format_version() const { return version_; }
    [[nodiscard]] const std::vector<Damage>& damage() const { return damage_; }
    [[nodiscard]] const std::optional<EndSummary>& end() const { return end_; }
    // Meaningful once next() returned empty: the End record was read, the records before it are
    // as many as it counts, and nothing was damaged.
    [[nodiscard]] bool complete() const;
    [[nodiscard]] std::uint64_t records_read() const { return records_read_; }
    // Bytes fetched from the file (or the buffer) so far, every re-read included: at most a small
    // multiple of the file's size whatever the damage (the host tests hold it to that).
    [[nodiscard]] std::uint64_t bytes_read() const { return bytes_read_; }

private:
    void open(std::optional<FileKind> expected);
    std::size_t read_at(std::uint64_t offset, std::uint8_t* into, std::size_t count);
    // The offset of the next valid record header at or after `from`, if any.
    [[nodiscard]] std::optional<std::uint64_t> find_next_header(std::uint64_t from);
    void report_and_resync(DamageKind kind, std::uint64_t damaged_at);
    // The forward pass of the CRC register: feeds bytes at pass_end_, keeping checkpoints.
    void feed_pass(std::span<const std::uint8_t> bytes);
    void advance_pass(std::uint64_t to);
    void restart_pass(std::uint64_t at);
    [[nodiscard]] std::uint32_t register_at(std::uint64_t offset);
    void drop_checkpoints_before(std::uint64_t offset);

    std::string name_;
    std::ifstream in_;
    std::span<const std::uint8_t> memory_;
    bool from_memory_ = false;
    std::uint64_t size_ = 0;
    std::uint64_t bytes_read_ = 0;
    // The scan buffer of find_next_header: a window of the file, so that consecutive scans do not
    // read the same bytes again.
    std::vector<std::uint8_t> scan_;
    std::uint64_t scan_base_ = 0;
    std::size_t scan_size_ = 0;
    // The CRC register over bytes [pass_base_, pass_end_), and its values at pass_base_ + every
    // multiple of kCheckpointSpacing from checkpoint_first_ on (those before position_ are dropped).
    std::vector<std::uint8_t> pass_buffer_;
    std::uint64_t pass_base_ = 0;
    std::uint64_t pass_end_ = 0;
    std::uint32_t pass_register_ = 0;
    std::deque<std::uint32_t> checkpoints_;
    std::uint64_t checkpoint_first_ = 0;  // index (offset / spacing) of checkpoints_.front()
    std::uint64_t position_ = 0;
    bool has_file_header_ = false;
    FileKind kind_ = FileKind::Recording;
    std::uint16_t version_ = kFormatVersion;
    std::vector<Damage> damage_;
    std::optional<EndSummary> end_;
    std::uint64_t records_read_ = 0;      // intact records, End excluded
    std::uint64_t records_before_end_ = 0;
};

// Convenience: every intact record of a small file (tests, tools). Streaming users call next().
struct ReadResult {
    std::vector<Record> records;
    std::vector<Damage> damage;
    std::optional<EndSummary> end;
    bool complete = false;
};
[[nodiscard]] ReadResult read_all_records(const std::filesystem::path& path);

}  // namespace slv::recording
