// Smoke test of the toolchain and of the test harness itself, on the host and on the target:
// the fixed-width integer facts that bit-identical fixed-point code relies on.
#include <catch2/catch.hpp>

#include <climits>
#include <cstdint>
#include <limits>

namespace {

// Kept out of constant folding, so that the target's own instructions compute the results.
template <typename T>
T opaque(T value) {
    volatile T v = value;
    return v;
}

}  // namespace

TEST_CASE("fixed-width integer types have their exact sizes", "[smoke]") {
    STATIC_REQUIRE(CHAR_BIT == 8);
    STATIC_REQUIRE(sizeof(std::int8_t) == 1);
    STATIC_REQUIRE(sizeof(std::int16_t) == 2);
    STATIC_REQUIRE(sizeof(std::int32_t) == 4);
    STATIC_REQUIRE(sizeof(std::int64_t) == 8);
    STATIC_REQUIRE(std::numeric_limits<std::int32_t>::min() == -2147483647 - 1);
}

TEST_CASE("int64 multiply, shift and divide give the same bits everywhere", "[smoke]") {
    const std::int64_t a = opaque<std::int64_t>(-1234567891011LL);
    const std::int64_t b = opaque<std::int64_t>(98765);
    CHECK(a * b == -121932097755701415LL);
    // Arithmetic right shift of negative values (implementation-defined before C++20, defined since).
    CHECK((a >> 7) == -9645061649LL);
    CHECK((opaque<std::int32_t>(-5) >> 1) == -3);
    // Division truncates toward zero; % keeps the dividend's sign.
    CHECK(a / b == -12500054LL);
    CHECK(a % b == -57701LL);
    CHECK(opaque<std::int32_t>(-7) / 2 == -3);
    CHECK(opaque<std::int32_t>(-7) % 2 == -1);
}

TEST_CASE("unsigned arithmetic wraps modulo 2^N", "[smoke]") {
    const std::uint32_t max32 = opaque<std::uint32_t>(0xFFFFFFFFu);
    CHECK(static_cast<std::uint32_t>(max32 + 1u) == 0u);
    const std::uint64_t big = opaque<std::uint64_t>(0xFFFFFFFFull);
    CHECK(big * big == 0xFFFFFFFE00000001ull);
    CHECK((opaque<std::uint64_t>(1) << 63) == 0x8000000000000000ull);
    // uint16 * uint16 promotes to int and would overflow it (UB): widen to uint32 first.
    const std::uint16_t h = opaque<std::uint16_t>(0xFFFF);
    CHECK(static_cast<std::uint32_t>(h) * h == 4294836225u);
}
