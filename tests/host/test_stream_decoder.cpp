// The SDK's decoder of the device stream (sdk/device/stream_decoder.hpp): packets encoded by the
// shared encoders come back equal from any chunking with garbage between them, with every byte
// and packet that is not a good one counted; time-sync replies lock the clock mapping and
// exposures are then mapped to the host clock within 50 us (a device clock 100 ppm fast, jitter).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "../source/device_stream.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/device/command_writer.hpp"
#include "slv/device/stream_decoder.hpp"
#include "slv/protocol/command_types.hpp"
#include "slv/random/deterministic_rng.hpp"

using namespace slv;

namespace {

// The packets of a test stream (tests/source/device_stream.hpp, shared with the source tests).
using test::feature;
using test::framed;
using test::profile;

std::vector<std::uint8_t> feature_frame(const protocol::FeaturePacket& f, std::uint32_t sequence) {
    std::vector<std::uint8_t> payload(protocol::kFeaturePayloadSize);
    REQUIRE(protocol::encode_feature_payload(f, payload).status == protocol::PayloadStatus::Ok);
    return framed(static_cast<std::uint8_t>(protocol::PacketType::Feature), sequence, payload);
}

std::vector<std::uint8_t> profile_frame(const protocol::ProfilePacket& p, std::uint32_t sequence) {
    std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
    const auto r = protocol::encode_profile_payload(p, payload);
    REQUIRE(r.status == protocol::PayloadStatus::Ok);
    return framed(static_cast<std::uint8_t>(protocol::PacketType::Profile), sequence, std::span(payload).first(r.size));
}

std::vector<std::uint8_t> time_sync_reply(std::uint32_t host_sequence, std::uint64_t rx, std::uint64_t tx, std::uint32_t sequence) {
    protocol::Reply r;
    r.command = protocol::CommandType::TimeSync;
    r.time_sync = {host_sequence, rx, tx};
    std::vector<std::uint8_t> payload(protocol::kMaxReplyPayload);
    payload.resize(protocol::encode_reply(r, payload));
    REQUIRE(!payload.empty());
    return framed(protocol::reply_type(protocol::CommandType::TimeSync), sequence, payload);
}

void append(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& bytes) { out.insert(out.end(), bytes.begin(), bytes.end()); }

}  // namespace

