#pragma once
// The feature packet (type 0x01): one per frame, everything the host needs to track the pipe,
// in the device's own fixed-point values. Payload, version 1 (little endian, 86 bytes):
//   offset size  field
//   0      4     frame_sequence      u32   the extractor's frame number
//   4      8     exposure_start_us   u64   device microseconds (docs/clock.md), no wrap in a survey
//   12     4     exposure_us         u32   exposure duration, us
//   16     1     frame_status        u8    stripe::FrameStatus
//   17     2     stripe_status[2]    u8    stripe::StripeStatus of laser 1, laser 2
//   19     1     flags               u8    bit 0: pose present (eq. 5 was run: a table is loaded and the
//                                            frame has features); bits 1-2: LineMode (0 whole frame);
//                                            bits 3..7 reserved (0, ignored on read)
//   20     1     pose_status         u8    features::PipePoseStatus, as compute_pipe_pose documents
//                                            which fields it filled (0 when absent)
//   21     1     verdict             u8    features::FeatureVerdict (eq. 7)
//   22     32    boundary            4 x (u, v) i32, px Q23.8: p1l, p1r, p2l, p2r (eq. 5's inputs)
//   54     8     centroid            (u, v) i32, px Q23.8 (eq. 8)
//   62     8     du, dv              i32, px Q23.8: eq. 7's centroid change (0 unless compared)
//   70     16    pose                x, y, z i32 mm Q15.16; heading i32 rad Q16.16 (eq. 5; 0 if absent)
// A longer payload (a later version's appended fields) is read as far as this layout goes.
#include <array>
#include <cstdint>
#include <span>

#include "slv/features/feature_check.hpp"
#include "slv/features/pipe_pose.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/stripe/result.hpp"

namespace slv::protocol {

inline constexpr std::size_t kFeaturePayloadSize = 86;

// How the frame was extracted (flags bits 1-2; a host that predates them reads whole frames).
enum class LineMode : std::uint8_t {
    WholeFrame = 0,  // from the whole frame (StripeExtractor::extract)
    Tracked = 1,     // line streaming, from windows the previous frame placed (LineTracker)
    Acquiring = 2,   // line streaming, a frame of the acquisition (LineAcquisition): no stripes of its own
    Lost = 3,        // line streaming: the stripes left their predicted rows; no stripes, acquired again
};
[[nodiscard]] const char* describe(LineMode mode);

struct FeaturePacket {
    std::uint32_t frame_sequence = 0;
    std::uint64_t exposure_start_us = 0;
    std::uint32_t exposure_us = 0;
    stripe::FrameStatus frame_status = stripe::FrameStatus::NotConfigured;
    std::array<stripe::StripeStatus, 2> stripe_status{stripe::StripeStatus::NotFound, stripe::StripeStatus::NotFound};
    bool pose_present = false;
    features::PipePoseStatus pose_status = features::PipePoseStatus::Ok;
    features::FeatureVerdict verdict = features::FeatureVerdict::NoReference;
    features::BoundaryPoints boundary{};
    features::ImagePointQ8 centroid{};
    std::int32_t du_q8 = 0;
    std::int32_t dv_q8 = 0;
    features::PipePose pose{};
    LineMode line_mode = LineMode::WholeFrame;
};

// Field by field (features' point types have no comparison of their own).
[[nodiscard]] bool operator==(const FeaturePacket& a, const FeaturePacket& b);

[[nodiscard]] PayloadResult encode_feature_payload(const FeaturePacket& packet, std::span<std::uint8_t> out);
// Refuses a payload shorter than kFeaturePayloadSize and enum values this version does not know.
[[nodiscard]] PayloadResult decode_feature_payload(std::span<const std::uint8_t> payload, FeaturePacket& packet);

// When and how long the frame was exposed, from the camera's time base.
struct ExposureTime {
    std::uint64_t start_us = 0;
    std::uint32_t duration_us = 0;
};

// A feature packet from the extractor's result: statuses, boundary points and centroid as the
// extractor found them (zero unless FeaturesFound), eq. 7's check (nullptr: not run, NoReference)
// and eq. 5's pose (nullptr: no pose, e.g. no table uploaded yet).
[[nodiscard]] FeaturePacket make_feature_packet(std::uint32_t frame_sequence, const ExposureTime& exposure,
                                                const stripe::FrameResult& result, const features::FeatureCheckResult* check,
                                                const features::PipePoseResult* pose, LineMode line_mode = LineMode::WholeFrame);

}  // namespace slv::protocol
