// The protocol's data packets (shared/protocol/): round trips of the feature, profile and
// telemetry payloads, their refusals (each names its field), longer payloads of a later version,
// and a feature packet filled from an extractor result. Same source on the host and the Cortex-M7.
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "protocol_test_bytes.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/telemetry_packet.hpp"

using namespace slv;
using namespace slv::protocol;

namespace {

FeaturePacket sample_feature() {
    FeaturePacket p;
    p.frame_sequence = 0xDEADBEEFu;
    p.exposure_start_us = 0x0123456789ABCDEFull;
    p.exposure_us = 2500;
    p.frame_status = stripe::FrameStatus::FeaturesFound;
    p.stripe_status = {stripe::StripeStatus::PipeFound, stripe::StripeStatus::PipeAtImageEdge};
    p.pose_present = true;
    p.pose_status = features::PipePoseStatus::DegenerateHeading;
    p.verdict = features::FeatureVerdict::Rejected;
    p.boundary = {{100 * 256 + 3, 400 * 256 - 7}, {900 * 256, 401 * 256}, {120 * 256, 700 * 256}, {1279 * 256 + 255, 1023 * 256 + 255}};
    p.centroid = {600 * 256, 550 * 256};
    p.du_q8 = -33 * 256;
    p.dv_q8 = 5;
    p.pose = {-1 << 20, 123456, (1 << 29) - 1, -205887};
    return p;
}

}  // namespace

