#include "packet_sink.hpp"

#include <cstring>

#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/profile_packet.hpp"

namespace slv::firmware {
namespace {

// The loop's drop reasons in the telemetry packet's four (a wrong-size frame is a camera error).
protocol::DropReason packet_reason(DropReason reason) {
    switch (reason) {
        case DropReason::CameraError:
        case DropReason::FrameMismatch: return protocol::DropReason::CameraError;
        case DropReason::Missed: return protocol::DropReason::LoopBehind;
        case DropReason::NotConfigured: return protocol::DropReason::NotConfigured;
        case DropReason::SinkRefused: return protocol::DropReason::LinkFull;
    }
    return protocol::DropReason::CameraError;
}

protocol::TableStatus table_status(const TableState& state, std::uint32_t crc) {
    if (state.loaded) return {protocol::TableState::Loaded, triangulation::CompactTableProblem::None, crc};
    if (state.storage == board::StorageStatus::Ok && state.problem != triangulation::CompactTableProblem::None) {
        return {protocol::TableState::Refused, state.problem, 0};
    }
    return {};
}

}  // namespace

void PacketSink::compact() {
    if (head_ == 0) return;
    std::memmove(queue_.data(), queue_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
}

void PacketSink::service() {
    if (head_ < tail_) {
        const std::size_t offered = tail_ - head_;
        const std::size_t taken = link_.write(std::span<const std::uint8_t>(queue_.data() + head_, offered));
        head_ += taken;
        counters_.link_short_writes += taken < offered ? 1u : 0u;
    }
    if (head_ == tail_) head_ = tail_ = 0;
    link_.service();
}

bool PacketSink::queue_frame(std::uint8_t type, std::span<const std::uint8_t> payload) {
    const protocol::EncodeResult r =
        protocol::encode_frame(type, next_sequence_, payload, std::span<std::uint8_t>(queue_.data() + tail_, queue_.size() - tail_));
    if (r.error != protocol::FrameError::None) return false;
    tail_ += r.size;
    ++next_sequence_;
    ++counters_.packets_queued;
    return true;
}

bool PacketSink::send(std::uint8_t type, std::span<const std::uint8_t> payload) {
    service();
    compact();
    if (queue_frame(type, payload)) return true;
    ++counters_.packets_refused;
    return false;
}

protocol::TelemetryPacket PacketSink::telemetry_packet() {
    protocol::TelemetryPacket t;
    t.device_time_us = clock_.now_us();
    t.link_retries = counters_.link_short_writes;
    if (rx_ != nullptr) {
        t.link_rx_bytes_skipped = static_cast<std::uint32_t>(rx_->bytes_skipped);
        std::uint64_t rejected = 0;
        for (const std::uint64_t n : rx_->rejected) rejected += n;
        t.link_rx_rejected = static_cast<std::uint32_t>(rejected);
    }
    if (loop_ == nullptr) return t;
    const TelemetryCounters& c = loop_->telemetry();
    t.frames_seen = c.frames_seen;
    t.frames_extracted = c.frames_extracted;
    for (int r = 0; r < kDropReasonCount; ++r) {
        t.frames_dropped[static_cast<std::size_t>(packet_reason(static_cast<DropReason>(r)))] += c.dropped[static_cast<std::size_t>(r)];
    }
    static_assert(static_cast<std::size_t>(kStageCount) == protocol::kStageCount, "the loop's stages are the packet's");
    for (std::size_t s = 0; s < protocol::kStageCount; ++s) {
        t.stages[s] = {c.stages[s].last_us, c.stages[s].worst_us, c.stages[s].overruns};
    }
    t.loop_worst_us = c.loop_worst_us;
    t.frame_period_us = loop_->settings().frame_period_us;
    t.stuck_loop_resets = c.watchdog_expiries;
    t.link_bytes_sent = c.link_bytes_out;
    t.link_bytes_received = c.link_bytes_in;
    for (int laser = 0; laser < 2; ++laser) {
        t.tables[static_cast<std::size_t>(laser)] = table_status(c.tables[static_cast<std::size_t>(laser)], loop_->table(laser).checksum);
    }
    return t;
}

bool PacketSink::send_telemetry() {
    const protocol::TelemetryPacket t = telemetry_packet();
    const protocol::PayloadResult p = protocol::encode_telemetry_payload(t, payload_);
    if (p.status != protocol::PayloadStatus::Ok) {
        ++counters_.encode_failures;
        return false;
    }
    return send(static_cast<std::uint8_t>(protocol::PacketType::Telemetry), std::span<const std::uint8_t>(payload_.data(), p.size));
}

bool PacketSink::emit(const FrameReport& report) {
    service();
    compact();
    const std::size_t tail_before = tail_;
    const std::uint32_t sequence_before = next_sequence_;
    const std::uint32_t queued_before = counters_.packets_queued;
    bool ok = true;
    if (settings_.features) {
        const protocol::ExposureTime exposure{report.frame.exposure_start_us, report.frame.exposure_us};
        const protocol::FeaturePacket feature =
            protocol::make_feature_packet(report.frame.sequence, exposure, report.result, report.checked ? &report.check : nullptr,
                                          report.pose_present ? &report.pose : nullptr, report.line_mode);
        const protocol::PayloadResult f = protocol::encode_feature_payload(feature, payload_);
        ok = f.status == protocol::PayloadStatus::Ok;
        counters_.encode_failures += ok ? 0u : 1u;
        ok = ok &&
             queue_frame(static_cast<std::uint8_t>(protocol::PacketType::Feature), std::span<const std::uint8_t>(payload_.data(), f.size));
    }
    const std::size_t tail_features = tail_;
    const std::uint32_t sequence_features = next_sequence_;
    const std::uint32_t queued_features = counters_.packets_queued;
    for (std::uint8_t laser = 0; ok && settings_.profiles && laser < 2; ++laser) {
        const protocol::PayloadResult p =
            protocol::encode_profile_payload(report.frame.sequence, laser, report.result.stripes[laser], report.frame.width, payload_);
        ok = p.status == protocol::PayloadStatus::Ok;
        counters_.encode_failures += ok ? 0u : 1u;
        ok = ok &&
             queue_frame(static_cast<std::uint8_t>(protocol::PacketType::Profile), std::span<const std::uint8_t>(payload_.data(), p.size));
    }
    if (ok && settings_.frame_budget_bytes > 0 && tail_ - tail_before > settings_.frame_budget_bytes) {
        // Over the link's share: the profiles go, the feature packet stays (sequence numbers
        // stay contiguous: the profiles' numbers are taken back).
        tail_ = tail_features;
        next_sequence_ = sequence_features;
        counters_.packets_queued = queued_features;
        ++counters_.profiles_over_budget;
    }
    if (!ok) {
        // Nothing of this frame stays: the queue and the sequence numbers are as before.
        tail_ = tail_before;
        next_sequence_ = sequence_before;
        counters_.packets_queued = queued_before;
        ++counters_.frames_refused;
        return false;
    }
    if (settings_.telemetry_every_frames > 0 && ++frames_since_telemetry_ >= settings_.telemetry_every_frames) {
        // Late telemetry is retried after the next frame; it never costs a frame.
        if (send_telemetry()) frames_since_telemetry_ = 0;
    }
    service();
    return true;
}

}  // namespace slv::firmware
