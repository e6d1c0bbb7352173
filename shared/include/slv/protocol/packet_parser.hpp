#pragma once
// Byte-wise parser of the protocol's frames (framing.hpp) with a fixed buffer. Unlike parsers that
// drop their buffer on a bad frame, after a bad version, a length over the maximum or a bad CRC it
// rescans the bytes it had already buffered from the byte after the false sync: garbage that
// happens to look like a header never costs the good packet behind it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/protocol/framing.hpp"

namespace slv::protocol {

enum class RejectReason : std::uint8_t {
    BadVersion,     // a sync followed by a version this parser does not read
    LengthOverMax,  // a sync followed by a payload length over kMaxPayloadSize
    BadCrc,         // a whole frame whose CRC-32 does not match
    Truncated,      // finish(): the stream ended inside a frame
};
inline constexpr std::size_t kRejectReasonCount = 4;

[[nodiscard]] const char* describe(RejectReason reason);

// One accepted packet; payload points into the parser's buffer, valid until the sink returns.
struct Packet {
    FrameHeader header;
    std::span<const std::uint8_t> payload;
};

struct ParserCounters {
    std::uint64_t bytes_skipped = 0;  // bytes not part of any accepted frame
    std::uint64_t packets_accepted = 0;
    std::array<std::uint64_t, kRejectReasonCount> rejected{};  // indexed by RejectReason

    [[nodiscard]] std::uint64_t rejected_for(RejectReason reason) const { return rejected[static_cast<std::size_t>(reason)]; }
};

class PacketParser {
public:
    // Feeds bytes; calls sink(const Packet&) for every frame accepted, in stream order.
    template <typename Sink>
    void feed(std::span<const std::uint8_t> bytes, Sink&& sink) {
        for (const std::uint8_t byte : bytes) {
            if (end_ == buffer_.size()) compact();
            buffer_[end_++] = byte;
            while (step()) sink(current_);
        }
    }

    // The stream has ended: a frame begun but not complete is rejected as Truncated and the bytes
    // after its sync are rescanned (complete frames among them are still accepted).
    template <typename Sink>
    void finish(Sink&& sink) {
        while (start_ < end_) {
            if (step()) {
                sink(current_);
            } else if (start_ < end_) {
                reject(RejectReason::Truncated);
            }
        }
    }

    void reset();
    [[nodiscard]] const ParserCounters& counters() const { return counters_; }
    [[nodiscard]] std::size_t buffered() const { return end_ - start_; }

private:
    // Consumes what the buffered bytes decide; true when a frame was accepted into current_
    // (call again: more may follow from the same bytes), false when more bytes are needed.
    bool step();
    void reject(RejectReason reason);  // drops the false sync byte: the rescan starts after it
    void skip(std::size_t count);
    void compact();

    // Twice a frame: the bytes kept are always less than one frame, so compaction is rare.
    std::array<std::uint8_t, 2 * kMaxFrameSize> buffer_{};
    std::size_t start_ = 0;  // first buffered byte not yet decided
    std::size_t end_ = 0;
    Packet current_{};
    ParserCounters counters_{};
};

}  // namespace slv::protocol