TEST_CASE("feature packet: round trip, size, and a frame fits the serial tether", "[protocol]") {
    const FeaturePacket p = sample_feature();
    std::uint8_t bytes[kFeaturePayloadSize + 10] = {};
    const PayloadResult e = encode_feature_payload(p, bytes);
    REQUIRE(e.status == PayloadStatus::Ok);
    CHECK(e.size == kFeaturePayloadSize);
    FeaturePacket d;
    const PayloadResult r = decode_feature_payload(std::span(bytes).first(e.size), d);
    REQUIRE(r.status == PayloadStatus::Ok);
    CHECK(d == p);
    CHECK(bytes[4] == 0xEF);  // little endian u64
    CHECK(bytes[11] == 0x01);
    // 115200 baud, 8N1: 11,520 bytes/s; a frame of features at 90 frames/s must fit.
    CHECK((kFeaturePayloadSize + kFrameOverhead) * 90 <= 11'520);
    // A later version's longer payload: this layout is read, the rest ignored.
    bytes[kFeaturePayloadSize] = 0x77;
    FeaturePacket longer;
    CHECK(decode_feature_payload(std::span(bytes).first(kFeaturePayloadSize + 4), longer).size == kFeaturePayloadSize);
    CHECK(longer == p);
}

TEST_CASE("feature packet: the line mode rides in flags bits 1-2, next to the pose flag", "[protocol]") {
    for (const LineMode mode : {LineMode::WholeFrame, LineMode::Tracked, LineMode::Acquiring, LineMode::Lost}) {
        INFO(describe(mode));
        FeaturePacket p = sample_feature();
        p.line_mode = mode;
        std::uint8_t bytes[kFeaturePayloadSize] = {};
        REQUIRE(encode_feature_payload(p, bytes).status == PayloadStatus::Ok);
        CHECK((bytes[19] & 0x01) == (p.pose_present ? 1 : 0));
        CHECK(((bytes[19] >> 1) & 0x03) == static_cast<int>(mode));
        CHECK((bytes[19] & 0xF8) == 0);
        FeaturePacket d;
        REQUIRE(decode_feature_payload(bytes, d).status == PayloadStatus::Ok);
        CHECK(d.line_mode == mode);
        CHECK(d == p);
    }
    // Reserved bits 3..7 are ignored on read.
    std::uint8_t bytes[kFeaturePayloadSize] = {};
    REQUIRE(encode_feature_payload(sample_feature(), bytes).status == PayloadStatus::Ok);
    bytes[19] = static_cast<std::uint8_t>(bytes[19] | 0xF8);
    FeaturePacket d;
    REQUIRE(decode_feature_payload(bytes, d).status == PayloadStatus::Ok);
    CHECK(d == sample_feature());
}

TEST_CASE("feature packet: refusals name the field", "[protocol]") {
    std::uint8_t bytes[kFeaturePayloadSize] = {};
    REQUIRE(encode_feature_payload(sample_feature(), bytes).status == PayloadStatus::Ok);
    FeaturePacket d;
    const PayloadResult short_payload = decode_feature_payload(std::span(bytes).first(kFeaturePayloadSize - 1), d);
    CHECK(short_payload.status == PayloadStatus::TooShort);
    struct Case {
        std::size_t at;
        std::uint8_t value;
        const char* field;
        PayloadStatus status;
    };
    const Case cases[] = {
        {16, 11, "frame_status", PayloadStatus::BadValue},    {17, 6, "stripe_status[0]", PayloadStatus::BadValue},
        {18, 6, "stripe_status[1]", PayloadStatus::BadValue}, {20, 3, "pose_status", PayloadStatus::BadValue},
        {21, 3, "verdict", PayloadStatus::BadValue},          {19, 0, "pose (flagged absent but not zero)", PayloadStatus::Inconsistent}};
    for (const Case& c : cases) {
        INFO(c.field);
        std::uint8_t bad[kFeaturePayloadSize];
        std::memcpy(bad, bytes, sizeof bad);
        bad[c.at] = c.value;
        const FeaturePacket before = d;
        const PayloadResult r = decode_feature_payload(bad, d);
        CHECK(r.status == c.status);
        REQUIRE(r.field != nullptr);
        CHECK(std::string(r.field) == c.field);
        CHECK(d == before);  // untouched on a refusal
    }
    std::uint8_t small[kFeaturePayloadSize - 1];
    CHECK(encode_feature_payload(sample_feature(), small).status == PayloadStatus::TooLarge);
    // Reserved flag bits are ignored (a later version may use them).
    bytes[19] |= 0x80;
    CHECK(decode_feature_payload(bytes, d).status == PayloadStatus::Ok);
    CHECK(d == sample_feature());
}

TEST_CASE("feature packet from an extractor result", "[protocol]") {
    auto r = std::make_unique<stripe::FrameResult>();
    r->status = stripe::FrameStatus::OneStripe;
    r->stripes[0].status = stripe::StripeStatus::NoPipe;
    r->boundary.p1l = {5, 6};  // not valid without features: not sent
    FeaturePacket p = make_feature_packet(9, ExposureTime{123, 45}, *r, nullptr, nullptr);
    CHECK(p.frame_sequence == 9);
    CHECK(p.exposure_start_us == 123);
    CHECK(p.exposure_us == 45);
    CHECK(p.frame_status == stripe::FrameStatus::OneStripe);
    CHECK(p.stripe_status[0] == stripe::StripeStatus::NoPipe);
    CHECK(p.boundary.p1l.u_q8 == 0);
    CHECK(p.verdict == features::FeatureVerdict::NoReference);
    CHECK_FALSE(p.pose_present);
    r->status = stripe::FrameStatus::FeaturesFound;
    const features::FeatureCheckResult check{features::FeatureVerdict::Accepted, {7, 8}, 3, -4};
    const features::PipePoseResult pose{features::PipePoseStatus::Ok, {1, 2, 3, 4}};
    p = make_feature_packet(9, ExposureTime{123, 45}, *r, &check, &pose);
    CHECK(p.boundary.p1l.u_q8 == 5);
    CHECK(p.verdict == features::FeatureVerdict::Accepted);
    CHECK(p.du_q8 == 3);
    CHECK(p.dv_q8 == -4);
    CHECK(p.pose_present);
    CHECK(p.pose.heading_rad_q16 == 4);
}

TEST_CASE("profile packet: round trip of runs, breaks and quantisation", "[protocol]") {
    auto p = std::make_unique<ProfilePacket>();
    p->frame_sequence = 77;
    p->laser = 1;
    p->stripe_status = stripe::StripeStatus::PipeFound;
    slv::test::protocol::Random random(5);
    // Columns 0..299 seabed on a gentle slope, 300..309 empty, 310..799 pipe with a steep flank
    // (breaks runs), 800..1279 seabed with the last centre at the bottom row.
    for (std::size_t u = 0; u < image::kMaxWidth; ++u) {
        if (u >= 300 && u < 310) continue;
        p->column_class[u] = u >= 310 && u < 800 ? stripe::ColumnClass::Pipe : stripe::ColumnClass::Seabed;
        std::int32_t v = static_cast<std::int32_t>(500 * 256 + u * 30 + random.below(64));
        if (u >= 400 && u < 420) v += static_cast<std::int32_t>((u - 400) * 600);  // 2.3 px a column
        if (u == image::kMaxWidth - 1) v = 1024 * 256 - 1;
        p->centre_v_q8[u] = v;
        p->peak[u] = static_cast<std::uint8_t>(random.byte() | 1);
    }
    std::vector<std::uint8_t> bytes(kMaxPayloadSize);
    const PayloadResult e = encode_profile_payload(*p, bytes);
    REQUIRE(e.status == PayloadStatus::Ok);
    // 1270 columns: 2 bytes each plus 6 a run; runs break at the gap, the classes and the flank.
    const std::size_t runs = bytes[6] | (bytes[7] << 8);
    CHECK(runs >= 3 + 20);
    CHECK(e.size == kProfileHeaderSize + runs * (kProfileRunHeaderSize - 2) + 1270 * 2);
    auto d = std::make_unique<ProfilePacket>();
    REQUIRE(decode_profile_payload(std::span(bytes).first(e.size), *d).status == PayloadStatus::Ok);
    CHECK(d->frame_sequence == 77);
    CHECK(d->laser == 1);
    CHECK(d->stripe_status == stripe::StripeStatus::PipeFound);
    CHECK(d->column_class == p->column_class);
    CHECK(d->peak == p->peak);
    int off_by_more = 0;
    for (std::size_t u = 0; u < image::kMaxWidth; ++u) {
        if (std::abs(d->centre_v_q8[u] - p->centre_v_q8[u]) > 1) ++off_by_more;
        if (p->column_class[u] == stripe::ColumnClass::None) CHECK(d->centre_v_q8[u] == 0);
    }
    CHECK(off_by_more == 0);
    CHECK(d->centre_v_q8[image::kMaxWidth - 1] < 1024 * 256);
    // Re-encoding the decoded packet gives the same bytes.
    std::vector<std::uint8_t> again(kMaxPayloadSize);
    const PayloadResult e2 = encode_profile_payload(*d, again);
    REQUIRE(e2.status == PayloadStatus::Ok);
    CHECK(std::vector(again.begin(), again.begin() + e2.size) == std::vector(bytes.begin(), bytes.begin() + e.size));
}

TEST_CASE("profile packet: the worst case, every column its own run, fits the maximum", "[protocol]") {
    auto p = std::make_unique<ProfilePacket>();
    for (std::size_t u = 0; u < image::kMaxWidth; ++u) {
        p->column_class[u] = u % 2 == 0 ? stripe::ColumnClass::Seabed : stripe::ColumnClass::Pipe;
        p->centre_v_q8[u] = static_cast<std::int32_t>((u * 97) % 1024) * 256;
    }
    std::vector<std::uint8_t> bytes(kMaxPayloadSize);
    CHECK(encode_profile_payload(*p, std::span(bytes).first(kProfileMaxPayloadSize - 1)).status == PayloadStatus::TooLarge);
    const PayloadResult e = encode_profile_payload(*p, bytes);
    REQUIRE(e.status == PayloadStatus::Ok);
    CHECK(e.size == kProfileMaxPayloadSize);
    auto d = std::make_unique<ProfilePacket>();
    REQUIRE(decode_profile_payload(std::span(bytes).first(e.size), *d).status == PayloadStatus::Ok);
    CHECK(d->centre_v_q8 == p->centre_v_q8);
    CHECK(d->column_class == p->column_class);
}

TEST_CASE("profile packet: refusals name the field", "[protocol]") {
    auto p = std::make_unique<ProfilePacket>();
    std::vector<std::uint8_t> bytes(kMaxPayloadSize);
    p->column_class[10] = stripe::ColumnClass::Seabed;
    p->centre_v_q8[10] = -1;
    CHECK(std::string(encode_profile_payload(*p, bytes).field) == "centre_v_q8");
    p->centre_v_q8[10] = 1024 * 256;
    CHECK(std::string(encode_profile_payload(*p, bytes).field) == "centre_v_q8");
    p->centre_v_q8[10] = 100 * 256;
    p->column_class[11] = static_cast<stripe::ColumnClass>(3);
    CHECK(std::string(encode_profile_payload(*p, bytes).field) == "column_class");
    p->column_class[11] = stripe::ColumnClass::Seabed;
    p->centre_v_q8[11] = 100 * 256;
    p->laser = 2;
    CHECK(std::string(encode_profile_payload(*p, bytes).field) == "laser");
    p->laser = 0;
    p->column_class[20] = stripe::ColumnClass::Seabed;  // a second run at 20
    p->centre_v_q8[20] = 50 * 256;
    const PayloadResult e = encode_profile_payload(*p, bytes);
    REQUIRE(e.status == PayloadStatus::Ok);
    bytes.resize(e.size);  // header 8, run 10..11 (8 + 2), run 20 (8)
    REQUIRE(bytes.size() == 26);
    struct Case {
        std::size_t at;
        std::uint8_t value;
        const char* field;
    };
    const Case cases[] = {{4, 2, "laser"},
                          {5, 6, "stripe_status"},
                          {8 + 2, 0, "run columns"},
                          {8 + 3, 0, "run class"},
                          {18 + 0, 11, "run first_column (overlaps or out of order)"},
                          {18 + 1, 0x05, "run columns (past the image)"},
                          {18 + 6, 0x03, "run centre"},
                          {6, 3, "profile run"}};
    for (const Case& c : cases) {
        INFO(c.field);
        std::vector<std::uint8_t> bad = bytes;
        bad[c.at] = c.value;
        const PayloadResult r = decode_profile_payload(bad, *p);
        CHECK(r.status != PayloadStatus::Ok);
        REQUIRE(r.field != nullptr);
        CHECK(std::string(r.field) == c.field);
    }
    // Truncated anywhere: refused, never read past the payload.
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        INFO("first " << n << " bytes");
        CHECK(decode_profile_payload(std::span(bytes).first(n), *p).status == PayloadStatus::TooShort);
    }
    // A delta leaving the rows is refused.
    std::vector<std::uint8_t> bad = bytes;
    bad[8 + 4] = 0;
    bad[8 + 5] = 0;
    bad[8 + 6] = 0;  // first centre 0
    bad[16] = 0x80;  // then -128
    CHECK(std::string(decode_profile_payload(bad, *p).field) == "run centre");
}

