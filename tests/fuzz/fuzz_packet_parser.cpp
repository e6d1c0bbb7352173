// libFuzzer target: the packet protocol's parser (shared/, the code both the host and the device
// run) fed arbitrary bytes in pieces, and every packet it accepts decoded by its type; a packet
// that decodes is encoded again and must decode to the same packet. An even first byte: the rest
// is the byte stream itself. An odd first byte: the rest is records (type u8, length u16, payload)
// that are framed with valid CRCs first, with a byte of garbage between them when a record's
// type byte says so, so that the fuzzer reaches the payload decoders behind the CRC.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/telemetry_packet.hpp"

using namespace slv::protocol;

namespace {

void check(bool ok) {
    if (!ok) __builtin_trap();
}

std::vector<std::uint8_t> frame_records(std::span<const std::uint8_t> in) {
    std::vector<std::uint8_t> stream;
    std::vector<std::uint8_t> frame(kMaxFrameSize);
    std::size_t at = 0;
    std::uint32_t sequence = 0;
    while (at + 3 <= in.size()) {
        const std::uint8_t type_byte = in[at];
        std::size_t length = (in[at + 1] | (in[at + 2] << 8)) % (kMaxPayloadSize + 1);
        at += 3;
        length = std::min(length, in.size() - at);
        const EncodeResult r = encode_frame(type_byte & 0x7F, sequence++, in.subspan(at, length), frame);
        check(r.error == FrameError::None);
        stream.insert(stream.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(r.size));
        if ((type_byte & 0x80) != 0) stream.push_back(0xA5);  // a false sync between frames
        at += length;
    }
    return stream;
}

void decode(const Packet& packet, ProfilePacket& profile, ProfilePacket& again, std::vector<std::uint8_t>& bytes) {
    switch (static_cast<PacketType>(packet.header.type)) {
        case PacketType::Feature: {
            FeaturePacket f;
            const PayloadResult r = decode_feature_payload(packet.payload, f);
            (void)describe(r.status);
            if (r.status != PayloadStatus::Ok) return;
            const PayloadResult e = encode_feature_payload(f, bytes);
            check(e.status == PayloadStatus::Ok);
            FeaturePacket g;
            check(decode_feature_payload(std::span(bytes).first(e.size), g).status == PayloadStatus::Ok && g == f);
            return;
        }
        case PacketType::Profile: {
            const PayloadResult r = decode_profile_payload(packet.payload, profile);
            if (r.status != PayloadStatus::Ok) return;
            const PayloadResult e = encode_profile_payload(profile, bytes);
            check(e.status == PayloadStatus::Ok);
            check(decode_profile_payload(std::span(bytes).first(e.size), again).status == PayloadStatus::Ok && again == profile);
            return;
        }
        case PacketType::Telemetry: {
            TelemetryPacket t;
            if (decode_telemetry_payload(packet.payload, t).status != PayloadStatus::Ok) return;
            const PayloadResult e = encode_telemetry_payload(t, bytes);
            check(e.status == PayloadStatus::Ok);
            TelemetryPacket u;
            check(decode_telemetry_payload(std::span(bytes).first(e.size), u).status == PayloadStatus::Ok && u == t);
            return;
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static PacketParser parser;  // large: not on the stack, as on the device
    static ProfilePacket profile;
    static ProfilePacket again;
    static std::vector<std::uint8_t> bytes(kMaxPayloadSize);
    if (size == 0) return 0;
    parser.reset();
    const std::span<const std::uint8_t> rest(data + 1, size - 1);
    const std::vector<std::uint8_t> stream =
        (data[0] & 1u) != 0 ? frame_records(rest) : std::vector<std::uint8_t>(rest.begin(), rest.end());
    std::uint64_t accepted_bytes = 0;
    const auto sink = [&](const Packet& p) {
        check(p.header.version == kProtocolVersion && p.payload.size() == p.header.payload_size);
        accepted_bytes += kFrameOverhead + p.payload.size();
        decode(p, profile, again, bytes);
    };
    // In pieces whose sizes follow from the data, as a link delivers them.
    std::size_t at = 0;
    while (at < stream.size()) {
        const std::size_t n = std::min<std::size_t>(1 + stream[at] % 97, stream.size() - at);
        parser.feed(std::span(stream).subspan(at, n), sink);
        at += n;
    }
    parser.finish(sink);
    const ParserCounters& c = parser.counters();
    check(parser.buffered() == 0);
    check(c.bytes_skipped + accepted_bytes == stream.size());
    for (std::size_t i = 0; i < kRejectReasonCount; ++i) (void)describe(static_cast<RejectReason>(i));
    return 0;
}
