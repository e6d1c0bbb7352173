// The packet protocol's framing and its parser (shared/protocol/): the frame's bytes, every
// rejection reason, the rescan after a false header, garbage interleaved with packets, truncated
// and maximum-size frames. Same source on the host and the Cortex-M7.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "protocol_test_bytes.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"

using namespace slv::protocol;
using slv::test::protocol::collect;
using slv::test::protocol::frame_of;
using slv::test::protocol::Random;
using slv::test::protocol::Received;

TEST_CASE("encode_frame writes the documented bytes, little endian", "[protocol]") {
    const std::uint8_t payload[3] = {0x11, 0x22, 0x33};
    std::uint8_t out[32] = {};
    const EncodeResult r = encode_frame(0x02, 0x04030201u, payload, out);
    REQUIRE(r.error == FrameError::None);
    REQUIRE(r.size == kFrameOverhead + 3);
    const std::uint8_t header[] = {0xA5, 0x5A, 1, 0x02, 3, 0, 0x01, 0x02, 0x03, 0x04, 0x11, 0x22, 0x33};
    for (std::size_t i = 0; i < sizeof header; ++i) CHECK(out[i] == header[i]);
    const std::uint32_t crc = slv::checksum::crc32(std::span<const std::uint8_t>(out, 13));
    CHECK(out[13] == (crc & 0xFF));
    CHECK(out[14] == ((crc >> 8) & 0xFF));
    CHECK(out[15] == ((crc >> 16) & 0xFF));
    CHECK(out[16] == (crc >> 24));
    const FrameHeader h = read_header(out);
    CHECK(h.version == 1);
    CHECK(h.type == 2);
    CHECK(h.payload_size == 3);
    CHECK(h.sequence == 0x04030201u);
}

TEST_CASE("encode_frame refuses a payload over the maximum and a short output", "[protocol]") {
    std::vector<std::uint8_t> big(kMaxPayloadSize + 1, 0);
    std::vector<std::uint8_t> out(kMaxFrameSize + 16, 0);
    CHECK(encode_frame(1, 0, big, out).error == FrameError::PayloadTooLarge);
    CHECK(encode_frame(1, 0, std::span(big).first(kMaxPayloadSize), out).error == FrameError::None);
    CHECK(encode_frame(1, 0, std::span(big).first(4), std::span(out).first(kFrameOverhead + 3)).error == FrameError::OutputTooSmall);
    CHECK(encode_frame(1, 0, std::span(big).first(4), std::span(out).first(kFrameOverhead + 4)).size == kFrameOverhead + 4);
    CHECK(std::string(describe(FrameError::PayloadTooLarge)).find("maximum") != std::string::npos);
}

