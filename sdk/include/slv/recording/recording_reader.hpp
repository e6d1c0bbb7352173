#pragma once
// Reads a recording or a ground-truth sidecar record by record, streaming (one record in memory at
// a time, never more than kMaxPayloadBytes). Damage (a cut, a bad CRC, garbage) is reported with
// its byte offset; the reader then scans for the next valid record header and goes on, so the
// rest of the file stays readable. Records of unknown types are returned as they are: callers
// skip what they do not know.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "slv/recording/records.hpp"

namespace slv::recording {

enum class DamageKind {
    MissingFileHeader,    // the file does not start with a recording's header
    Garbage,              // bytes that are no record (no sync word, or the header's CRC fails)
    LengthTooLarge,       // a header claims a payload above kMaxPayloadBytes
    TruncatedRecord,      // the file ends (or was cut) inside a record
    PayloadCrcMismatch,   // the record's CRC does not match its bytes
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
    // Throws std::runtime_error if the file cannot be opened, or if its header names a format
    // version newer than this build reads. Anything else is reported as damage.
    explicit RecordingReader(const std::filesystem::path& path);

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

private:
    std::size_t read_at(std::uint64_t offset, std::uint8_t* into, std::size_t count);
    // The offset of the next valid record header at or after `from`, if any.
    [[nodiscard]] std::optional<std::uint64_t> find_next_header(std::uint64_t from);
    void report_and_resync(DamageKind kind, std::uint64_t damaged_at);

    std::filesystem::path path_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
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
