// The shared core's CRC-32 (the device's sheet tables are checked with it): the standard check
// value, and the same result in pieces as in one.
#include <catch2/catch.hpp>

#include <cstdint>
#include <span>

#include "slv/checksum/crc32.hpp"

TEST_CASE("crc32: the IEEE check value, and pieces give the whole", "[checksum]") {
    const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    CHECK(slv::checksum::crc32(digits) == 0xCBF43926u);
    CHECK(slv::checksum::crc32(std::span<const std::uint8_t>{}) == 0u);
    slv::checksum::Crc32 pieces;
    pieces.update(std::span(digits, 4));
    pieces.update(std::span(digits + 4, 5));
    CHECK(pieces.value() == 0xCBF43926u);
    const std::uint8_t zeros[4] = {0, 0, 0, 0};
    CHECK(slv::checksum::crc32(zeros) == 0x2144DF1Cu);
}
