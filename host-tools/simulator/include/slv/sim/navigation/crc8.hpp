#pragma once
// CRC-8 of the DVL A50 serial protocol: polynomial 0x07, init 0x00, not reflected, xorout 0x00
// (CRC-8/SMBUS; check value of "123456789" is 0xF4), written as two lower-case hex digits after '*'.
#include <cstdint>
#include <string>
#include <string_view>

namespace slv::sim {

std::uint8_t crc8Dvl(std::string_view bytes);
// "wrz,..." -> "wrz,...*xx" (no line end).
std::string withDvlChecksum(std::string_view body);

} // namespace slv::sim
