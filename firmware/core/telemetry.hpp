#pragma once
// The frame loop's telemetry counters: a plain struct, the payload the telemetry packet will carry
// (docs/firmware.md). Every frame the camera exposed is counted as seen, and ends either emitted
// or dropped for one reason: frames_seen == frames_emitted + the sum of dropped[].
#include <array>
#include <cstdint>

#include "../board/board.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::firmware {

// The loop's stages, in the order a frame goes through them.
enum class Stage : std::uint8_t {
    Acquire,   // the camera hands over a frame (on the board: wait for the frame's DMA)
    Extract,   // stripe extraction (shared/stripe)
    Features,  // eq. 7's check of the eq. 8 centroid, and eq. 5's pipe pose
    Emit,      // the frame's output handed to the sink (packets out)
};
inline constexpr int kStageCount = 4;
[[nodiscard]] const char* describe(Stage stage);

enum class DropReason : std::uint8_t {
    CameraError,    // the camera delivered a broken frame
    Missed,         // exposed while the loop was busy: the camera's sequence number jumped over it
    NotConfigured,  // no accepted settings and tables: not extracted, and the sink could not take its NotConfigured feature packet
    FrameMismatch,  // the frame is not the configured image size
    SinkRefused,    // extracted, but the output could not take it (link full)
};
inline constexpr int kDropReasonCount = 5;
[[nodiscard]] const char* describe(DropReason reason);

struct StageTime {
    std::uint32_t last_us = 0;   // this stage in the last frame that went through it
    std::uint32_t worst_us = 0;  // longest since boot
    std::uint32_t overruns = 0;  // frames in which this stage alone took longer than the frame period
};

// Per laser: where its compact sheet table stands.
struct TableState {
    board::StorageStatus storage = board::StorageStatus::Empty;                             // reading it from storage
    triangulation::CompactTableProblem problem = triangulation::CompactTableProblem::None;  // its check (if read)
    bool loaded = false;                                                                    // in use
};

struct TelemetryCounters {
    std::uint32_t frames_seen = 0;           // delivered by the camera, plus the ones it says were missed
    std::uint32_t frames_extracted = 0;      // the extraction ran on them (any FrameStatus but NotConfigured / FrameMismatch)
    std::uint32_t frames_with_features = 0;  // FrameStatus::FeaturesFound
    std::uint32_t frames_with_pose = 0;      // eq. 5 pose computed (both tables loaded, four 3D points)
    std::uint32_t frames_emitted = 0;        // handed to the sink
    std::array<std::uint32_t, kDropReasonCount> dropped{};
    std::array<StageTime, kStageCount> stages{};
    std::uint32_t loop_last_us = 0;  // acquire start to emit end, last frame
    std::uint32_t loop_worst_us = 0;
    std::uint32_t frame_overruns = 0;      // frames whose whole loop took longer than the frame period
    std::uint32_t watchdog_expiries = 0;   // stuck loop: the watchdog expired (this boot and before)
    std::uint64_t link_bytes_out = 0;      // sent by the link (its counters, at the last step)
    std::uint64_t link_bytes_in = 0;       // received and handed to the command input
    std::uint32_t link_write_refused = 0;  // bytes the link could not take for sending (its buffer was full)
    std::uint32_t link_bytes_lost_in = 0;  // received bytes the link lost (overrun, buffer full)
    std::array<TableState, 2> tables{};
};

[[nodiscard]] std::uint32_t total_dropped(const TelemetryCounters& counters);

}  // namespace slv::firmware