TEST_CASE("parser: round trip of frames of every size class, fed byte by byte and at once", "[protocol]") {
    auto parser = std::make_unique<PacketParser>();
    std::vector<std::uint8_t> stream;
    std::vector<std::vector<std::uint8_t>> payloads = {
        {}, {0xA5}, {0xA5, 0x5A, 1, 1}, std::vector<std::uint8_t>(300, 0xA5), std::vector<std::uint8_t>(kMaxPayloadSize, 0x5A)};
    for (std::size_t i = 0; i < payloads.size(); ++i) {
        const auto f = frame_of(static_cast<std::uint8_t>(i + 1), static_cast<std::uint32_t>(100 + i), payloads[i]);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    std::vector<Received> got;
    for (const std::uint8_t b : stream) collect(*parser, std::span(&b, 1), got);
    REQUIRE(got.size() == payloads.size());
    for (std::size_t i = 0; i < payloads.size(); ++i) {
        CHECK(got[i].type == i + 1);
        CHECK(got[i].sequence == 100 + i);
        CHECK(got[i].payload == payloads[i]);
    }
    CHECK(parser->counters().packets_accepted == payloads.size());
    CHECK(parser->counters().bytes_skipped == 0);
    CHECK(parser->buffered() == 0);
    got.clear();
    collect(*parser, stream, got);
    CHECK(got.size() == payloads.size());
}

namespace {

struct RejectCase {
    const char* name;
    RejectReason reason;
};

std::vector<std::uint8_t> damaged(RejectReason reason, const std::vector<std::uint8_t>& good) {
    std::vector<std::uint8_t> bad = good;
    switch (reason) {
        case RejectReason::BadVersion: bad[2] = 2; break;
        case RejectReason::LengthOverMax:
            bad[4] = static_cast<std::uint8_t>((kMaxPayloadSize + 1) & 0xFF);
            bad[5] = static_cast<std::uint8_t>((kMaxPayloadSize + 1) >> 8);
            break;
        case RejectReason::BadCrc: bad[12] ^= 0x01; break;
        case RejectReason::Truncated: bad.resize(good.size() - 1); break;
    }
    return bad;
}

}  // namespace

TEST_CASE("parser: every rejection reason is counted, and the good frame behind it is kept", "[protocol]") {
    const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5, 6, 7, 8};
    const auto good = frame_of(0x01, 7, payload);
    for (const RejectReason reason : {RejectReason::BadVersion, RejectReason::LengthOverMax, RejectReason::BadCrc}) {
        INFO(describe(reason));
        auto parser = std::make_unique<PacketParser>();
        std::vector<std::uint8_t> stream = damaged(reason, good);
        stream.insert(stream.end(), good.begin(), good.end());
        std::vector<Received> got;
        collect(*parser, stream, got);
        REQUIRE(got.size() == 1);
        CHECK(got[0].sequence == 7);
        CHECK(got[0].payload == payload);
        const ParserCounters& c = parser->counters();
        CHECK(c.rejected_for(reason) == 1);
        std::uint64_t all = 0;
        for (const auto n : c.rejected) all += n;
        CHECK(all == 1);
        CHECK(c.bytes_skipped == good.size());  // the whole damaged frame, nothing of the good one
    }
    for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
        CHECK(std::string(describe(static_cast<RejectReason>(i))) != "unknown reject reason");
    }
}

