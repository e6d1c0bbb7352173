// slv::fixed::atan2_q16 against std::atan2 in double (double is allowed in tests only).
#include "slv/fixed/atan2.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdint>

namespace {

using slv::fixed::atan2_q16;
using slv::fixed::kHalfPiQ16;
using slv::fixed::kPiQ16;
using slv::fixed::kQuarterPiQ16;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLsb = 1.0 / 65536.0;
// Documented worst case 8.87e-6 rad (see atan2.hpp); the requirement is 2e-5.
constexpr double kDocumentedMaxError = 9.0e-6;

// |atan2_q16(y, x) - atan2(y, x)| in radians, with the difference taken on the circle.
double error_rad(std::int32_t y, std::int32_t x) {
    const double got = atan2_q16(y, x) * kLsb;
    const double want = std::atan2(static_cast<double>(y), static_cast<double>(x));
    double d = got - want;
    if (d > kPi) d -= 2.0 * kPi;
    if (d < -kPi) d += 2.0 * kPi;
    return std::fabs(d);
}

std::int32_t to_int32(double v) {
    if (v >= 2147483647.0) return INT32_MAX;
    if (v <= -2147483648.0) return INT32_MIN;
    return static_cast<std::int32_t>(std::lround(v));
}

std::int32_t rounded_q16(double rad) { return static_cast<std::int32_t>(std::lround(rad * 65536.0)); }

}  // namespace

TEST_CASE("atan2_q16: constants", "[fixed][atan2]") {
    CHECK(kPiQ16 == rounded_q16(kPi));
    CHECK(kHalfPiQ16 == rounded_q16(kPi / 2));
    CHECK(kQuarterPiQ16 == rounded_q16(kPi / 4));
}

TEST_CASE("atan2_q16: axes, diagonals and the origin", "[fixed][atan2]") {
    CHECK(atan2_q16(0, 0) == 0);  // documented convention
    CHECK(atan2_q16(0, 1) == 0);
    CHECK(atan2_q16(0, INT32_MAX) == 0);
    CHECK(atan2_q16(1, 0) == kHalfPiQ16);
    CHECK(atan2_q16(INT32_MAX, 0) == kHalfPiQ16);
    CHECK(atan2_q16(-1, 0) == -kHalfPiQ16);
    CHECK(atan2_q16(INT32_MIN, 0) == -kHalfPiQ16);
    CHECK(atan2_q16(0, -1) == kPiQ16);  // +pi, as std::atan2(+0.0, -1.0)
    CHECK(atan2_q16(0, INT32_MIN) == kPiQ16);
    CHECK(atan2_q16(1, 1) == kQuarterPiQ16);
    CHECK(atan2_q16(-7, 7) == -kQuarterPiQ16);
    CHECK(atan2_q16(5, -5) == 154416);    // 3pi/4 * 2^16 = 154415.56
    CHECK(atan2_q16(-5, -5) == -154416);
    CHECK(atan2_q16(INT32_MIN, INT32_MIN) == -154416);
    CHECK(atan2_q16(INT32_MAX, INT32_MAX) == kQuarterPiQ16);
}

TEST_CASE("atan2_q16: small and large magnitudes, hand-computed", "[fixed][atan2]") {
    // atan2(1, 2) = 0.4636476 rad = 30385.61 LSB; atan2(2, 1) = 1.1071487 rad = 72558.10 LSB.
    CHECK(atan2_q16(1, 2) == 30386);
    CHECK(atan2_q16(2, 1) == 72558);
    CHECK(atan2_q16(1, -2) == 175502);   // pi - 0.4636476 = 2.6779450 rad = 175501.81 LSB
    CHECK(atan2_q16(-1, -2) == -175502);
    CHECK(atan2_q16(-1, 2) == -30386);
    CHECK(atan2_q16(1000000000, 2000000000) == 30386);
    // (2e9, -2e9) and friends: second and fourth quadrant diagonals.
    CHECK(atan2_q16(2000000000, -2000000000) == 154416);
    CHECK(atan2_q16(-2000000000, 2000000000) == -kQuarterPiQ16);
}

