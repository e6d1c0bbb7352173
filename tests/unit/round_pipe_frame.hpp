#pragma once
// A round pipe on a flat seabed under the converging test mounting (an ideal pinhole, f 2500 px,
// centre column 640; laser 1's stripe at row 860 - 231545 / z, laser 2's at 163 + 231545 / z, the
// sheets crossing at 665 mm), painted in integer arithmetic so the host and the Cortex-M7 get the
// same frame. The pipe's axis runs along the image's rows under column 640; each column's stripe
// lies where that column's ray meets the cylinder, a 6-column shadow beside it on the seabed.
#include <cstdint>

#include "frame_painter.hpp"
#include "linear_sheet.hpp"

namespace slv::test {

inline const LinearSheetGeometry& converging_test_geometry() {
    static const LinearSheetGeometry g(LinearSheetModel{1280, 1024, 2500, 640, 300, 1200, {{860, -231545}, {163, 231545}}});
    return g;
}

// floor(sqrt(x)) for x >= 0.
inline std::int64_t integer_sqrt(std::int64_t x) {
    std::int64_t lo = 0, hi = 3037000499;  // sqrt(2^63)
    while (lo < hi) {
        const std::int64_t mid = (lo + hi + 1) / 2;
        if (mid <= x / mid) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    return lo;
}

struct RoundPipeScene {
    std::int32_t seabed_mm = 574;
    std::int32_t top_mm = 487;  // the pipe's top (nearest point)
    std::int32_t radius_mm = 45;
    // The seabed's depth changes by this much per 1000 columns (a rolled sensor, a sloping
    // seabed): its stripes slant, so a row peak's footprint holds only part of a seabed stripe.
    std::int32_t seabed_slope_mm_per_1000_columns = 0;
};

// Depth (Q8 mm) where column u's ray meets the pipe, or -1 if it misses it. The ray x = k z with
// k = (u - 640) / f meets x^2 + (z - zc)^2 = R^2 nearest at
// z = (f^2 zc - f sqrt(f^2 R^2 - K^2 (zc^2 - R^2))) / (f^2 + K^2), K = u - 640; all terms < 2^50.
inline std::int32_t round_pipe_depth_q8(const RoundPipeScene& scene, int u) {
    constexpr std::int64_t f = 2500;
    const std::int64_t k = u - 640;
    const std::int64_t zc = scene.top_mm + scene.radius_mm;
    const std::int64_t r = scene.radius_mm;
    const std::int64_t disc = f * f * r * r - k * k * (zc * zc - r * r);
    if (disc < 0) return -1;
    const std::int64_t numerator = (f * f * zc - f * integer_sqrt(disc)) * 256;
    return static_cast<std::int32_t>(numerator / (f * f + k * k));
}

// Row (Q8) of laser l's stripe on a surface at depth z_q8 (Q8 mm).
inline std::int32_t converging_row_q8(int laser, std::int32_t z_q8) {
    const std::int64_t b = 231545LL * 256 * 256 / z_q8;  // Q8 rows
    return laser == 0 ? static_cast<std::int32_t>(860 * 256 - b) : static_cast<std::int32_t>(163 * 256 + b);
}

inline FramePainter round_pipe_frame(const RoundPipeScene& scene = {}) {
    FramePainter f(1280, 1024, 8);
    int first = 1280, last = -1;
    for (int u = 0; u < 1280; ++u) {
        if (round_pipe_depth_q8(scene, u) >= 0) {
            first = u < first ? u : first;
            last = u;
        }
    }
    for (int u = 0; u < 1280; ++u) {
        const std::int32_t z_q8 = round_pipe_depth_q8(scene, u);
        const bool shadow = z_q8 < 0 && u >= first - 6 && u <= last + 6;
        if (shadow) continue;
        const std::int32_t seabed_q8 = scene.seabed_mm * 256 + (u - 640) * scene.seabed_slope_mm_per_1000_columns * 256 / 1000;
        const std::int32_t depth_q8 = z_q8 >= 0 ? z_q8 : seabed_q8;
        for (int laser = 0; laser < 2; ++laser) {
            f.tent(static_cast<std::uint16_t>(u), converging_row_q8(laser, depth_q8), 3, 180);
        }
    }
    return f;
}

}  // namespace slv::test
