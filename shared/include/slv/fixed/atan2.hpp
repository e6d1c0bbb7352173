#pragma once
// Integer four-quadrant arctangent and angle constants, radians in Q16.16.
//
// Bit-identical on the Cortex-M7 and on x86: integer arithmetic only.
#include <cstdint>

namespace slv::fixed {

// round(pi * 2^16) = round(205887.416...). Generated offline: python3 -c "import math; print(round(math.pi*2**16))".
inline constexpr std::int32_t kPiQ16 = 205887;
// round(pi/2 * 2^16) = round(102943.708...).
inline constexpr std::int32_t kHalfPiQ16 = 102944;
// round(pi/4 * 2^16) = round(51471.854...).
inline constexpr std::int32_t kQuarterPiQ16 = 51472;

// atan2(y, x) in radians, Q16.16.
//
// Defined for every pair of int32 inputs, including INT32_MIN (no overflow, no pre-scaling
// needed: only the ratio min(|x|,|y|)/max(|x|,|y|) is used, formed in 64 bits).
// Result range: [-kPiQ16, kPiQ16], i.e. the Q16.16 grid inside (-pi, pi]:
//   y == 0, x < 0  -> +kPiQ16 (as std::atan2(+0.0, x < 0)),
//   y == 0, x > 0  -> 0,   x == 0 -> +-kHalfPiQ16,
//   y == 0, x == 0 -> 0 (defined here; mathematically undefined; callers that care must test it).
// -kPiQ16 (= -3.14158..., still > -pi) is returned only when y < 0 and |y| << |x| with x < 0,
// i.e. when the true angle rounds to it.
// Odd symmetry is exact: atan2_q16(-y, x) == -atan2_q16(y, x) for y != 0 and y != INT32_MIN
// (y == 0, x < 0 gives +kPiQ16 for both).
//
// Accuracy against std::atan2 in double: WORST-CASE |error| = 8.87e-6 rad (0.58 LSB of
// Q16.16). Measured 8.868e-6 rad over ~2.3e8 inputs (every pair in [-1500, 1500]^2, random
// pairs at every magnitude 1 .. 2^31, 2e7 angles at radius 2.1e9); the analytic bound is the
// same: 0.5 LSB final rounding (7.63e-6) + 1.24e-6 linear interpolation in the 257-entry table
// + < 2e-9 from the Q30 ratio and table rounding. tests/unit/test_fixed_atan2.cpp re-checks
// a 2e5-point subset against 9e-6.
[[nodiscard]] std::int32_t atan2_q16(std::int32_t y, std::int32_t x);

// Radians Q16.16 -> degrees Q16.16, rounded to nearest (ties away from zero).
// 180/pi in Q25: round(180/pi * 2^25) = 1922527338 (python3 -c "import math; print(round(180/math.pi*2**25))");
// its rounding (0.44 / 2^25) adds < 0.003 LSB for |angle| <= pi, < 0.5 LSB at the saturation limit.
// Product: |rad| <= 2^31 times 1922527338 < 2^31 -> < 2^62, fits int64.
// Saturates to the int32 range for |rad_q16| > ~37.48e6 (|angle| > ~572 rad); any angle from
// atan2_q16 (|.| <= pi) is far inside.
[[nodiscard]] constexpr std::int32_t degrees_q16_from_radians_q16(std::int32_t rad_q16) {
    constexpr std::int64_t kDegPerRadQ25 = 1922527338;
    const std::int64_t product = static_cast<std::int64_t>(rad_q16) * kDegPerRadQ25;  // Q41
    const std::int64_t magnitude = ((product < 0 ? -product : product) + (std::int64_t{1} << 24)) >> 25;
    const std::int64_t deg = product < 0 ? -magnitude : magnitude;
    if (deg > INT32_MAX) return INT32_MAX;
    if (deg < INT32_MIN) return INT32_MIN;
    return static_cast<std::int32_t>(deg);
}

// Degrees Q16.16 -> radians Q16.16, rounded to nearest (ties away from zero). Never overflows:
// the factor pi/180 < 1. pi/180 in Q36: round(pi/180 * 2^36) = 1199381129, whose rounding
// (0.29 / 2^36) adds < 0.01 LSB over the whole int32 range.
// Product: |deg| <= 2^31 times 1199381129 < 2^31 -> < 2^62, fits int64.
[[nodiscard]] constexpr std::int32_t radians_q16_from_degrees_q16(std::int32_t deg_q16) {
    constexpr std::int64_t kRadPerDegQ36 = 1199381129;
    const std::int64_t product = static_cast<std::int64_t>(deg_q16) * kRadPerDegQ36;  // Q52
    const std::int64_t magnitude = ((product < 0 ? -product : product) + (std::int64_t{1} << 35)) >> 36;
    return static_cast<std::int32_t>(product < 0 ? -magnitude : magnitude);
}

}  // namespace slv::fixed
