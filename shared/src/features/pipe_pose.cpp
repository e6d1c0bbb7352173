#include "slv/features/pipe_pose.hpp"

#include "slv/fixed/atan2.hpp"

namespace slv::features {
namespace {

constexpr bool in_range(std::int32_t c) { return c >= -kMaxAbsCoordinateQ16 && c <= kMaxAbsCoordinateQ16; }

constexpr bool in_range(const Point3Q16& p) { return in_range(p.x) && in_range(p.y) && in_range(p.z); }

// sum / 4 rounded to nearest, ties away from zero. |sum| <= 4 * (2^29 - 1) = 2^31 - 4, so the
// result's magnitude is <= 2^29 - 1 and fits int32.
constexpr std::int32_t mean_of_four(std::int64_t sum) {
    const std::int64_t magnitude = ((sum < 0 ? -sum : sum) + 2) >> 2;
    return static_cast<std::int32_t>(sum < 0 ? -magnitude : magnitude);
}

}  // namespace

PipePoseResult compute_pipe_pose(const BoundaryPoints3D& points) {
    const Point3Q16& a = points.p1l;
    const Point3Q16& b = points.p1r;
    const Point3Q16& c = points.p2l;
    const Point3Q16& d = points.p2r;
    if (!in_range(a) || !in_range(b) || !in_range(c) || !in_range(d)) {
        return {PipePoseStatus::CoordinateOutOfRange, {0, 0, 0, 0}};
    }

    // Sums of four Q15.16 values in int64 (Q47.16). With the range check each sum is within
    // +-(2^31 - 4), so int32 would just fit; int64 keeps that from hinging on a 4-LSB margin.
    const std::int64_t sum_x = std::int64_t{a.x} + b.x + c.x + d.x;
    const std::int64_t sum_y = std::int64_t{a.y} + b.y + c.y + d.y;
    const std::int64_t sum_z = std::int64_t{a.z} + b.z + c.z + d.z;
    PipePose pose{mean_of_four(sum_x), mean_of_four(sum_y), mean_of_four(sum_z), 0};

    // Stripe-1 minus stripe-2 (sums of the two ends, i.e. 2x the midpoint difference), Q15.16.
    // Each is a +-sum of four in-range values: |.| <= 2^31 - 4, so the narrowing to int32 is
    // exact and atan2_q16 sees the full-precision numerator and denominator.
    const std::int64_t dy = std::int64_t{a.y} + b.y - c.y - d.y;
    const std::int64_t dx = std::int64_t{a.x} + b.x - c.x - d.x;
    if (dx == 0 && dy == 0) return {PipePoseStatus::DegenerateHeading, pose};
    pose.heading_rad_q16 = fixed::atan2_q16(static_cast<std::int32_t>(dy), static_cast<std::int32_t>(dx));
    return {PipePoseStatus::Ok, pose};
}

const char* describe(PipePoseStatus status) {
    switch (status) {
        case PipePoseStatus::Ok:
            return "ok";
        case PipePoseStatus::CoordinateOutOfRange:
            return "a boundary point coordinate is outside +-8192 mm";
        case PipePoseStatus::DegenerateHeading:
            return "the two stripes' midpoints coincide in x-y; heading undefined";
    }
    return "unknown pipe pose status";
}

}  // namespace slv::features
