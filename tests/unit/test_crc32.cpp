// The product's one CRC-32 (shared/checksum/): the standard check values, the same result in
// pieces as in one, the bitwise and the table variant equal on the same vectors (both run on the
// host and on the Cortex-M7, whichever this build's Crc32 uses), and crc32_between.
#include <catch2/catch.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "slv/checksum/crc32.hpp"

using namespace slv::checksum;

TEST_CASE("crc32: the IEEE check value, and pieces give the whole", "[checksum]") {
    const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    CHECK(crc32(digits) == 0xCBF43926u);
    CHECK(crc32(std::span<const std::uint8_t>{}) == 0u);
    Crc32 pieces;
    pieces.update(std::span(digits, 4));
    pieces.update(std::span(digits + 4, 5));
    CHECK(pieces.value() == 0xCBF43926u);
    const std::uint8_t zeros[4] = {0, 0, 0, 0};
    CHECK(crc32(zeros) == 0x2144DF1Cu);
}

TEST_CASE("crc32: the bitwise and the table variant agree on the same vectors", "[checksum]") {
    const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    for (auto* update : {&crc32_register_update_bitwise, &crc32_register_update_table}) {
        CHECK((update(0xFFFFFFFFu, std::span<const std::uint8_t>(digits)) ^ 0xFFFFFFFFu) == 0xCBF43926u);
        const std::uint8_t a[] = {'a'};
        CHECK((update(0xFFFFFFFFu, std::span<const std::uint8_t>(a)) ^ 0xFFFFFFFFu) == 0xE8B7BE43u);
        const std::uint8_t ff[4] = {0xFF, 0xFF, 0xFF, 0xFF};
        CHECK((update(0xFFFFFFFFu, std::span<const std::uint8_t>(ff)) ^ 0xFFFFFFFFu) == 0xFFFFFFFFu);
    }
    std::vector<std::uint8_t> bytes(4096);
    std::uint32_t x = 1;
    for (auto& b : bytes) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 16);
    for (std::uint32_t reg : {0u, 0xFFFFFFFFu, 0x12345678u}) {
        CHECK(crc32_register_update_bitwise(reg, bytes) == crc32_register_update_table(reg, bytes));
        CHECK(crc32_register_update(reg, bytes) == crc32_register_update_table(reg, bytes));
    }
    INFO("this build's Crc32 uses the table: " << crc32_uses_table());
    CHECK(crc32(bytes) == (crc32_register_update_bitwise(0xFFFFFFFFu, bytes) ^ 0xFFFFFFFFu));
}

TEST_CASE("crc32_between: a span's CRC from the register at its ends", "[checksum]") {
    std::vector<std::uint8_t> bytes(3000);
    std::uint32_t x = 7;
    for (auto& b : bytes) b = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);
    const std::size_t spans[][2] = {{0, 0}, {0, 9}, {5, 6}, {100, 2999}, {1234, 3000}, {0, 3000}};
    for (const auto& s : spans) {
        INFO("span " << s[0] << ".." << s[1]);
        const std::span<const std::uint8_t> all(bytes);
        const std::uint32_t at_begin = crc32_register_update(0, all.first(s[0]));
        const std::uint32_t at_end = crc32_register_update(0, all.first(s[1]));
        CHECK(crc32_between(at_begin, at_end, s[1] - s[0]) == crc32(all.subspan(s[0], s[1] - s[0])));
    }
    const std::uint8_t digits[] = {'x', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
    const std::uint32_t begin = crc32_register_update(0, std::span(digits, 1));
    CHECK(crc32_between(begin, crc32_register_update(0, digits), 9) == 0xCBF43926u);
}
