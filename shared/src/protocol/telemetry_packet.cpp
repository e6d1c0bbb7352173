#include "slv/protocol/telemetry_packet.hpp"

#include "slv/protocol/byte_io.hpp"

namespace slv::protocol {

const char* describe(DropReason reason) {
    switch (reason) {
        case DropReason::NotConfigured: return "not configured (no accepted settings and tables)";
        case DropReason::LoopBehind: return "frame arrived while the previous one was being processed";
        case DropReason::CameraError: return "camera delivered an incomplete or wrong-size frame";
        case DropReason::LinkFull: return "link output queue full";
    }
    return "unknown drop reason";
}

const char* describe(Stage stage) {
    switch (stage) {
        case Stage::Acquire: return "acquire";
        case Stage::Extract: return "extract";
        case Stage::Features: return "features";
        case Stage::Send: return "send";
    }
    return "unknown stage";
}

const char* describe(TableState state) {
    switch (state) {
        case TableState::None: return "no table uploaded";
        case TableState::Loaded: return "table loaded";
        case TableState::Refused: return "table refused";
    }
    return "unknown table state";
}

namespace {

constexpr const char* kTableFields[2] = {"tables[0]", "tables[1]"};

// A table's state and problem must agree: a problem exactly when refused.
bool table_consistent(const TableStatus& t) {
    return (t.state == TableState::Refused) == (t.problem != triangulation::CompactTableProblem::None);
}

}  // namespace

PayloadResult encode_telemetry_payload(const TelemetryPacket& p, std::span<std::uint8_t> out) {
    for (std::size_t k = 0; k < 2; ++k) {
        if (p.tables[k].state > TableState::Refused || !table_consistent(p.tables[k])) {
            return {PayloadStatus::Inconsistent, kTableFields[k], 0};
        }
    }
    if (out.size() < kTelemetryPayloadSize) return {PayloadStatus::TooLarge, "telemetry payload", 0};
    ByteWriter w(out);
    w.u64(p.device_time_us);
    w.u32(p.frames_seen);
    w.u32(p.frames_extracted);
    for (const std::uint32_t n : p.frames_dropped) w.u32(n);
    for (const StageTime& s : p.stages) {
        w.u32(s.last_us);
        w.u32(s.worst_us);
        w.u32(s.overruns);
    }
    w.u32(p.loop_worst_us);
    w.u32(p.frame_period_us);
    w.u32(p.stuck_loop_resets);
    w.u64(p.link_bytes_sent);
    w.u64(p.link_bytes_received);
    w.u32(p.link_retries);
    w.u32(p.link_rx_bytes_skipped);
    w.u32(p.link_rx_rejected);
    for (const TableStatus& t : p.tables) {
        w.u8(static_cast<std::uint8_t>(t.state));
        w.u8(static_cast<std::uint8_t>(t.problem));
        w.u32(t.crc);
    }
    if (w.overflow()) return {PayloadStatus::TooLarge, "telemetry payload", 0};
    return {PayloadStatus::Ok, nullptr, w.size()};
}

PayloadResult decode_telemetry_payload(std::span<const std::uint8_t> payload, TelemetryPacket& p) {
    if (payload.size() < kTelemetryPayloadSize) return {PayloadStatus::TooShort, "telemetry payload", 0};
    ByteReader r(payload);
    TelemetryPacket d;
    d.device_time_us = r.u64();
    d.frames_seen = r.u32();
    d.frames_extracted = r.u32();
    for (std::uint32_t& n : d.frames_dropped) n = r.u32();
    for (StageTime& s : d.stages) {
        s.last_us = r.u32();
        s.worst_us = r.u32();
        s.overruns = r.u32();
    }
    d.loop_worst_us = r.u32();
    d.frame_period_us = r.u32();
    d.stuck_loop_resets = r.u32();
    d.link_bytes_sent = r.u64();
    d.link_bytes_received = r.u64();
    d.link_retries = r.u32();
    d.link_rx_bytes_skipped = r.u32();
    d.link_rx_rejected = r.u32();
    for (std::size_t k = 0; k < 2; ++k) {
        const std::uint8_t state = r.u8();
        const std::uint8_t problem = r.u8();
        d.tables[k].crc = r.u32();
        if (state > static_cast<std::uint8_t>(TableState::Refused) ||
            problem > static_cast<std::uint8_t>(triangulation::CompactTableProblem::BadChecksum)) {
            return {PayloadStatus::BadValue, kTableFields[k], 0};
        }
        d.tables[k].state = static_cast<TableState>(state);
        d.tables[k].problem = static_cast<triangulation::CompactTableProblem>(problem);
        if (!table_consistent(d.tables[k])) return {PayloadStatus::Inconsistent, kTableFields[k], 0};
    }
    p = d;
    return {PayloadStatus::Ok, nullptr, r.position()};
}

}  // namespace slv::protocol