TEST_CASE("atan2_q16: INT32_MIN and INT32_MAX combinations", "[fixed][atan2]") {
    const std::int32_t extremes[] = {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX};
    for (const std::int32_t y : extremes) {
        for (const std::int32_t x : extremes) {
            INFO("y=" << y << " x=" << x);
            if (x == 0 && y == 0) continue;
            CHECK(error_rad(y, x) <= kDocumentedMaxError);
        }
    }
    // Tiny angle near -pi: true angle -(pi - 4.66e-10) rounds to -kPiQ16, which is > -pi.
    CHECK(atan2_q16(-1, INT32_MIN) == -kPiQ16);
    CHECK(atan2_q16(1, INT32_MIN) == kPiQ16);
}

TEST_CASE("atan2_q16: worst-case error over a dense sweep", "[fixed][atan2]") {
    double worst = 0.0;
    std::int32_t worst_y = 0;
    std::int32_t worst_x = 0;
    auto record = [&](std::int32_t y, std::int32_t x) {
        if (x == 0 && y == 0) return;
        const double e = error_rad(y, x);
        if (e > worst) {
            worst = e;
            worst_y = y;
            worst_x = x;
        }
    };

    // Every pair in a small box: the coarsest angles, all octants and their boundaries.
    for (std::int32_t y = -40; y <= 40; ++y) {
        for (std::int32_t x = -40; x <= 40; ++x) record(y, x);
    }
    // Circles of radius 10 .. 2^31, 7200 angles each (0.05 degree steps, offset so that the
    // sweep does not only hit nice angles): 12 x 7200 = 86400 points.
    const double radii[] = {10.0, 100.0, 1000.0, 65536.0, 1.0e6, 1.0e7, 1.0e8, 5.0e8,
                            1.0e9, 1.5e9, 2.0e9, 2147483648.0};
    constexpr int kAngles = 7200;
    for (const double r : radii) {
        for (int i = 0; i < kAngles; ++i) {
            const double theta = -kPi + (i + 0.37) * (2.0 * kPi / kAngles);
            record(to_int32(r * std::sin(theta)), to_int32(r * std::cos(theta)));
        }
    }
    // Pseudo-random pairs over the whole int32 range (fixed LCG: the same on every target).
    std::uint32_t state = 12345U;
    auto next = [&state] {
        state = state * 1664525U + 1013904223U;
        return static_cast<std::int32_t>(state);
    };
    for (int i = 0; i < 50000; ++i) {
        const std::int32_t y = next();
        const std::int32_t x = next();
        record(y, x);
        record(y >> 16, x >> 16);  // the same directions at ~2^15 magnitude
    }

    INFO("worst error " << worst << " rad = " << worst / kLsb << " LSB at y=" << worst_y << " x=" << worst_x);
    CHECK(worst <= kDocumentedMaxError);
    CHECK(worst <= 2.0e-5);  // the requirement
}

TEST_CASE("atan2_q16: range and symmetries", "[fixed][atan2]") {
    std::uint32_t state = 777U;
    auto next = [&state] {
        state = state * 1664525U + 1013904223U;
        return static_cast<std::int32_t>(state);
    };
    for (int i = 0; i < 20000; ++i) {
        std::int32_t y = next();
        std::int32_t x = next();
        if (i % 2 == 1) {  // also exercise small magnitudes
            y >>= 24;
            x >>= 24;
        }
        if (y == INT32_MIN || x == INT32_MIN) continue;  // -v not representable
        INFO("y=" << y << " x=" << x);
        const std::int32_t a = atan2_q16(y, x);
        CHECK(a >= -kPiQ16);
        CHECK(a <= kPiQ16);
        // Odd in y: exact, because the magnitude is rounded before the sign is applied
        // (not for y == 0, x < 0: +pi both ways).
        if (y != 0) CHECK(atan2_q16(-y, x) == -a);
        // Mirror in x: atan2(y, -x) = pi - atan2(y, x) for y > 0, within one LSB of rounding.
        if (y > 0) CHECK(std::abs(atan2_q16(y, -x) - (kPiQ16 - a)) <= 1);
        // Swap: atan2(x, y) = pi/2 - atan2(y, x) in the first quadrant, within one LSB.
        if (y > 0 && x > 0) CHECK(std::abs(atan2_q16(x, y) - (kHalfPiQ16 - a)) <= 1);
    }
}

