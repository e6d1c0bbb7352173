#pragma once
// The frame loop's packet output (docs/firmware.md): per frame the feature packet and, while
// profiles are streamed, laser 1's and laser 2's profile packets, encoded with the shared protocol
// code (shared/protocol) into an output queue that service() drains into the board's link. A
// frame's packets go into the queue whole or not at all: if they do not fit, the frame is
// refused (the loop counts it dropped, SinkRefused) and the queue is as before, so the link never
// carries part of a packet. Every packet (data and replies) takes the next sequence number.
// Every `telemetry_every_frames` emitted frames a telemetry packet from the loop's counters follows.
//
// Holds the queue and an encoding buffer (about 31 KiB): make it static.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "frame_loop.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/protocol/telemetry_packet.hpp"

namespace slv::firmware {

struct PacketSinkSettings {
    bool features = true;                       // feature packets on (off: frames are emitted without packets)
    bool profiles = true;                       // both profile packets after each feature packet
    std::uint32_t telemetry_every_frames = 90;  // a telemetry packet every N emitted frames; 0: none
    // Most bytes a frame's feature and profile packets may take on the link; a frame whose profiles
    // would pass it goes out with its feature packet alone (counted). Default: half a USB
    // full-speed bulk pipe (19 x 64 B a millisecond, docs/protocol.md) at 90 frames/s,
    // 608,000 / 90 = 6,755 B. A profile of many short runs can take 20 KiB. 0: no limit.
    std::uint32_t frame_budget_bytes = 6755;
};

struct PacketSinkCounters {
    std::uint32_t packets_queued = 0;
    std::uint32_t frames_refused = 0;     // a frame's packets did not fit the queue
    std::uint32_t profiles_over_budget = 0;  // frames sent without profiles: over frame_budget_bytes
    std::uint32_t packets_refused = 0;    // single packets (telemetry, replies) that did not fit
    std::uint32_t link_short_writes = 0;  // service() calls in which the link took less than offered
    std::uint32_t encode_failures = 0;    // a payload the encoder refused (a bug: never expected)
};

class PacketSink final : public FrameSink {
public:
    // Room for a frame's worst case: a feature packet, two full profiles and a telemetry packet.
    static constexpr std::size_t kQueueBytes = 3 * protocol::kFrameOverhead + 100 + 2 * protocol::kMaxFrameSize + 160;

    PacketSink(board::Link& link, board::Clock& clock) : link_(link), clock_(clock) {}

    // The loop whose counters and settings telemetry reports, and the command parser whose
    // counters it carries (either may be nullptr: those fields are then 0).
    void attach(const FrameLoop* loop, const protocol::ParserCounters* rx) {
        loop_ = loop;
        rx_ = rx;
    }
    void set(const PacketSinkSettings& settings) { settings_ = settings; }
    [[nodiscard]] const PacketSinkSettings& settings() const { return settings_; }

    bool emit(const FrameReport& report) override;

    // Queues one packet whole (a reply, a telemetry packet); false if it does not fit (counted).
    bool send(std::uint8_t type, std::span<const std::uint8_t> payload);
    // Queues a telemetry packet of the attached loop's counters now.
    bool send_telemetry();

    // Hands queued bytes to the link as far as it takes them; call often.
    void service();
    [[nodiscard]] std::size_t queued() const { return tail_ - head_; }
    [[nodiscard]] const PacketSinkCounters& counters() const { return counters_; }
    [[nodiscard]] std::uint32_t next_sequence() const { return next_sequence_; }

private:
    // Encodes one frame at the queue's tail; false (and nothing kept) if it does not fit.
    bool queue_frame(std::uint8_t type, std::span<const std::uint8_t> payload);
    void compact();
    [[nodiscard]] protocol::TelemetryPacket telemetry_packet();

    board::Link& link_;
    board::Clock& clock_;
    const FrameLoop* loop_ = nullptr;
    const protocol::ParserCounters* rx_ = nullptr;
    PacketSinkSettings settings_{};
    PacketSinkCounters counters_{};
    std::uint32_t next_sequence_ = 0;
    std::uint32_t frames_since_telemetry_ = 0;
    std::size_t head_ = 0;  // first queued byte not yet taken by the link
    std::size_t tail_ = 0;
    std::array<std::uint8_t, kQueueBytes> queue_{};
    std::array<std::uint8_t, protocol::kMaxPayloadSize> payload_{};
};

}  // namespace slv::firmware
