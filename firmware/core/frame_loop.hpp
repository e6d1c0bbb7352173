#pragma once
// The portable frame loop: frame in -> stripe extraction -> features (eq. 7 check, eq. 5 pose)
// -> the sink (where the packets go), with stage timing from the board's clock, overrun
// detection and the watchdog, all counted in TelemetryCounters. Board-independent: it sees only
// board::Board. Commands in: the link's received bytes go to a CommandInput.
//
// Holds the extractor (about 150 KiB), both sheet tables and their load buffer: make it static.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "../board/board.hpp"
#include "frame_extraction.hpp"
#include "loop_settings.hpp"
#include "slv/features/feature_check.hpp"
#include "slv/features/pipe_pose.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "telemetry.hpp"

namespace slv::firmware {

// Everything known about one frame when it is emitted; valid during FrameSink::emit only.
struct FrameReport {
    const board::FrameInfo& frame;
    const stripe::FrameResult& result;
    // Eq. 7 on the eq. 8 centroid; checked is false when the frame had no features.
    bool checked;
    features::FeatureCheckResult check;
    // Eq. 5 from the boundary points through the compact tables (camera frame, mm Q15.16);
    // pose_present is false without features or tables, or when a point has no 3D position.
    bool pose_present;
    features::PipePoseResult pose;
    std::array<std::uint32_t, kStageCount> stage_us;  // this frame's stage times (Emit: so far 0)
    protocol::LineMode line_mode = protocol::LineMode::WholeFrame;  // how the result was made
};

// Where a frame's output goes: the protocol's packet encoder plugs in here.
class FrameSink {
public:
    // False if it cannot take the frame now (the link is full): the frame counts as dropped.
    virtual bool emit(const FrameReport& report) = 0;

protected:
    ~FrameSink() = default;
};

// Where the link's received bytes go: the protocol's command parser and dispatcher plug in here.
class CommandInput {
public:
    virtual void receive(std::span<const std::uint8_t> bytes) = 0;

protected:
    ~CommandInput() = default;
};

enum class StepResult : std::uint8_t {
    Frame,        // a frame went through the loop (emitted or dropped)
    Idle,         // no frame was ready
    EndOfStream,  // the camera has no more frames
};

class FrameLoop {
public:
    // The largest stored compact table (header and a full node grid).
    static constexpr std::size_t kTableBytes =
        triangulation::kCompactTableHeaderBytes + triangulation::kMaxCompactNodes * triangulation::kCompactNodeBytes;

    // `extraction`: whole frames (WholeFrameExtraction) or line streaming (LineExtraction).
    FrameLoop(board::Board& board, FrameExtraction& extraction, FrameSink& sink, CommandInput* commands);

    // Validates the settings (the refusal names the field; the previous settings stay), reads both
    // tables from the board's storage and configures the extraction. The tables' state goes to
    // telemetry. Refused tables leave the loop unconfigured: its frames are dropped, counted.
    stripe::SettingsCheck configure(const LoopSettings& settings);

    // Starts the board's watchdog with the settings' timeout; step() kicks it. On expiry the
    // watchdog's interrupt counts it in telemetry, then calls `report` (if given) with the counters.
    using ExpiryReport = void (*)(const TelemetryCounters& counters);
    void start_watchdog(ExpiryReport report = nullptr);

    // One pass: services the link, hands received bytes to the command input, kicks the watchdog
    // and, if the camera has a frame, runs it through every stage.
    StepResult step();

    // A test's stall: busy-waits `stall_us` inside `stage` of the frame with camera sequence number
    // `sequence` (an injected overrun, or with a stall beyond the watchdog timeout a stuck loop).
    void inject_stall(Stage stage, std::uint32_t sequence, std::uint32_t stall_us);

    // Counts a watchdog expiry (the board's expiry hook calls it, from its interrupt).
    void note_watchdog_expiry();

    // Laser `laser`'s (0, 1) table in use (all zero when none is loaded).
    [[nodiscard]] const triangulation::CompactSheetTable& table(int laser) const { return tables_[laser == 0 ? 0u : 1u]; }
    // The table a command's upload commits into (DeviceState::tables); after a commit, call
    // adopt_table(): it stores the table on the board and reconfigures from storage.
    [[nodiscard]] triangulation::CompactSheetTable* table_for_upload(int laser) { return &tables_[laser == 0 ? 0u : 1u]; }
    // Writes laser `laser`'s table in use to the board's table storage (its stored byte form) and
    // reconfigures with the settings in use, which reads both tables back (their state to telemetry).
    stripe::SettingsCheck adopt_table(int laser);

    [[nodiscard]] const TelemetryCounters& telemetry() const { return telemetry_; }
    [[nodiscard]] const LoopSettings& settings() const { return settings_; }
    [[nodiscard]] bool configured() const { return configured_; }

private:
    void load_table(int laser);
    void poll_link();
    void stall_if_injected(Stage stage, std::uint32_t sequence);
    void record_stage(Stage stage, std::uint64_t start_us, std::uint64_t end_us, std::array<std::uint32_t, kStageCount>& out);
    void drop(DropReason reason, std::uint32_t count = 1);
    bool compute_pose(const stripe::FrameResult& result, features::PipePoseResult& pose);

    board::Board& board_;
    FrameSink& sink_;
    CommandInput* commands_;
    LoopSettings settings_{};
    bool configured_ = false;
    bool have_sequence_ = false;
    std::uint32_t next_sequence_ = 0;  // the camera sequence number expected next
    TelemetryCounters telemetry_{};
    features::FeatureCheck feature_check_{};
    ExpiryReport expiry_report_ = nullptr;
    std::int8_t stall_stage_ = -1;
    std::uint32_t stall_sequence_ = 0;
    std::uint32_t stall_us_ = 0;
    // The big members last; all zero bytes until used, so that a static loop stays in .bss.
    FrameExtraction& extraction_;
    std::array<triangulation::CompactSheetTable, 2> tables_;
    std::array<std::uint8_t, kTableBytes> table_bytes_{};
};

}  // namespace slv::firmware