TEST_CASE("atan2_q16: monotonic along a line", "[fixed][atan2]") {
    // y sweeps the whole int32 range at fixed x > 0: the angle must never decrease.
    const std::int32_t xs[] = {1, 1000, 1 << 20, INT32_MAX};
    for (const std::int32_t x : xs) {
        std::int32_t previous = atan2_q16(INT32_MIN, x);
        for (std::int64_t y = std::int64_t{INT32_MIN} + 65521; y <= INT32_MAX; y += 65521) {
            const std::int32_t a = atan2_q16(static_cast<std::int32_t>(y), x);
            INFO("x=" << x << " y=" << y);
            REQUIRE(a >= previous);
            previous = a;
        }
    }
    // And around the octant boundary y == x, where the two branches meet.
    const std::int32_t x = 1500000000;
    std::int32_t previous = atan2_q16(x - 2000, x);
    for (std::int32_t y = x - 1999; y <= x + 2000; ++y) {
        const std::int32_t a = atan2_q16(y, x);
        REQUIRE(a >= previous);
        previous = a;
    }
}

TEST_CASE("degree/radian conversions", "[fixed][atan2]") {
    using slv::fixed::degrees_q16_from_radians_q16;
    using slv::fixed::radians_q16_from_degrees_q16;
    static_assert(radians_q16_from_degrees_q16(180 * 65536) == kPiQ16);
    static_assert(radians_q16_from_degrees_q16(90 * 65536) == kHalfPiQ16);
    static_assert(radians_q16_from_degrees_q16(-45 * 65536) == -kQuarterPiQ16);
    static_assert(degrees_q16_from_radians_q16(0) == 0);
    // kPiQ16 is pi rounded down by 0.42 LSB rad -> 180 deg minus 0.42 * 57.3 LSB = 24 LSB.
    CHECK(std::abs(degrees_q16_from_radians_q16(kPiQ16) - 180 * 65536) <= 25);
    CHECK(degrees_q16_from_radians_q16(-kPiQ16) == -degrees_q16_from_radians_q16(kPiQ16));
    CHECK(degrees_q16_from_radians_q16(65536) == static_cast<std::int32_t>(std::lround(180.0 / kPi * 65536.0)));
    CHECK(radians_q16_from_degrees_q16(30 * 65536) == 34315);  // 0.5235988 rad = 34314.57 LSB
    CHECK(degrees_q16_from_radians_q16(INT32_MAX) == INT32_MAX);  // saturates
    CHECK(degrees_q16_from_radians_q16(INT32_MIN) == INT32_MIN);
    CHECK(radians_q16_from_degrees_q16(INT32_MIN) == static_cast<std::int32_t>(std::lround(-32768.0 * kPi / 180.0 * 65536.0)));

    // Rounded to nearest (0.5 LSB + the documented constant error) against double.
    for (std::int32_t rad = -kPiQ16; rad <= kPiQ16; rad += 7) {
        const double exact = rad * (180.0 / kPi);
        REQUIRE(std::fabs(degrees_q16_from_radians_q16(rad) - exact) <= 0.503);
    }
    for (std::int64_t deg = INT32_MIN; deg <= INT32_MAX; deg += 32771) {
        const double exact = static_cast<double>(deg) * (kPi / 180.0);
        REQUIRE(std::fabs(radians_q16_from_degrees_q16(static_cast<std::int32_t>(deg)) - exact) <= 0.51);
    }
}

TEST_CASE("atan2_q16: bit-exact regression checksum", "[fixed][atan2]") {
    // FNV-1a over 100000 outputs at every magnitude. The value was recorded on x86; the same test
    // on the Cortex-M7 proves the two builds bit-identical. Change only with a deliberate change
    // of the algorithm or table.
    std::uint32_t state = 2024U;
    std::uint32_t hash = 2166136261U;
    for (int i = 0; i < 100000; ++i) {
        state = state * 1664525U + 1013904223U;
        const auto y = static_cast<std::int32_t>(state) >> (i % 31);
        state = state * 1664525U + 1013904223U;
        const auto x = static_cast<std::int32_t>(state) >> ((i / 31) % 31);
        hash = (hash ^ static_cast<std::uint32_t>(atan2_q16(y, x))) * 16777619U;
    }
    CHECK(hash == 3087087729U);
}
