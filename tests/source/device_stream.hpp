#pragma once
// The device's byte stream for the source tests, made with the shared protocol encoders: feature
// and profile packets, a device-info reply, garbage with false sync bytes between them.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

#include "slv/protocol/command_types.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/random/deterministic_rng.hpp"

namespace slv::test {

inline std::vector<std::uint8_t> framed(std::uint8_t type, std::uint32_t sequence, std::span<const std::uint8_t> payload) {
    std::vector<std::uint8_t> out(protocol::kFrameOverhead + payload.size());
    REQUIRE(protocol::encode_frame(type, sequence, payload, out).error == protocol::FrameError::None);
    return out;
}

inline protocol::FeaturePacket feature(std::uint32_t k) {
    protocol::FeaturePacket f;
    f.frame_sequence = k;
    f.exposure_start_us = 5'000'000'000ull + k * 11'111u;
    f.exposure_us = 2000;
    f.frame_status = stripe::FrameStatus::FeaturesFound;
    f.stripe_status = {stripe::StripeStatus::PipeFound, stripe::StripeStatus::PipeFound};
    f.pose_present = k % 2 == 0;
    f.verdict = k == 0 ? features::FeatureVerdict::NoReference : features::FeatureVerdict::Accepted;
    f.boundary = {{int(100 * 256 + k), 300 * 256}, {900 * 256, int(310 * 256 + k)}, {120 * 256, 700 * 256}, {880 * 256, 705 * 256}};
    f.centroid = {500 * 256, 504 * 256};
    if (f.pose_present) f.pose = {int(k) * 65536, -3 * 65536, 450 * 65536, 1234};
    return f;
}

inline protocol::ProfilePacket profile(std::uint32_t k, std::uint8_t laser) {
    protocol::ProfilePacket p;
    p.frame_sequence = k;
    p.laser = laser;
    p.stripe_status = stripe::StripeStatus::PipeFound;
    for (std::size_t u = 50; u < 1230; ++u) {
        const int column = static_cast<int>(u);
        p.column_class[u] = column > 500 && column < 700 ? stripe::ColumnClass::Pipe : stripe::ColumnClass::Seabed;
        p.centre_v_q8[u] = 2 * ((300 + laser * 400) * 128 + (column * 7 + int(k)) % 300);  // even: the packet's 1/128 px
        p.peak[u] = static_cast<std::uint8_t>(100 + column % 100);
    }
    return p;
}

inline std::vector<std::uint8_t> feature_frame(std::uint32_t k, std::uint32_t sequence) {
    std::vector<std::uint8_t> payload(protocol::kFeaturePayloadSize);
    REQUIRE(protocol::encode_feature_payload(feature(k), payload).status == protocol::PayloadStatus::Ok);
    return framed(static_cast<std::uint8_t>(protocol::PacketType::Feature), sequence, payload);
}

inline std::vector<std::uint8_t> profile_frame(std::uint32_t k, std::uint8_t laser, std::uint32_t sequence) {
    std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
    const auto r = protocol::encode_profile_payload(profile(k, laser), payload);
    REQUIRE(r.status == protocol::PayloadStatus::Ok);
    return framed(static_cast<std::uint8_t>(protocol::PacketType::Profile), sequence, std::span(payload).first(r.size));
}

inline std::vector<std::uint8_t> device_info_reply(std::string_view serial, std::uint32_t sequence) {
    protocol::Reply r;
    r.command = protocol::CommandType::GetDeviceInfo;
    r.device_info.serial_length = static_cast<std::uint8_t>(serial.size());
    std::memcpy(r.device_info.serial, serial.data(), serial.size());
    r.device_info.firmware_major = 1;
    r.device_info.firmware_minor = 2;
    r.device_info.firmware_patch = 3;
    r.device_info.protocol_version = 1;
    std::vector<std::uint8_t> payload(protocol::kMaxReplyPayload);
    payload.resize(protocol::encode_reply(r, payload));
    REQUIRE(!payload.empty());
    return framed(protocol::reply_type(protocol::CommandType::GetDeviceInfo), sequence, payload);
}

// Frames k in [first, first + count): a feature packet and both profiles each, garbage (with
// sync bytes among it) before each frame's packets. Sequence numbers continue from `sequence`.
inline std::vector<std::uint8_t> frames_stream(std::uint32_t first, std::uint32_t count, std::uint32_t& sequence,
                                               random::DeterministicRng& rng, std::uint64_t* garbage = nullptr) {
    std::vector<std::uint8_t> stream;
    auto append = [&](const std::vector<std::uint8_t>& bytes) { stream.insert(stream.end(), bytes.begin(), bytes.end()); };
    for (std::uint32_t k = first; k < first + count; ++k) {
        const int n = static_cast<int>(rng.uniform(0.0, 40.0));
        for (int i = 0; i < n; ++i) {
            const double x = rng.uniform();
            stream.push_back(x < 0.1 ? protocol::kSync0 : x < 0.2 ? protocol::kSync1 : static_cast<std::uint8_t>(rng.uniform(0.0, 256.0)));
        }
        if (garbage != nullptr) *garbage += static_cast<std::uint64_t>(n);
        append(feature_frame(k, sequence++));
        append(profile_frame(k, 0, sequence++));
        append(profile_frame(k, 1, sequence++));
    }
    return stream;
}

}  // namespace slv::test

#include <chrono>
#include <functional>

#include "slv/source/source.hpp"

namespace slv::test {

// What a live source gave, by kind, in order.
struct Collected {
    std::vector<device::FeatureRecord> features;
    std::vector<device::ProfileRecord> profiles;
    std::vector<device::ReplyRecord> replies;
    std::vector<source::Event> events;
    std::size_t items = 0;
};

inline void add_item(Collected& c, const source::Item& item) {
    ++c.items;
    if (const auto* f = std::get_if<device::FeatureRecord>(&item.value)) c.features.push_back(*f);
    if (const auto* p = std::get_if<device::ProfileRecord>(&item.value)) c.profiles.push_back(*p);
    if (const auto* r = std::get_if<device::ReplyRecord>(&item.value)) c.replies.push_back(*r);
    if (const auto* e = std::get_if<source::Event>(&item.value)) c.events.push_back(*e);
}

// next() until done(collected) holds (true) or `limit` passed (false).
inline bool collect(source::Source& s, Collected& c, const std::function<bool(const Collected&)>& done,
                    std::chrono::milliseconds limit = std::chrono::milliseconds{10000}) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done(c)) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        source::NextResult r = s.next(std::chrono::milliseconds{20});
        if (r.status == source::NextStatus::Item) add_item(c, *r.item);
    }
    return true;
}

inline std::size_t count_events(const Collected& c, source::EventKind kind) {
    std::size_t n = 0;
    for (const source::Event& e : c.events) n += e.kind == kind ? 1 : 0;
    return n;
}

}  // namespace slv::test
