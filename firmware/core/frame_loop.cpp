#include "frame_loop.hpp"

#include <bit>

namespace slv::firmware {
namespace {

// An all-zero table (not the type's initialisers): a static loop keeps 2 x 32 KiB in .bss, not
// as an initialised copy in flash. Zero is "no cells": every lookup refuses it.
triangulation::CompactSheetTable zero_table() {
    return std::bit_cast<triangulation::CompactSheetTable>(std::array<std::uint8_t, sizeof(triangulation::CompactSheetTable)>{});
}

std::uint32_t elapsed_us(std::uint64_t start_us, std::uint64_t end_us) {
    const std::uint64_t d = end_us >= start_us ? end_us - start_us : 0;
    return d > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(d);
}

}  // namespace

FrameLoop::FrameLoop(board::Board& board, FrameExtraction& extraction, FrameSink& sink, CommandInput* commands)
    : board_(board), sink_(sink), commands_(commands), extraction_(extraction), tables_{zero_table(), zero_table()} {}

void FrameLoop::load_table(int laser) {
    TableState& state = telemetry_.tables[static_cast<std::size_t>(laser)];
    triangulation::CompactSheetTable& table = tables_[static_cast<std::size_t>(laser)];
    state.loaded = false;
    state.problem = triangulation::CompactTableProblem::None;
    std::size_t size = 0;
    state.storage = board_.tables.read_table(laser, table_bytes_, size);
    if (state.storage != board::StorageStatus::Ok) {
        table = zero_table();
        return;
    }
    state.problem = triangulation::load_table(table_bytes_.data(), size, table);  // clears the table on a refusal
    state.loaded = state.problem == triangulation::CompactTableProblem::None;
}

stripe::SettingsCheck FrameLoop::configure(const LoopSettings& settings) {
    const stripe::SettingsCheck check = validate(settings);
    if (!check.ok) {
        return check;
    }
    settings_ = settings;
    (void)feature_check_.configure(settings.feature_check);  // validated above
    feature_check_.reset();
    load_table(0);
    load_table(1);
    const stripe::SettingsCheck geometry = extraction_.configure(settings.extraction, stripe::SheetGeometry{{&tables_[0], &tables_[1]}});
    configured_ = geometry.ok;
    return geometry;
}

stripe::SettingsCheck FrameLoop::adopt_table(int laser) {
    const std::size_t l = laser == 0 ? 0u : 1u;
    const std::size_t size = triangulation::store_table(tables_[l], table_bytes_.data(), table_bytes_.size());
    if (size == 0 || board_.tables.write_table(static_cast<int>(l), std::span<const std::uint8_t>(table_bytes_.data(), size)) !=
                         board::StorageStatus::Ok) {
        telemetry_.tables[l].storage = board::StorageStatus::Error;
    }
    return configure(settings_);
}

void FrameLoop::note_watchdog_expiry() {
    ++telemetry_.watchdog_expiries;
    if (expiry_report_ != nullptr) {
        expiry_report_(telemetry_);
    }
}

void FrameLoop::start_watchdog(ExpiryReport report) {
    expiry_report_ = report;
    board_.watchdog.start(
        settings_.watchdog_timeout_us, [](void* self) { static_cast<FrameLoop*>(self)->note_watchdog_expiry(); }, this);
    telemetry_.watchdog_expiries += board_.watchdog.expiries();
}

void FrameLoop::inject_stall(Stage stage, std::uint32_t sequence, std::uint32_t stall_us) {
    stall_stage_ = static_cast<std::int8_t>(stage);
    stall_sequence_ = sequence;
    stall_us_ = stall_us;
}

void FrameLoop::stall_if_injected(Stage stage, std::uint32_t sequence) {
    if (stall_stage_ != static_cast<std::int8_t>(stage) || stall_sequence_ != sequence) {
        return;
    }
    const std::uint64_t until = board_.clock.now_us() + stall_us_;
    while (board_.clock.now_us() < until) {
    }
}

void FrameLoop::record_stage(Stage stage, std::uint64_t start_us, std::uint64_t end_us, std::array<std::uint32_t, kStageCount>& out) {
    const std::uint32_t us = elapsed_us(start_us, end_us);
    StageTime& t = telemetry_.stages[static_cast<std::size_t>(stage)];
    t.last_us = us;
    t.worst_us = us > t.worst_us ? us : t.worst_us;
    if (us > settings_.frame_period_us) {
        ++t.overruns;
    }
    out[static_cast<std::size_t>(stage)] = us;
}

void FrameLoop::drop(DropReason reason, std::uint32_t count) { telemetry_.dropped[static_cast<std::size_t>(reason)] += count; }

void FrameLoop::poll_link() {
    board_.link.service();
    const board::LinkCounters link = board_.link.counters();
    telemetry_.link_bytes_out = link.bytes_out;
    telemetry_.link_write_refused = link.write_refused;
    telemetry_.link_bytes_lost_in = link.bytes_lost_in;
    std::array<std::uint8_t, 64> bytes{};
    for (;;) {
        const std::size_t n = board_.link.read(bytes);
        if (n == 0) {
            break;
        }
        telemetry_.link_bytes_in += n;
        if (commands_ != nullptr) {
            commands_->receive(std::span<const std::uint8_t>(bytes.data(), n));
        }
    }
}

bool FrameLoop::compute_pose(const stripe::FrameResult& result, features::PipePoseResult& pose) {
    if (!telemetry_.tables[0].loaded || !telemetry_.tables[1].loaded) {
        return false;
    }
    const features::ImagePointQ8 points[4] = {result.boundary.p1l, result.boundary.p1r, result.boundary.p2l, result.boundary.p2r};
    features::Point3Q16 world[4]{};
    for (std::size_t i = 0; i < 4; ++i) {
        const triangulation::CompactSheetTable& table = tables_[i < 2 ? 0 : 1];
        if (triangulation::lookup_point(table, points[i].u_q8, points[i].v_q8, world[i]) != triangulation::CompactLookupStatus::Ok) {
            return false;
        }
    }
    pose = features::compute_pipe_pose(features::BoundaryPoints3D{world[0], world[1], world[2], world[3]});
    return pose.status != features::PipePoseStatus::CoordinateOutOfRange;
}

StepResult FrameLoop::step() {
    poll_link();
    board_.watchdog.kick();

    const std::uint64_t t0 = board_.clock.now_us();
    board::FrameInfo info{};
    const board::CameraStatus camera = extraction_.acquire(board_.camera, info);
    if (camera == board::CameraStatus::NotReady) {
        return StepResult::Idle;
    }
    if (camera == board::CameraStatus::EndOfStream) {
        return StepResult::EndOfStream;
    }
    ++telemetry_.frames_seen;
    // Frames the camera exposed since the last one we got: missed (the loop was busy).
    if (have_sequence_ && info.sequence != next_sequence_) {
        const std::uint32_t missed = info.sequence - next_sequence_;
        if (missed < 0x80000000u) {
            telemetry_.frames_seen += missed;
            drop(DropReason::Missed, missed);
        }
    }
    have_sequence_ = true;
    next_sequence_ = info.sequence + 1;
    if (camera == board::CameraStatus::Error) {
        feature_check_.mark_missing();
        drop(DropReason::CameraError);
        return StepResult::Frame;
    }

    std::array<std::uint32_t, kStageCount> stage_us{};
    stall_if_injected(Stage::Acquire, info.sequence);
    const std::uint64_t t1 = board_.clock.now_us();
    record_stage(Stage::Acquire, t0, t1, stage_us);

    protocol::LineMode line_mode = protocol::LineMode::WholeFrame;
    const stripe::FrameResult& result = extraction_.extract(line_mode);
    stall_if_injected(Stage::Extract, info.sequence);
    const std::uint64_t t2 = board_.clock.now_us();
    record_stage(Stage::Extract, t1, t2, stage_us);
    extraction_.release(board_.camera);
    board_.link.service();

    if (result.status == stripe::FrameStatus::FrameMismatch) {
        feature_check_.mark_missing();
        drop(DropReason::FrameMismatch);
        return StepResult::Frame;
    }
    if (result.status == stripe::FrameStatus::NotConfigured) {
        // Not extracted (no accepted settings and tables yet, e.g. before the host's upload at
        // connect): the frame still goes out as a feature packet whose status says NotConfigured
        // and whose 3D fields are absent, so the host sees every exposure. Dropped (as
        // NotConfigured) only if the sink cannot take it.
        feature_check_.mark_missing();
        const FrameReport report{info, result, false, {}, false, {}, stage_us, line_mode};
        if (sink_.emit(report)) {
            ++telemetry_.frames_emitted;
        } else {
            drop(DropReason::NotConfigured);
        }
        return StepResult::Frame;
    }
    ++telemetry_.frames_extracted;

    bool checked = false;
    features::FeatureCheckResult check{};
    bool pose_present = false;
    features::PipePoseResult pose{};
    if (result.status == stripe::FrameStatus::FeaturesFound) {
        ++telemetry_.frames_with_features;
        checked = true;
        check = feature_check_.check(result.boundary);
        pose_present = compute_pose(result, pose);
        telemetry_.frames_with_pose += pose_present ? 1u : 0u;
    } else {
        feature_check_.mark_missing();
    }
    stall_if_injected(Stage::Features, info.sequence);
    const std::uint64_t t3 = board_.clock.now_us();
    record_stage(Stage::Features, t2, t3, stage_us);

    const FrameReport report{info, result, checked, check, pose_present, pose, stage_us, line_mode};
    const bool emitted = sink_.emit(report);
    stall_if_injected(Stage::Emit, info.sequence);
    const std::uint64_t t4 = board_.clock.now_us();
    record_stage(Stage::Emit, t3, t4, stage_us);
    if (emitted) {
        ++telemetry_.frames_emitted;
    } else {
        drop(DropReason::SinkRefused);
    }

    telemetry_.loop_last_us = elapsed_us(t0, t4);
    telemetry_.loop_worst_us = telemetry_.loop_last_us > telemetry_.loop_worst_us ? telemetry_.loop_last_us : telemetry_.loop_worst_us;
    if (telemetry_.loop_last_us > settings_.frame_period_us) {
        ++telemetry_.frame_overruns;
    }
    return StepResult::Frame;
}

}  // namespace slv::firmware
