#pragma once
// Golden packets of protocol version 1 (tests/golden/protocol/): the frames the sensor sends for a
// golden case (feature packet, then laser 1's and laser 2's profile packets), built from the real
// extraction result of that case's frame. tests/tools/make_golden_packets.cpp writes them with the
// host build; test_protocol_golden.cpp rebuilds them on the host and the Cortex-M7 and compares.
#include <cstdint>
#include <string>
#include <vector>

#include "golden_io.hpp"
#include "slv/features/feature_check.hpp"
#include "slv/features/pipe_pose.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/telemetry_packet.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::test::protocol_golden {

// The golden cases (tests/golden/<name>.expected), in frame-sequence order: features found,
// pipe at the edge, no pipe, one stripe, crossing pipes, a reference frame's full seabed.
inline const char* const kCases[] = {"straight_pipe_noisy",
                                     "yawed_pipe_rolled",
                                     "pipe_at_left_edge",
                                     "no_pipe_snow",
                                     "one_stripe",
                                     "converging_pipes_cross_noisy",
                                     "reference_pb_straight_pipe_parallel_noisy",
                                     "reference_a_flat_seabed_450_noisy"};
inline constexpr int kCaseCount = 8;

// Exposure of frame `sequence`: a survey 11.6 days into the device clock at 90 frames/s.
inline protocol::ExposureTime exposure_of(std::uint32_t sequence) {
    return {1'000'000'000'000ull + std::uint64_t{sequence} * 11'111u, 2'000u};
}

