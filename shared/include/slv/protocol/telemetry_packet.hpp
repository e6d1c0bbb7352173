#pragma once
// The telemetry packet (type 0x03): the device's health, sent about once a second. Payload,
// version 1 (little endian, 132 bytes):
//   offset size  field
//   0      8     device_time_us        u64  when the counters were read (device microseconds)
//   8      4     frames_seen           u32  frames the camera delivered
//   12     4     frames_extracted      u32  frames the extraction ran on
//   16     16    frames_dropped[4]     u32  per DropReason, in its order
//   32     48    stages[4]             per Stage, in its order: last_us u32, worst_us u32, overruns u32
//   80     4     loop_worst_us         u32  the longest frame loop (all stages)
//   84     4     frame_period_us       u32  the period a loop must finish in
//   88     4     stuck_loop_resets     u32  watchdog resets of a loop that stopped making progress
//   92     8     link_bytes_sent       u64
//   100    8     link_bytes_received   u64
//   108    4     link_retries          u32  writes the link refused and that were retried
//   112    4     link_rx_bytes_skipped u32  the device's command parser's counters
//   116    4     link_rx_rejected      u32  (all reasons)
//   120    12    tables[2]             per laser: state u8 (TableState), problem u8
//                                      (triangulation::CompactTableProblem, 0 unless Refused),
//                                      crc u32 (the table's CRC-32; 0 if none)
// Counters are totals since boot (they wrap as u32); times are microseconds.
#include <array>
#include <cstdint>
#include <span>

#include "slv/protocol/framing.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::protocol {

inline constexpr std::size_t kTelemetryPayloadSize = 132;

// Why a frame the camera delivered was not extracted or not sent.
enum class DropReason : std::uint8_t {
    NotConfigured,  // no accepted settings and tables: nothing to extract with
    LoopBehind,     // a frame arrived while the previous one was still being processed
    CameraError,    // the frame was incomplete or its size was wrong
    LinkFull,       // the packets did not fit the link's output queue
};
inline constexpr std::size_t kDropReasonCount = 4;

// The stages of the frame loop that are timed.
enum class Stage : std::uint8_t {
    Acquire,   // rows or frame in
    Extract,   // the stripe extraction
    Features,  // eq. 7, eq. 5 from the compact tables
    Send,      // encoding and writing the packets
};
inline constexpr std::size_t kStageCount = 4;

enum class TableState : std::uint8_t {
    None,     // nothing uploaded
    Loaded,   // uploaded and accepted
    Refused,  // an upload was refused (problem says why): no table in use
};

[[nodiscard]] const char* describe(DropReason reason);
[[nodiscard]] const char* describe(Stage stage);
[[nodiscard]] const char* describe(TableState state);

struct StageTime {
    std::uint32_t last_us = 0;
    std::uint32_t worst_us = 0;
    std::uint32_t overruns = 0;  // times the stage alone took longer than the frame period

    friend bool operator==(const StageTime&, const StageTime&) = default;
};

struct TableStatus {
    TableState state = TableState::None;
    triangulation::CompactTableProblem problem = triangulation::CompactTableProblem::None;
    std::uint32_t crc = 0;

    friend bool operator==(const TableStatus&, const TableStatus&) = default;
};

struct TelemetryPacket {
    std::uint64_t device_time_us = 0;
    std::uint32_t frames_seen = 0;
    std::uint32_t frames_extracted = 0;
    std::array<std::uint32_t, kDropReasonCount> frames_dropped{};
    std::array<StageTime, kStageCount> stages{};
    std::uint32_t loop_worst_us = 0;
    std::uint32_t frame_period_us = 0;
    std::uint32_t stuck_loop_resets = 0;
    std::uint64_t link_bytes_sent = 0;
    std::uint64_t link_bytes_received = 0;
    std::uint32_t link_retries = 0;
    std::uint32_t link_rx_bytes_skipped = 0;
    std::uint32_t link_rx_rejected = 0;
    std::array<TableStatus, 2> tables{};

    friend bool operator==(const TelemetryPacket&, const TelemetryPacket&) = default;
};

// Refuses a table status whose state and problem disagree (field named).
[[nodiscard]] PayloadResult encode_telemetry_payload(const TelemetryPacket& packet, std::span<std::uint8_t> out);
[[nodiscard]] PayloadResult decode_telemetry_payload(std::span<const std::uint8_t> payload, TelemetryPacket& packet);

}  // namespace slv::protocol