TEST_CASE("telemetry packet: round trip, refusals, every enum described", "[protocol]") {
    TelemetryPacket t;
    t.device_time_us = 0xFFFFFFFFFFFFull;
    t.frames_seen = 1000;
    t.frames_extracted = 990;
    t.frames_dropped = {1, 2, 3, 4};
    t.stages[1] = StageTime{7000, 12000, 3};
    t.loop_worst_us = 12500;
    t.frame_period_us = 11111;
    t.stuck_loop_resets = 2;
    t.link_bytes_sent = 1ull << 40;
    t.link_bytes_received = 77;
    t.link_retries = 9;
    t.link_rx_bytes_skipped = 10;
    t.link_rx_rejected = 11;
    t.tables[0] = {TableState::Loaded, triangulation::CompactTableProblem::None, 0x12345678u};
    t.tables[1] = {TableState::Refused, triangulation::CompactTableProblem::BadChecksum, 0};
    std::uint8_t bytes[kTelemetryPayloadSize];
    const PayloadResult e = encode_telemetry_payload(t, bytes);
    REQUIRE(e.status == PayloadStatus::Ok);
    CHECK(e.size == kTelemetryPayloadSize);
    TelemetryPacket d;
    REQUIRE(decode_telemetry_payload(bytes, d).status == PayloadStatus::Ok);
    CHECK(d == t);
    CHECK(decode_telemetry_payload(std::span(bytes).first(kTelemetryPayloadSize - 1), d).status == PayloadStatus::TooShort);
    std::uint8_t bad[kTelemetryPayloadSize];
    std::memcpy(bad, bytes, sizeof bad);
    bad[120] = 3;  // table 0 state
    CHECK(std::string(decode_telemetry_payload(bad, d).field) == "tables[0]");
    std::memcpy(bad, bytes, sizeof bad);
    bad[127] = 0;  // table 1 refused without a problem
    CHECK(decode_telemetry_payload(bad, d).status == PayloadStatus::Inconsistent);
    std::memcpy(bad, bytes, sizeof bad);
    bad[127] = 200;  // no such problem
    CHECK(std::string(decode_telemetry_payload(bad, d).field) == "tables[1]");
    t.tables[0].problem = triangulation::CompactTableProblem::BadMagic;  // loaded with a problem
    CHECK(std::string(encode_telemetry_payload(t, bytes).field) == "tables[0]");
    for (std::size_t i = 0; i < kDropReasonCount; ++i) CHECK(std::string(describe(static_cast<DropReason>(i))) != "unknown drop reason");
    for (std::size_t i = 0; i < kStageCount; ++i) CHECK(std::string(describe(static_cast<Stage>(i))) != "unknown stage");
    for (int i = 0; i < 3; ++i) CHECK(std::string(describe(static_cast<TableState>(i))) != "unknown table state");
    CHECK(std::string(describe(PacketType::Telemetry)) == "telemetry packet");
    CHECK(std::string(describe(PayloadStatus::Inconsistent)) != "unknown payload status");
}
