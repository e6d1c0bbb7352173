#pragma once
// The device's receiver of a compact triangulation table (triangulation/compact_sheet_table.hpp,
// format 2) uploaded in chunks: begin (laser, total size, CRC-32 of the whole stored table), the
// chunks in order, each starting where the previous ended, then commit. Commit checks the CRC,
// loads the bytes with the table loader into a staging table and only then copies it over the
// laser's table in use: until a commit succeeds the previous table stays loaded and intact.
// Fixed buffers only (about 63 KiB: the stored bytes and the staging table): make it static.
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::protocol {

// The largest stored table: header and a full grid of nodes.
inline constexpr std::size_t kMaxTableBytes =
    triangulation::kCompactTableHeaderBytes + std::size_t{triangulation::kMaxCompactNodes} * triangulation::kCompactNodeBytes;

// What a begin, chunk or commit did; describe() says what is wrong.
enum class UploadStatus : std::uint8_t {
    Ok,
    NotStarted,       // a chunk or commit without a begin (or after the upload ended)
    BadLaser,         // laser not 0 or 1, or a commit for another laser than the begin's
    BadTotalSize,     // total size 0, below a table header or above kMaxTableBytes
    EmptyChunk,       // a chunk without bytes
    OutOfOrder,       // a chunk that starts past the bytes received so far (a gap)
    Overlap,          // a chunk that starts before the end of the bytes received so far
    Oversize,         // a chunk that runs past the total size of the begin
    Incomplete,       // commit before all the bytes of the begin arrived
    WrongCrc,         // the bytes received do not have the begin's CRC-32
    TableRefused,     // the table loader refused the bytes (table_problem() says why)
    WrongTableLaser,  // the table loads but is the other laser's
};

[[nodiscard]] const char* describe(UploadStatus status);

class TableReceiver {
public:
    // Starts an upload, abandoning any unfinished one (the tables in use are not touched).
    UploadStatus begin(std::uint8_t laser, std::uint32_t total_bytes, std::uint32_t crc32);
    // Takes the bytes at `offset`: a refused chunk changes nothing (the upload goes on).
    UploadStatus chunk(std::uint32_t offset, std::span<const std::uint8_t> bytes);
    // Checks and loads the upload; on Ok `tables[laser]` holds it. Commit ends the upload either
    // way except for Incomplete and NotStarted; `tables[laser]` changes only on Ok.
    UploadStatus commit(std::uint8_t laser, triangulation::CompactSheetTable* const tables[2]);

    [[nodiscard]] bool active() const { return active_; }
    [[nodiscard]] std::uint8_t laser() const { return laser_; }
    [[nodiscard]] std::uint32_t received() const { return received_; }
    [[nodiscard]] std::uint32_t total() const { return total_; }
    // Why the loader refused the last commit (None unless commit returned TableRefused).
    [[nodiscard]] triangulation::CompactTableProblem table_problem() const { return table_problem_; }

private:
    bool active_ = false;
    std::uint8_t laser_ = 0;
    std::uint32_t total_ = 0;
    std::uint32_t crc32_ = 0;
    std::uint32_t received_ = 0;
    triangulation::CompactTableProblem table_problem_ = triangulation::CompactTableProblem::None;
    std::uint8_t bytes_[kMaxTableBytes] = {};
    triangulation::CompactSheetTable staging_{};
};

}  // namespace slv::protocol