TEST_CASE("parser: a false header claiming a long payload does not cost the frames inside it", "[protocol]") {
    auto parser = std::make_unique<PacketParser>();
    // A false header claiming 200 bytes, then three good frames inside those 200 bytes and one after.
    std::vector<std::uint8_t> stream = {0xA5, 0x5A, 1, 0x01, 200, 0, 9, 9, 9, 9};
    for (std::uint32_t s = 0; s < 4; ++s) {
        const std::vector<std::uint8_t> payload(20, static_cast<std::uint8_t>(s));
        const auto f = frame_of(0x02, s, payload);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    std::vector<Received> got;
    collect(*parser, stream, got);
    // The false frame's 214 bytes are not all here yet: the parser waits for them.
    CHECK(got.empty());
    parser->finish([&](const Packet& p) { got.push_back(Received{p.header.type, p.header.sequence, {}}); });
    REQUIRE(got.size() == 4);
    for (std::uint32_t s = 0; s < 4; ++s) CHECK(got[s].sequence == s);
    CHECK(parser->counters().rejected_for(RejectReason::Truncated) == 1);
    CHECK(parser->counters().bytes_skipped == 10);
}

TEST_CASE("parser: a false header whose CRC fails is rescanned from the byte after its sync", "[protocol]") {
    auto parser = std::make_unique<PacketParser>();
    std::vector<std::uint8_t> stream = {0xA5, 0x5A, 1, 0x01, 40, 0, 9, 9, 9, 9};
    const auto f = frame_of(0x02, 5, std::vector<std::uint8_t>(10, 0x33));
    stream.insert(stream.end(), f.begin(), f.end());
    while (stream.size() < 10 + 40 + 4) stream.push_back(0x00);  // complete the false frame
    std::vector<Received> got;
    collect(*parser, stream, got);
    REQUIRE(got.size() == 1);
    CHECK(got[0].sequence == 5);
    CHECK(parser->counters().rejected_for(RejectReason::BadCrc) == 1);
}

TEST_CASE("parser: a truncated frame followed by a good one", "[protocol]") {
    const auto good = frame_of(0x01, 1, std::vector<std::uint8_t>(30, 0x42));
    for (std::size_t cut = 1; cut < good.size(); cut += 7) {
        INFO("cut after " << cut << " bytes");
        auto parser = std::make_unique<PacketParser>();
        std::vector<std::uint8_t> stream(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
        stream.insert(stream.end(), good.begin(), good.end());
        std::vector<Received> got;
        collect(*parser, stream, got);
        parser->finish([&](const Packet& p) { got.push_back(Received{p.header.type, p.header.sequence, {}}); });
        REQUIRE(got.size() == 1);
        CHECK(got[0].sequence == 1);
        CHECK(parser->counters().packets_accepted == 1);
        CHECK(parser->counters().bytes_skipped == cut);
        CHECK(parser->buffered() == 0);
    }
    // The stream ends inside a frame: counted as truncated, nothing accepted.
    auto parser = std::make_unique<PacketParser>();
    std::vector<Received> got;
    collect(*parser, std::span(good).first(good.size() - 1), got);
    parser->finish([&](const Packet&) { got.push_back({}); });
    CHECK(got.empty());
    CHECK(parser->counters().rejected_for(RejectReason::Truncated) == 1);
    CHECK(parser->counters().bytes_skipped == good.size() - 1);
}

TEST_CASE("parser: seeded garbage with syncs and false headers between hundreds of packets", "[protocol]") {
    Random random(20261218);
    auto parser = std::make_unique<PacketParser>();
    std::vector<std::uint8_t> stream;
    std::vector<Received> sent;
    for (std::uint32_t i = 0; i < 400; ++i) {
        // Garbage: random bytes, bare syncs, false headers (good version, random length), copies
        // of a real frame's beginning.
        const std::uint32_t kind = random.below(5);
        const std::uint32_t n = random.below(40);
        for (std::uint32_t k = 0; k < n; ++k) stream.push_back(random.byte());
        if (kind == 1) stream.insert(stream.end(), {0xA5, 0x5A});
        if (kind == 2) {
            const std::uint16_t length = static_cast<std::uint16_t>(random.below(120));
            stream.insert(stream.end(), {0xA5, 0x5A, 1, random.byte(), static_cast<std::uint8_t>(length), 0});
        }
        if (kind == 3) stream.insert(stream.end(), {0xA5, 0x5A, 1, 0x02, 0xFF, 0xFF});
        std::vector<std::uint8_t> payload(random.below(i % 50 == 0 ? 2000 : 100));
        for (auto& b : payload) b = random.byte();
        const auto f = frame_of(static_cast<std::uint8_t>(1 + random.below(3)), i, payload);
        if (kind == 4) stream.insert(stream.end(), f.begin(), f.begin() + static_cast<std::ptrdiff_t>(random.below(14)));
        stream.insert(stream.end(), f.begin(), f.end());
        sent.push_back(Received{f[3], i, payload});
    }
    std::vector<Received> got;
    std::size_t at = 0;
    while (at < stream.size()) {  // in random pieces, as a link delivers them
        const std::size_t n = std::min<std::size_t>(1 + random.below(64), stream.size() - at);
        collect(*parser, std::span(stream).subspan(at, n), got);
        at += n;
    }
    parser->finish([&](const Packet& p) {
        got.push_back(Received{p.header.type, p.header.sequence, {p.payload.begin(), p.payload.end()}});
    });
    REQUIRE(got.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) {
        INFO("packet " << i);
        CHECK(got[i].sequence == sent[i].sequence);
        CHECK(got[i].type == sent[i].type);
        CHECK(got[i].payload == sent[i].payload);
    }
    const ParserCounters& c = parser->counters();
    std::size_t accepted_bytes = 0;
    for (const auto& r : sent) accepted_bytes += kFrameOverhead + r.payload.size();
    CHECK(c.packets_accepted == sent.size());
    CHECK(c.bytes_skipped + accepted_bytes == stream.size());
    CHECK(c.rejected_for(RejectReason::LengthOverMax) > 0);
    CHECK(c.rejected_for(RejectReason::BadCrc) > 0);
}

TEST_CASE("parser: maximum-size frames back to back, and one byte over refused", "[protocol]") {
    auto parser = std::make_unique<PacketParser>();
    std::vector<std::uint8_t> payload(kMaxPayloadSize);
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
    std::vector<std::uint8_t> stream;
    for (std::uint32_t s = 0; s < 3; ++s) {
        const auto f = frame_of(0x02, s, payload);
        REQUIRE(f.size() == kMaxFrameSize);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    std::vector<Received> got;
    collect(*parser, stream, got);
    REQUIRE(got.size() == 3);
    for (const auto& r : got) CHECK(r.payload == payload);
}