TEST_CASE("stream decoder: every packet back from any chunking with garbage between, every bad byte and packet counted", "[device]") {
    random::DeterministicRng rng(77);
    std::vector<std::uint8_t> stream;
    std::uint64_t garbage = 0;
    auto add_garbage = [&] {
        const int n = static_cast<int>(rng.uniform(0.0, 40.0));
        for (int i = 0; i < n; ++i) {
            // Sync bytes now and then, so that false headers are among the garbage.
            const double x = rng.uniform();
            stream.push_back(x < 0.1 ? protocol::kSync0 : x < 0.2 ? protocol::kSync1 : static_cast<std::uint8_t>(rng.uniform(0.0, 256.0)));
        }
        garbage += static_cast<std::uint64_t>(n);
    };
    std::uint32_t sequence = 0;
    constexpr std::uint32_t kFrames = 40;
    for (std::uint32_t k = 0; k < kFrames; ++k) {
        add_garbage();
        append(stream, feature_frame(feature(k), sequence++));
        add_garbage();
        append(stream, profile_frame(profile(k, 0), sequence++));
        append(stream, profile_frame(profile(k, 1), sequence++));
    }
    // A frame with a bad CRC, a good frame of a type this decoder does not know, a feature packet
    // with a good CRC and an unknown frame status, a reply.
    auto bad_crc = feature_frame(feature(99), sequence++);
    bad_crc[20] ^= 0x40;
    append(stream, bad_crc);
    const std::uint8_t unknown_payload[3] = {1, 2, 3};
    append(stream, framed(0x30, sequence++, unknown_payload));
    std::vector<std::uint8_t> bad_payload(protocol::kFeaturePayloadSize);
    REQUIRE(protocol::encode_feature_payload(feature(7), bad_payload).status == protocol::PayloadStatus::Ok);
    bad_payload[16] = 0xEE;  // frame_status
    append(stream, framed(static_cast<std::uint8_t>(protocol::PacketType::Feature), sequence++, bad_payload));
    append(stream, time_sync_reply(5, 100, 120, sequence++));
    add_garbage();

    device::StreamDecoder decoder;
    std::size_t at = 0;
    while (at < stream.size()) {
        const auto n = std::min(stream.size() - at, static_cast<std::size_t>(rng.uniform(1.0, 700.0)));
        decoder.feed(std::span(stream).subspan(at, n), 0);
        at += n;
    }
    decoder.finish();
    const std::vector<device::Record> records = decoder.take();
    REQUIRE(records.size() == 3 * kFrames + 1);
    for (std::uint32_t k = 0; k < kFrames; ++k) {
        const auto* f = std::get_if<device::FeatureRecord>(&records[3 * k]);
        REQUIRE(f != nullptr);
        CHECK(f->packet == feature(k));
        CHECK(f->header.sequence == 3 * k);
        CHECK_FALSE(f->exposure_host_us.has_value());  // no clock yet
        for (std::uint8_t laser = 0; laser < 2; ++laser) {
            const auto* p = std::get_if<device::ProfileRecord>(&records[3 * k + 1 + laser]);
            REQUIRE(p != nullptr);
            CHECK(p->packet == profile(k, laser));
        }
    }
    const auto* reply = std::get_if<device::ReplyRecord>(&records.back());
    REQUIRE(reply != nullptr);
    CHECK(reply->reply.command == protocol::CommandType::TimeSync);
    CHECK(reply->reply.time_sync.device_reply_us == 120);
    CHECK_FALSE(reply->sync.has_value());  // its sending was never noted

    const device::DecoderCounters& c = decoder.counters();
    CHECK(c.bytes_in == stream.size());
    // The garbage, plus the bad-CRC frame (its bytes are part of no accepted frame).
    CHECK(c.bytes_skipped == garbage + bad_crc.size());
    CHECK(c.rejected_for[static_cast<std::size_t>(protocol::RejectReason::BadCrc)] >= 1);
    CHECK(c.features == kFrames);
    CHECK(c.profiles == 2 * kFrames);
    CHECK(c.replies == 1);
    CHECK(c.sync_unmatched == 1);
    CHECK(c.unknown_types == 1);
    CHECK(c.payloads_refused == 1);
    REQUIRE(decoder.last_refusal().has_value());
    CHECK(decoder.last_refusal()->packet_type == static_cast<std::uint8_t>(protocol::PacketType::Feature));
    CHECK(std::string(decoder.last_refusal()->field) == "frame_status");
    CHECK(decoder.take().empty());  // taken once
}

TEST_CASE("stream decoder: a stream cut inside a frame counts it as truncated", "[device]") {
    const auto f = feature_frame(feature(1), 0);
    device::StreamDecoder decoder;
    decoder.feed(f, 0);
    decoder.feed(std::span(f).first(30), 0);
    decoder.finish();
    CHECK(decoder.take().size() == 1);
    CHECK(decoder.counters().rejected_for[static_cast<std::size_t>(protocol::RejectReason::Truncated)] == 1);
    CHECK(decoder.counters().bytes_skipped == 30);
}

