#include "slv/features/feature_check.hpp"

namespace slv::features {
namespace {

// sum / 4 rounded to nearest, ties away from zero. |sum| <= 4 * 2^31 = 2^33: int64.
constexpr std::int32_t mean_of_four(std::int64_t sum) {
    const std::int64_t magnitude = ((sum < 0 ? -sum : sum) + 2) >> 2;
    return static_cast<std::int32_t>(sum < 0 ? -magnitude : magnitude);
}

constexpr std::int64_t abs64(std::int64_t v) { return v < 0 ? -v : v; }  // |v| <= 2^32 here

constexpr std::int32_t saturate_to_int32(std::int64_t v) {
    if (v > INT32_MAX) return INT32_MAX;
    if (v < INT32_MIN) return INT32_MIN;
    return static_cast<std::int32_t>(v);
}

}  // namespace

ImagePointQ8 image_centroid(const BoundaryPoints& points) {
    const std::int64_t sum_u = std::int64_t{points.p1l.u_q8} + points.p1r.u_q8 + points.p2l.u_q8 + points.p2r.u_q8;
    const std::int64_t sum_v = std::int64_t{points.p1l.v_q8} + points.p1r.v_q8 + points.p2l.v_q8 + points.p2r.v_q8;
    return {mean_of_four(sum_u), mean_of_four(sum_v)};
}

ConfigureResult FeatureCheck::configure(const FeatureCheckSettings& settings) {
    if (settings.u_threshold_q8 < 1 || settings.u_threshold_q8 > kMaxUThresholdQ8) {
        return {false, "u_threshold_q8", "must be 1 .. 327680 (1/256 .. 1280 px)"};
    }
    if (settings.v_threshold_q8 < 1 || settings.v_threshold_q8 > kMaxVThresholdQ8) {
        return {false, "v_threshold_q8", "must be 1 .. 262144 (1/256 .. 1024 px)"};
    }
    settings_ = settings;
    return {true, nullptr, nullptr};
}

FeatureCheckResult FeatureCheck::check(const BoundaryPoints& points) {
    const ImagePointQ8 centroid = image_centroid(points);
    if (!has_reference_) {
        reference_ = centroid;
        has_reference_ = true;
        return {FeatureVerdict::NoReference, centroid, 0, 0};
    }
    // Differences of two int32 values: |.| <= 2^32, int64.
    const std::int64_t du = std::int64_t{centroid.u_q8} - reference_.u_q8;
    const std::int64_t dv = std::int64_t{centroid.v_q8} - reference_.v_q8;
    const bool accepted = abs64(du) < settings_.u_threshold_q8 && abs64(dv) < settings_.v_threshold_q8;
    // t-1 for the next frame is this measurement, accepted or not (see header).
    reference_ = centroid;
    return {accepted ? FeatureVerdict::Accepted : FeatureVerdict::Rejected, centroid, saturate_to_int32(du),
            saturate_to_int32(dv)};
}

}  // namespace slv::features
