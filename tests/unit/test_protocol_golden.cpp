// Golden packets of protocol version 1 (tests/golden/protocol/, written by slv_make_golden_packets
// with the host build): the host and the Cortex-M7 build encode the same packets from their own
// extraction of the golden frames, bit for bit; the profiles' quantisation adds under 0.005 px RMS
// to the real centres; and the bytes per frame fit the links (docs/protocol.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "protocol_golden.hpp"
#include "slv/protocol/packet_parser.hpp"

using namespace slv;
namespace pg = slv::test::protocol_golden;

namespace {

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::string text;
    if (!test::golden::read_text(path, text)) return {};
    return {text.begin(), text.end()};
}

}  // namespace

TEST_CASE("golden packets of version 1 are encoded bit for bit", "[protocol][golden]") {
    const std::string golden_dir = SLV_GOLDEN_DIR;
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    auto decoded = std::make_unique<protocol::ProfilePacket>();
    auto parser = std::make_unique<protocol::PacketParser>();
    features::FeatureCheck check;
    double squared_error_px2 = 0.0;
    std::size_t centres = 0;
    std::size_t largest_frame_bytes = 0;
    int with_pose = 0;
    for (int i = 0; i < pg::kCaseCount; ++i) {
        const std::string name = pg::kCases[i];
        INFO("golden case " << name);
        pg::CasePackets packets;
        REQUIRE(pg::case_packets(golden_dir, SLV_REFERENCE_DIR, name, static_cast<std::uint32_t>(i), *extractor, tables.get(), check,
                                 packets) == "");
        const std::vector<std::uint8_t> expected = read_bytes(golden_dir + "/protocol/" + name + ".bin");
        REQUIRE(!expected.empty());
        CHECK(packets.frames == expected);
        largest_frame_bytes = std::max(largest_frame_bytes, packets.frames.size());

        // The host's decoder gives back what the extractor found.
        const stripe::FrameResult& r = extractor->result();
        std::vector<protocol::Packet> got;
        std::vector<std::vector<std::uint8_t>> payloads;
        parser->feed(expected, [&](const protocol::Packet& p) {
            got.push_back(p);
            payloads.emplace_back(p.payload.begin(), p.payload.end());
        });
        REQUIRE(got.size() == 3);
        protocol::FeaturePacket feature;
        REQUIRE(protocol::decode_feature_payload(payloads[0], feature).status == protocol::PayloadStatus::Ok);
        CHECK(feature.frame_sequence == static_cast<std::uint32_t>(i));
        CHECK(feature.frame_status == r.status);
        CHECK(feature.stripe_status[0] == r.stripes[0].status);
        CHECK(feature.stripe_status[1] == r.stripes[1].status);
        if (r.status == stripe::FrameStatus::FeaturesFound) {
            CHECK(feature.centroid.u_q8 == r.centroid.u_q8);
            CHECK(feature.centroid.v_q8 == r.centroid.v_q8);
            CHECK(feature.boundary.p2r.u_q8 == r.boundary.p2r.u_q8);
        }
        with_pose += feature.pose_present ? 1 : 0;
        for (std::uint8_t laser = 0; laser < 2; ++laser) {
            REQUIRE(protocol::decode_profile_payload(payloads[1 + laser], *decoded).status == protocol::PayloadStatus::Ok);
            const stripe::StripeProfile& s = r.stripes[laser];
            CHECK(decoded->laser == laser);
            CHECK(decoded->stripe_status == s.status);
            int mismatched_columns = 0;
            for (std::uint16_t u = 0; u < packets.width; ++u) {
                if (decoded->column_class[u] != s.column_class[u] || decoded->peak[u] != s.peak[u]) ++mismatched_columns;
                if (s.column_class[u] == stripe::ColumnClass::None) continue;
                const double error_px = (decoded->centre_v_q8[u] - s.centre_v_q8[u]) / 256.0;
                CHECK(std::abs(decoded->centre_v_q8[u] - s.centre_v_q8[u]) <= 1);
                squared_error_px2 += error_px * error_px;
                ++centres;
            }
            CHECK(mismatched_columns == 0);
        }
    }
    const std::vector<std::uint8_t> telemetry = read_bytes(golden_dir + "/protocol/telemetry.bin");
    CHECK(pg::telemetry_frame() == telemetry);

    const double rms_px = std::sqrt(squared_error_px2 / static_cast<double>(centres));
    INFO("centres " << centres << ", quantisation RMS " << rms_px << " px");
    CHECK(centres > 10'000);
    CHECK(rms_px > 0.0);  // the quantisation is real, and measured
    CHECK(rms_px < 0.005);
    CHECK(with_pose >= 3);
    // Features + both profiles at 90 frames/s within half a USB full-speed bulk pipe
    // (19 x 64 bytes a 1 ms frame: 1,216,000 bytes/s).
    CHECK(largest_frame_bytes * 90 <= 1'216'000 / 2);
}

// tests/golden/protocol/stream_linear.bin is what the firmware's stream mode must send on UART0
// (firmware/qemu_image/tests/stream.sh compares the capture bit for bit): here the host parses
// it, every packet decodes, and the packets carry what the host's extraction finds in the frames.
TEST_CASE("the golden stream decodes to the host extractor's result", "[protocol][golden][stream]") {
    const std::string golden_dir = SLV_GOLDEN_DIR;
    const std::vector<std::uint8_t> stream = read_bytes(golden_dir + "/protocol/stream_linear.bin");
    REQUIRE(!stream.empty());
    auto parser = std::make_unique<protocol::PacketParser>();
    std::vector<protocol::FrameHeader> headers;
    std::vector<std::vector<std::uint8_t>> payloads;
    parser->feed(stream, [&](const protocol::Packet& p) {
        headers.push_back(p.header);
        payloads.emplace_back(p.payload.begin(), p.payload.end());
    });
    parser->finish([](const protocol::Packet&) {});
    CHECK(parser->counters().bytes_skipped == 0);
    REQUIRE(headers.size() == 3 * pg::kStreamCaseCount);
    for (std::size_t i = 0; i < headers.size(); ++i) {
        CHECK(headers[i].sequence == i);
        CHECK(headers[i].type == static_cast<std::uint8_t>(i % 3 == 0 ? protocol::PacketType::Feature : protocol::PacketType::Profile));
    }

    auto extractor = std::make_unique<stripe::StripeExtractor>();
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    auto decoded = std::make_unique<protocol::ProfilePacket>();
    REQUIRE(pg::configure_stream(golden_dir, *extractor, tables.get()) == "");
    features::FeatureCheck check;
    std::vector<std::uint8_t> encoded;
    int with_features = 0;
    int with_pose = 0;
    for (int k = 0; k < pg::kStreamCaseCount; ++k) {
        INFO("stream frame " << k << " (" << pg::kStreamCases[k] << ")");
        REQUIRE(pg::stream_frame_packets(golden_dir, k, *extractor, tables.get(), check, encoded) == "");
        const stripe::FrameResult& r = extractor->result();
        const auto at = static_cast<std::size_t>(3 * k);
        protocol::FeaturePacket feature;
        REQUIRE(protocol::decode_feature_payload(payloads[at], feature).status == protocol::PayloadStatus::Ok);
        CHECK(feature.frame_sequence == static_cast<std::uint32_t>(k));
        CHECK(feature.exposure_start_us == pg::exposure_of(static_cast<std::uint32_t>(k)).start_us);
        CHECK(feature.exposure_us == pg::exposure_of(static_cast<std::uint32_t>(k)).duration_us);
        CHECK(feature.frame_status == r.status);
        CHECK(feature.stripe_status[0] == r.stripes[0].status);
        CHECK(feature.stripe_status[1] == r.stripes[1].status);
        const bool found = r.status == stripe::FrameStatus::FeaturesFound;
        with_features += found ? 1 : 0;
        with_pose += feature.pose_present ? 1 : 0;
        if (!found) CHECK_FALSE(feature.pose_present);
        const features::ImagePointQ8 want[5] = {r.boundary.p1l, r.boundary.p1r, r.boundary.p2l, r.boundary.p2r, r.centroid};
        const features::ImagePointQ8 got[5] = {feature.boundary.p1l, feature.boundary.p1r, feature.boundary.p2l, feature.boundary.p2r,
                                               feature.centroid};
        for (int p = 0; p < 5 && found; ++p) {
            CHECK(got[p].u_q8 == want[p].u_q8);
            CHECK(got[p].v_q8 == want[p].v_q8);
        }
        for (std::uint8_t laser = 0; laser < 2; ++laser) {
            REQUIRE(protocol::decode_profile_payload(payloads[at + 1 + laser], *decoded).status == protocol::PayloadStatus::Ok);
            const stripe::StripeProfile& s = r.stripes[laser];
            CHECK(decoded->frame_sequence == static_cast<std::uint32_t>(k));
            CHECK(decoded->laser == laser);
            CHECK(decoded->stripe_status == s.status);
            int mismatched_columns = 0;
            for (std::uint16_t u = 0; u < image::kMaxWidth; ++u) {
                const bool same = decoded->column_class[u] == s.column_class[u] && decoded->peak[u] == s.peak[u] &&
                                  (s.column_class[u] == stripe::ColumnClass::None || std::abs(decoded->centre_v_q8[u] - s.centre_v_q8[u]) <= 1);
                mismatched_columns += same ? 0 : 1;
            }
            CHECK(mismatched_columns == 0);
        }
    }
    // The host's encoding of the same frames is the file, bit for bit.
    CHECK(encoded == stream);
    CHECK(with_features >= 2);
    CHECK(with_pose == with_features);
}