TEST_CASE("stream decoder: time-sync replies map the device's exposures to the host clock within 50 us", "[device]") {
    // The device clock runs 100 ppm fast from its boot 12 s before host time 0 (host us from an epoch).
    constexpr double kEpoch = 1'767'225'600'000'000.0;
    auto device_at = [&](double host_us) { return static_cast<std::uint64_t>(std::floor((host_us - kEpoch + 12e6) * (1.0 + 100e-6))); };
    auto host_at = [&](std::uint64_t device_us) { return static_cast<double>(device_us) / (1.0 + 100e-6) - 12e6 + kEpoch; };
    random::DeterministicRng rng(2026);
    device::StreamDecoder decoder;
    std::uint32_t link_sequence = 0;
    std::uint32_t sync = 0;
    double worst_after_warmup = 0.0;
    std::size_t mapped = 0;
    std::size_t unmapped_after_warmup = 0;
    std::size_t accepted = 0;
    for (double t = kEpoch; t < kEpoch + 60e6; t += 11'111.0) {
        if (std::fmod(t - kEpoch, 300'000.0) < 11'111.0) {
            // A time sync: the uplink and downlink delays differ, with jitter.
            decoder.time_sync_sent(sync, static_cast<std::int64_t>(t));
            const double at_device = t + 300.0 + rng.uniform(0.0, 200.0);
            const double replied = at_device + rng.uniform(20.0, 100.0);
            const double back = replied + 300.0 + rng.uniform(0.0, 60.0);
            decoder.feed(time_sync_reply(sync, device_at(at_device), device_at(replied), link_sequence++), static_cast<std::int64_t>(back));
            ++sync;
        }
        protocol::FeaturePacket f = feature(link_sequence);
        f.exposure_start_us = device_at(t);
        decoder.feed(feature_frame(f, link_sequence++), static_cast<std::int64_t>(t + 15'000.0));
        for (const auto& record : decoder.take()) {
            if (const auto* r = std::get_if<device::ReplyRecord>(&record)) {
                accepted += r->sync == clock::SyncResult::Accepted ? 1u : 0u;
                continue;
            }
            const auto& fr = std::get<device::FeatureRecord>(record);
            if (t < kEpoch + 10e6) continue;  // the first seconds: the mapper is locking
            if (!fr.exposure_host_us) {
                ++unmapped_after_warmup;
                continue;
            }
            ++mapped;
            worst_after_warmup =
                std::max(worst_after_warmup, std::abs(static_cast<double>(*fr.exposure_host_us) - host_at(fr.packet.exposure_start_us)));
        }
    }
    std::printf("stream decoder: %zu exposures mapped after 10 s, worst error %.1f us, drift %.2f ppm\n", mapped, worst_after_warmup,
                decoder.clock().estimate().device_drift_ppm);
    CAPTURE(worst_after_warmup, mapped, unmapped_after_warmup, accepted);
    CHECK(accepted == sync);
    CHECK(unmapped_after_warmup == 0);
    CHECK(mapped > 4000);
    CHECK(worst_after_warmup <= 50.0);
    CHECK(decoder.clock().estimate().device_drift_ppm == Approx(100.0).margin(5.0));
}

TEST_CASE("command writer: a table upload is begin, chunks in order and commit, with the table's CRC", "[device]") {
    std::vector<std::uint8_t> table(1300);
    for (std::size_t i = 0; i < table.size(); ++i) table[i] = static_cast<std::uint8_t>(i * 31);
    device::CommandWriter writer;
    const auto frames = writer.table_upload(1, table, 512);
    REQUIRE(frames.size() == 5);  // begin, 512 + 512 + 276, commit
    CHECK(writer.next_sequence() == 5);
    protocol::PacketParser parser;
    std::vector<protocol::Command> commands;
    for (const auto& f : frames) {
        parser.feed(f, [&](const protocol::Packet& p) {
            protocol::Command c;
            REQUIRE(protocol::decode_command(p.header.type, p.payload, c) == protocol::PayloadProblem::None);
            commands.push_back(c);
        });
    }
    REQUIRE(commands.size() == 5);
    CHECK(commands[0].type == protocol::CommandType::TableBegin);
    CHECK(commands[0].table_begin.laser == 1);
    CHECK(commands[0].table_begin.total_bytes == 1300);
    CHECK(commands[0].table_begin.crc32 == checksum::crc32(table));
    CHECK(commands[3].table_chunk.offset == 1024);
    CHECK(commands[3].table_chunk.length == 276);
    CHECK(commands[4].type == protocol::CommandType::TableCommit);
    CHECK_THROWS_WITH(writer.table_upload(2, table), Catch::Contains("laser must be 0 or 1"));
    CHECK_THROWS_WITH(writer.table_upload(0, table, 513), Catch::Contains("chunk size"));
    CHECK_THROWS_WITH(writer.table_upload(0, std::span<const std::uint8_t>()), Catch::Contains("the table must be"));
}

TEST_CASE("stream decoder: unanswered time syncs are kept up to a bound, the oldest dropped", "[device]") {
    device::StreamDecoder decoder;
    constexpr auto kLast = static_cast<std::uint32_t>(device::StreamDecoder::kMaxPendingSyncs);
    for (std::uint32_t k = 0; k <= kLast; ++k) decoder.time_sync_sent(k, 1000 + k);
    decoder.feed(time_sync_reply(0, 10, 11, 0), 2000);  // dropped from the pending ones: unmatched
    decoder.feed(time_sync_reply(kLast, 20, 21, 1), 2001);
    const auto records = decoder.take();
    REQUIRE(records.size() == 2);
    CHECK_FALSE(std::get<device::ReplyRecord>(records[0]).sync.has_value());
    CHECK(std::get<device::ReplyRecord>(records[1]).sync.has_value());
    CHECK(decoder.counters().sync_unmatched == 1);
}
