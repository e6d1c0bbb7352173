#include "slv/protocol/feature_packet.hpp"

#include "slv/protocol/byte_io.hpp"

namespace slv::protocol {

namespace {

constexpr std::uint8_t kPosePresentFlag = 0x01;
constexpr int kLineModeShift = 1;  // flags bits 1-2

void put_point(ByteWriter& w, const features::ImagePointQ8& p) {
    w.i32(p.u_q8);
    w.i32(p.v_q8);
}

features::ImagePointQ8 get_point(ByteReader& r) {
    const std::int32_t u = r.i32();
    const std::int32_t v = r.i32();
    return {u, v};
}

bool same(const features::ImagePointQ8& a, const features::ImagePointQ8& b) { return a.u_q8 == b.u_q8 && a.v_q8 == b.v_q8; }

}  // namespace

bool operator==(const FeaturePacket& a, const FeaturePacket& b) {
    return a.frame_sequence == b.frame_sequence && a.exposure_start_us == b.exposure_start_us && a.exposure_us == b.exposure_us &&
           a.frame_status == b.frame_status && a.stripe_status == b.stripe_status && a.pose_present == b.pose_present &&
           a.pose_status == b.pose_status && a.verdict == b.verdict && same(a.boundary.p1l, b.boundary.p1l) &&
           same(a.boundary.p1r, b.boundary.p1r) && same(a.boundary.p2l, b.boundary.p2l) && same(a.boundary.p2r, b.boundary.p2r) &&
           same(a.centroid, b.centroid) && a.du_q8 == b.du_q8 && a.dv_q8 == b.dv_q8 && a.pose.x_mm_q16 == b.pose.x_mm_q16 &&
           a.pose.y_mm_q16 == b.pose.y_mm_q16 && a.pose.z_mm_q16 == b.pose.z_mm_q16 && a.pose.heading_rad_q16 == b.pose.heading_rad_q16 &&
           a.line_mode == b.line_mode;
}

PayloadResult encode_feature_payload(const FeaturePacket& p, std::span<std::uint8_t> out) {
    if (out.size() < kFeaturePayloadSize) return {PayloadStatus::TooLarge, "feature payload", 0};
    ByteWriter w(out);
    w.u32(p.frame_sequence);
    w.u64(p.exposure_start_us);
    w.u32(p.exposure_us);
    w.u8(static_cast<std::uint8_t>(p.frame_status));
    w.u8(static_cast<std::uint8_t>(p.stripe_status[0]));
    w.u8(static_cast<std::uint8_t>(p.stripe_status[1]));
    w.u8(static_cast<std::uint8_t>((p.pose_present ? kPosePresentFlag : 0) | (static_cast<unsigned>(p.line_mode) << kLineModeShift)));
    w.u8(p.pose_present ? static_cast<std::uint8_t>(p.pose_status) : 0);
    w.u8(static_cast<std::uint8_t>(p.verdict));
    put_point(w, p.boundary.p1l);
    put_point(w, p.boundary.p1r);
    put_point(w, p.boundary.p2l);
    put_point(w, p.boundary.p2r);
    put_point(w, p.centroid);
    w.i32(p.du_q8);
    w.i32(p.dv_q8);
    const features::PipePose pose = p.pose_present ? p.pose : features::PipePose{};
    w.i32(pose.x_mm_q16);
    w.i32(pose.y_mm_q16);
    w.i32(pose.z_mm_q16);
    w.i32(pose.heading_rad_q16);
    if (w.overflow() || w.size() != kFeaturePayloadSize) return {PayloadStatus::TooLarge, "feature payload", 0};
    return {PayloadStatus::Ok, nullptr, w.size()};
}

const char* describe(LineMode mode) {
    switch (mode) {
        case LineMode::WholeFrame: return "whole frame";
        case LineMode::Tracked: return "line streaming: tracked from the previous frame";
        case LineMode::Acquiring: return "line streaming: acquiring the stripes (no stripes this frame)";
        case LineMode::Lost: return "line streaming: the stripes left their predicted rows (no stripes; acquiring again)";
    }
    return "unknown line mode";
}

PayloadResult decode_feature_payload(std::span<const std::uint8_t> payload, FeaturePacket& p) {
    if (payload.size() < kFeaturePayloadSize) return {PayloadStatus::TooShort, "feature payload", 0};
    ByteReader r(payload);
    FeaturePacket d;
    d.frame_sequence = r.u32();
    d.exposure_start_us = r.u64();
    d.exposure_us = r.u32();
    const std::uint8_t frame_status = r.u8();
    const std::uint8_t stripe1 = r.u8();
    const std::uint8_t stripe2 = r.u8();
    const std::uint8_t flags = r.u8();
    const std::uint8_t pose_status = r.u8();
    const std::uint8_t verdict = r.u8();
    if (frame_status > static_cast<std::uint8_t>(stripe::FrameStatus::FeaturesFound)) return {PayloadStatus::BadValue, "frame_status", 0};
    if (stripe1 > static_cast<std::uint8_t>(stripe::StripeStatus::PipeFound)) return {PayloadStatus::BadValue, "stripe_status[0]", 0};
    if (stripe2 > static_cast<std::uint8_t>(stripe::StripeStatus::PipeFound)) return {PayloadStatus::BadValue, "stripe_status[1]", 0};
    if (pose_status > static_cast<std::uint8_t>(features::PipePoseStatus::DegenerateHeading)) {
        return {PayloadStatus::BadValue, "pose_status", 0};
    }
    if (verdict > static_cast<std::uint8_t>(features::FeatureVerdict::NoReference)) return {PayloadStatus::BadValue, "verdict", 0};
    d.frame_status = static_cast<stripe::FrameStatus>(frame_status);
    d.stripe_status = {static_cast<stripe::StripeStatus>(stripe1), static_cast<stripe::StripeStatus>(stripe2)};
    d.pose_present = (flags & kPosePresentFlag) != 0;
    d.line_mode = static_cast<LineMode>((flags >> kLineModeShift) & 0x3U);
    d.pose_status = static_cast<features::PipePoseStatus>(pose_status);
    d.verdict = static_cast<features::FeatureVerdict>(verdict);
    d.boundary.p1l = get_point(r);
    d.boundary.p1r = get_point(r);
    d.boundary.p2l = get_point(r);
    d.boundary.p2r = get_point(r);
    d.centroid = get_point(r);
    d.du_q8 = r.i32();
    d.dv_q8 = r.i32();
    d.pose.x_mm_q16 = r.i32();
    d.pose.y_mm_q16 = r.i32();
    d.pose.z_mm_q16 = r.i32();
    d.pose.heading_rad_q16 = r.i32();
    if (!d.pose_present &&
        (pose_status != 0 || d.pose.x_mm_q16 != 0 || d.pose.y_mm_q16 != 0 || d.pose.z_mm_q16 != 0 || d.pose.heading_rad_q16 != 0)) {
        return {PayloadStatus::Inconsistent, "pose (flagged absent but not zero)", 0};
    }
    p = d;
    return {PayloadStatus::Ok, nullptr, r.position()};
}

FeaturePacket make_feature_packet(std::uint32_t frame_sequence, const ExposureTime& exposure, const stripe::FrameResult& result,
                                  const features::FeatureCheckResult* check, const features::PipePoseResult* pose, LineMode line_mode) {
    FeaturePacket p;
    p.line_mode = line_mode;
    p.frame_sequence = frame_sequence;
    p.exposure_start_us = exposure.start_us;
    p.exposure_us = exposure.duration_us;
    p.frame_status = result.status;
    p.stripe_status = {result.stripes[0].status, result.stripes[1].status};
    if (result.status == stripe::FrameStatus::FeaturesFound) {
        p.boundary = result.boundary;
        p.centroid = result.centroid;
    }
    if (check != nullptr) {
        p.verdict = check->verdict;
        p.du_q8 = check->du_q8;
        p.dv_q8 = check->dv_q8;
    }
    if (pose != nullptr) {  // computed: its status says whether the fields hold a pose
        p.pose_present = true;
        p.pose_status = pose->status;
        p.pose = pose->pose;
    }
    return p;
}

}  // namespace slv::protocol