// The fixed telemetry packet of tests/golden/protocol/telemetry.bin (every field non-zero and distinct).
inline protocol::TelemetryPacket golden_telemetry() {
    protocol::TelemetryPacket t;
    t.device_time_us = 0x0102030405060708ull;
    t.frames_seen = 90'000;
    t.frames_extracted = 89'990;
    t.frames_dropped = {1, 2, 3, 4};
    t.stages = {protocol::StageTime{800, 1'200, 0}, protocol::StageTime{6'000, 9'000, 1}, protocol::StageTime{100, 300, 0},
                protocol::StageTime{200, 700, 2}};
    t.loop_worst_us = 11'500;
    t.frame_period_us = 11'111;
    t.stuck_loop_resets = 1;
    t.link_bytes_sent = 0x00000001'23456789ull;
    t.link_bytes_received = 4'321;
    t.link_retries = 5;
    t.link_rx_bytes_skipped = 17;
    t.link_rx_rejected = 2;
    t.tables = {protocol::TableStatus{protocol::TableState::Loaded, triangulation::CompactTableProblem::None, 0xCAFEF00Du},
                protocol::TableStatus{protocol::TableState::Refused, triangulation::CompactTableProblem::BadChecksum, 0}};
    return t;
}

inline bool append_frame(protocol::PacketType type, std::uint32_t sequence, std::span<const std::uint8_t> payload,
                         std::vector<std::uint8_t>& out) {
    const std::size_t at = out.size();
    out.resize(at + protocol::kFrameOverhead + payload.size());
    const auto r = protocol::encode_frame(static_cast<std::uint8_t>(type), sequence, payload, std::span(out).subspan(at));
    return r.error == protocol::FrameError::None;
}

// Eq. 5 from the compact tables (camera frame): absent unless the frame has features and all four
// boundary points are on their table.
inline bool camera_pose(const stripe::FrameResult& r, const triangulation::CompactSheetTable tables[2], features::PipePoseResult& pose) {
    if (r.status != stripe::FrameStatus::FeaturesFound) return false;
    features::BoundaryPoints3D p{};
    const features::ImagePointQ8 image[4] = {r.boundary.p1l, r.boundary.p1r, r.boundary.p2l, r.boundary.p2r};
    features::Point3Q16* world[4] = {&p.p1l, &p.p1r, &p.p2l, &p.p2r};
    for (int k = 0; k < 4; ++k) {
        if (triangulation::lookup_point(tables[k / 2], image[k].u_q8, image[k].v_q8, *world[k]) != triangulation::CompactLookupStatus::Ok) {
            return false;
        }
    }
    pose = features::compute_pipe_pose(p);
    return true;
}

struct CasePackets {
    std::vector<std::uint8_t> frames;  // feature, profile laser 1, profile laser 2
    std::uint16_t width = 0;
    std::size_t feature_frame_size = 0;
    std::size_t profile_frame_size[2] = {0, 0};
};

// Configures `extractor` with the settings and sheet tables golden case `name`'s `expected` text
// names. Empty error string when done.
inline std::string configure_case(const std::string& golden_dir, const std::string& name, const std::string& expected,
                                  stripe::StripeExtractor& extractor, triangulation::CompactSheetTable tables[2]) {
    stripe::ExtractionSettings settings;
    std::string table1;
    std::string table2;
    if (!golden::parse_settings(expected, settings) || !golden::parse_tables(expected, table1, table2)) return name + ": no settings";
    if (!golden::read_table(golden_dir + "/" + table1, tables[0]) || !golden::read_table(golden_dir + "/" + table2, tables[1])) {
        return name + ": cannot read its tables";
    }
    if (!extractor.configure(settings, stripe::SheetGeometry{{&tables[0], &tables[1]}}).ok) return name + ": settings refused";
    return "";
}

// Extracts golden case `name` (frame sequence `sequence`) and encodes its packets; `check` carries
// eq. 7 across the cases. Empty error string when done.
inline std::string case_packets(const std::string& golden_dir, const std::string& reference_dir, const std::string& name,
                                std::uint32_t sequence, stripe::StripeExtractor& extractor, triangulation::CompactSheetTable tables[2],
                                features::FeatureCheck& check, CasePackets& out) {
    std::string expected;
    if (!golden::read_text(golden_dir + "/" + name + ".expected", expected)) return "cannot read " + name + ".expected";
    const std::size_t frame_at = expected.find("\nframe ");
    if (frame_at == std::string::npos) return name + ": no frame line";
    const std::string ref = expected.substr(frame_at + 7, expected.find('\n', frame_at + 1) - frame_at - 7);
    const std::string frame_path = ref.rfind("golden:", 0) == 0 ? golden_dir + "/" + ref.substr(7) : reference_dir + "/" + ref.substr(10);
    if (const std::string error = configure_case(golden_dir, name, expected, extractor, tables); !error.empty()) return error;
    golden::Frame frame;
    if (!golden::read_pgm(frame_path, frame)) return "cannot read " + frame_path;
    const stripe::FrameResult& r = extractor.extract(frame.view());
    out.width = frame.width;

    features::FeatureCheckResult verdict{};
    const bool has_features = r.status == stripe::FrameStatus::FeaturesFound;
    if (has_features) {
        verdict = check.check(r.boundary);
    } else {
        check.mark_missing();
    }
    features::PipePoseResult pose{};
    const bool has_pose = camera_pose(r, tables, pose);
    const protocol::FeaturePacket feature =
        protocol::make_feature_packet(sequence, exposure_of(sequence), r, has_features ? &verdict : nullptr, has_pose ? &pose : nullptr);

    std::uint32_t link_sequence = sequence * 3;
    std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
    const auto f = protocol::encode_feature_payload(feature, payload);
    if (f.status != protocol::PayloadStatus::Ok) return name + ": feature payload " + protocol::describe(f.status);
    out.frames.clear();
    if (!append_frame(protocol::PacketType::Feature, link_sequence++, std::span(payload).first(f.size), out.frames))
        return name + ": frame";
    out.feature_frame_size = out.frames.size();
    for (std::uint8_t laser = 0; laser < 2; ++laser) {
        const auto p = protocol::encode_profile_payload(sequence, laser, r.stripes[laser], frame.width, payload);
        if (p.status != protocol::PayloadStatus::Ok) return name + ": profile payload " + protocol::describe(p.status);
        const std::size_t before = out.frames.size();
        if (!append_frame(protocol::PacketType::Profile, link_sequence++, std::span(payload).first(p.size), out.frames)) {
            return name + ": frame";
        }
        out.profile_frame_size[laser] = out.frames.size() - before;
    }
    return "";
}

// The stream of tests/golden/protocol/stream_linear.bin: the golden frames of one configuration
// (the settings and sheet tables of kStreamCases[0], which the others share) as the firmware's
// stream mode sends them (firmware/qemu_image/tests/stream.sh): the extractor configured once,
// frame k with frame sequence k and exposure_of(k), its feature packet and both profile packets
// with link sequence numbers 3k .. 3k + 2, no telemetry.
inline const char* const kStreamCases[] = {"straight_pipe_noisy", "yawed_pipe_rolled", "pipe_at_left_edge", "no_pipe_snow", "one_stripe"};
inline constexpr int kStreamCaseCount = 5;

// Configures `extractor` with kStreamCases[0]'s settings and tables. Empty error string when done.
inline std::string configure_stream(const std::string& golden_dir, stripe::StripeExtractor& extractor,
                                    triangulation::CompactSheetTable tables[2]) {
    const std::string name = kStreamCases[0];
    std::string expected;
    if (!golden::read_text(golden_dir + "/" + name + ".expected", expected)) return "cannot read " + name + ".expected";
    if (const std::string error = configure_case(golden_dir, name, expected, extractor, tables); !error.empty()) return error;
    return "";
}

// Extracts stream frame `k` (kStreamCases[k]'s frame) and appends its three packets to `out`;
// `check` carries eq. 7 from frame to frame. Eq. 5's pose is absent, as on the device
// (firmware/core/frame_loop.cpp), when a coordinate is out of range. Empty error string when done.
inline std::string stream_frame_packets(const std::string& golden_dir, int k, stripe::StripeExtractor& extractor,
                                        const triangulation::CompactSheetTable tables[2], features::FeatureCheck& check,
                                        std::vector<std::uint8_t>& out) {
    const auto sequence = static_cast<std::uint32_t>(k);
    golden::Frame frame;
    const std::string path = golden_dir + "/" + kStreamCases[k] + ".pgm";
    if (!golden::read_pgm(path, frame)) return "cannot read " + path;
    const stripe::FrameResult& r = extractor.extract(frame.view());
    features::FeatureCheckResult verdict{};
    const bool has_features = r.status == stripe::FrameStatus::FeaturesFound;
    if (has_features) {
        verdict = check.check(r.boundary);
    } else {
        check.mark_missing();
    }
    features::PipePoseResult pose{};
    const bool has_pose = camera_pose(r, tables, pose) && pose.status != features::PipePoseStatus::CoordinateOutOfRange;
    const protocol::FeaturePacket feature =
        protocol::make_feature_packet(sequence, exposure_of(sequence), r, has_features ? &verdict : nullptr, has_pose ? &pose : nullptr);
    std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
    const auto f = protocol::encode_feature_payload(feature, payload);
    if (f.status != protocol::PayloadStatus::Ok) return path + ": feature payload " + protocol::describe(f.status);
    std::uint32_t link_sequence = sequence * 3;
    if (!append_frame(protocol::PacketType::Feature, link_sequence++, std::span(payload).first(f.size), out)) return path + ": frame";
    for (std::uint8_t laser = 0; laser < 2; ++laser) {
        const auto p = protocol::encode_profile_payload(sequence, laser, r.stripes[laser], frame.width, payload);
        if (p.status != protocol::PayloadStatus::Ok) return path + ": profile payload " + protocol::describe(p.status);
        if (!append_frame(protocol::PacketType::Profile, link_sequence++, std::span(payload).first(p.size), out)) return path + ": frame";
    }
    return "";
}

// The telemetry golden frame.
inline std::vector<std::uint8_t> telemetry_frame() {
    std::vector<std::uint8_t> payload(protocol::kTelemetryPayloadSize);
    std::vector<std::uint8_t> out;
    if (protocol::encode_telemetry_payload(golden_telemetry(), payload).status == protocol::PayloadStatus::Ok) {
        append_frame(protocol::PacketType::Telemetry, 7, payload, out);
    }
    return out;
}

}  // namespace slv::test::protocol_golden
