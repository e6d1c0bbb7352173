#pragma once
// The host's decoder of the device's byte stream (docs/protocol.md, "The SDK's decoder"): bytes
// in any chunking -> the shared PacketParser (it rescans after garbage) -> typed records of the
// feature, profile, telemetry and reply packets. Time-sync replies whose sending the caller noted
// feed a DeviceClockMapper; once it is locked, device times (exposures, telemetry) are mapped to
// the host's clock. Everything that is not a good packet is counted, never silently dropped.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include "slv/clock/device_clock_mapper.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/telemetry_packet.hpp"

namespace slv::device {

struct FeatureRecord {
    protocol::FrameHeader header;
    protocol::FeaturePacket packet;
    std::optional<std::int64_t> exposure_host_us;  // exposure start on the host clock; empty while the clock is not locked
};
struct ProfileRecord {
    protocol::FrameHeader header;
    protocol::ProfilePacket packet;
};
struct TelemetryRecord {
    protocol::FrameHeader header;
    protocol::TelemetryPacket packet;
    std::optional<std::int64_t> device_time_host_us;  // its device_time_us on the host clock, once locked
};
struct ReplyRecord {
    protocol::FrameHeader header;
    protocol::Reply reply;
    // A time-sync reply to a sending noted with time_sync_sent(): what the clock mapper made of it.
    std::optional<clock::SyncResult> sync;
};
using Record = std::variant<FeatureRecord, ProfileRecord, TelemetryRecord, ReplyRecord>;

struct DecoderCounters {
    std::uint64_t bytes_in = 0;
    std::uint64_t bytes_skipped = 0;     // not part of any accepted frame (the parser's count)
    std::uint64_t packets_rejected = 0;  // framing: bad version, length over the maximum, bad CRC, truncated
    std::array<std::uint64_t, protocol::kRejectReasonCount> rejected_for{};  // by protocol::RejectReason
    std::uint64_t payloads_refused = 0;                                      // good frames whose payload did not decode (records: none)
    std::uint64_t unknown_types = 0;  // good frames of a type this decoder does not read (a newer device's)
    std::uint64_t features = 0;
    std::uint64_t profiles = 0;
    std::uint64_t telemetry = 0;
    std::uint64_t replies = 0;
    std::uint64_t sync_unmatched = 0;  // time-sync replies whose host sequence was not noted as sent
};

// Why the last refused payload was refused (payloads_refused counts them).
struct PayloadRefusal {
    std::uint8_t packet_type = 0;
    std::uint32_t sequence = 0;
    const char* what = nullptr;   // describe() of the decoder's status / problem
    const char* field = nullptr;  // the field at fault, when the decoder names one
};

class StreamDecoder {
public:
    static constexpr std::size_t kMaxPendingSyncs = 64;

    explicit StreamDecoder(clock::ClockMapperConfig clock_config = {});

    // A time-sync command with `host_sequence` was sent at `host_send_us` (host clock): its reply
    // becomes a clock exchange. Of the syncs not answered yet, the kMaxPendingSyncs with the
    // highest host sequences are kept.
    void time_sync_sent(std::uint32_t host_sequence, std::int64_t host_send_us);

    // Bytes as they arrived, at `host_receive_us` (the host clock when the read returned).
    void feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_us);
    // The stream ended: a frame begun but not complete is counted as truncated.
    void finish();

    // The records decoded since the last call, in stream order.
    [[nodiscard]] std::vector<Record> take();

    [[nodiscard]] const DecoderCounters& counters() const { return counters_; }
    [[nodiscard]] const std::optional<PayloadRefusal>& last_refusal() const { return last_refusal_; }
    [[nodiscard]] const clock::DeviceClockMapper& clock() const { return mapper_; }

private:
    void accept(const protocol::Packet& packet, std::int64_t host_receive_us);
    void refuse(const protocol::FrameHeader& header, const char* what, const char* field);
    void update_parser_counters();

    std::unique_ptr<protocol::PacketParser> parser_;  // 20 KiB of buffer: on the heap
    clock::DeviceClockMapper mapper_;
    std::map<std::uint32_t, std::int64_t> pending_sync_;  // host sequence -> host send time
    std::vector<Record> records_;
    DecoderCounters counters_{};
    std::optional<PayloadRefusal> last_refusal_;
    std::int64_t last_receive_us_ = 0;  // finish()'s frames arrived with the last bytes
};

}  // namespace slv::device
