#pragma once
// Feedback feature verification between frames (paper eq. 7), on the image centroid of the
// four boundary feature points (eq. 8).
#include <cstdint>

namespace slv::features {

// An image point in pixels, Q23.8 (1 LSB = 1/256 px); pixel centres at integer values.
struct ImagePointQ8 {
    std::int32_t u_q8;
    std::int32_t v_q8;
};

// Left/right pipe boundary points on laser stripe 1 (p1l, p1r) and stripe 2 (p2l, p2r).
struct BoundaryPoints {
    ImagePointQ8 p1l;
    ImagePointQ8 p1r;
    ImagePointQ8 p2l;
    ImagePointQ8 p2r;
};

// Eq. 8: mean of the four points, Q23.8, rounded to nearest, ties away from zero.
// Sums in int64, so any int32 inputs are fine; the mean of int32 values fits int32.
[[nodiscard]] ImagePointQ8 image_centroid(const BoundaryPoints& points);

struct FeatureCheckSettings {
    std::int32_t u_threshold_q8;  // eq. 7's u_T, px Q23.8, valid 1 .. 1280*256 (1/256 .. 1280 px)
    std::int32_t v_threshold_q8;  // eq. 7's v_T, px Q23.8, valid 1 .. 1024*256 (1/256 .. 1024 px)
};

inline constexpr std::int32_t kMaxUThresholdQ8 = 1280 * 256;  // image width, paper Table I
inline constexpr std::int32_t kMaxVThresholdQ8 = 1024 * 256;  // image height

// Placeholders until tuned on recorded sequences: the paper gives no values for u_T, v_T.
inline constexpr FeatureCheckSettings kDefaultFeatureCheckSettings{32 * 256, 32 * 256};

struct ConfigureResult {
    bool ok;
    const char* field;   // the refused setting's name, nullptr when ok
    const char* reason;  // why it was refused, nullptr when ok
};

enum class FeatureVerdict : std::uint8_t {
    Accepted,     // |du| < u_T and |dv| < v_T (strict, as in eq. 7)
    Rejected,     // the centroid jumped by u_T or v_T or more
    NoReference,  // nothing to compare with: first frame, or first after reset()/mark_missing()
};

struct FeatureCheckResult {
    FeatureVerdict verdict;
    ImagePointQ8 centroid;  // this frame's eq. 8 centroid, Q23.8
    // centroid - previous centroid, px Q23.8; 0 for NoReference. Saturated to int32 (only
    // reachable with centroids far outside any image; the verdict uses the exact difference).
    std::int32_t du_q8;
    std::int32_t dv_q8;
};

// Eq. 7 with its state. "t-1" is the previous frame that HAD features: its measured centroid,
// whether that frame was Accepted or Rejected. So a real, lasting change in the pipe's image
// position (e.g. at a bend) is re-acquired after one consistent pair of frames rather than
// rejected forever against a stale reference. The price: a single outlier frame makes the
// frame after it Rejected too (it jumps back), then tracking resumes.
// A frame without features must be reported with mark_missing(): it clears the reference, so
// the next frame is NoReference rather than compared with an old position.
class FeatureCheck {
public:
    // Refuses out-of-range values and keeps the previous settings in that case. The reference
    // is kept: changing thresholds does not invalidate the previous frame's centroid.
    ConfigureResult configure(const FeatureCheckSettings& settings);

    [[nodiscard]] FeatureCheckResult check(const BoundaryPoints& points);

    void mark_missing() { has_reference_ = false; }  // this frame had no features
    void reset() { has_reference_ = false; }         // start over (new track); settings kept

    [[nodiscard]] bool has_reference() const { return has_reference_; }
    [[nodiscard]] const FeatureCheckSettings& settings() const { return settings_; }

private:
    FeatureCheckSettings settings_ = kDefaultFeatureCheckSettings;
    ImagePointQ8 reference_{0, 0};  // previous frame's centroid; valid only if has_reference_
    bool has_reference_ = false;
};

}  // namespace slv::features
