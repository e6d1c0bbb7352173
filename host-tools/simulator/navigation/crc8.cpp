#include "slv/sim/navigation/crc8.hpp"

#include <cstdio>

namespace slv::sim {

std::uint8_t crc8Dvl(std::string_view bytes)
{
    std::uint8_t crc = 0x00;
    for (const char c : bytes) {
        crc = static_cast<std::uint8_t>(crc ^ static_cast<std::uint8_t>(c));
        for (int bit = 0; bit < 8; ++bit) {
            const bool top = (crc & 0x80U) != 0;
            crc = static_cast<std::uint8_t>(crc << 1U);
            if (top) {
                crc = static_cast<std::uint8_t>(crc ^ 0x07U);
            }
        }
    }
    return crc;
}

std::string withDvlChecksum(std::string_view body)
{
    char suffix[4];
    std::snprintf(suffix, sizeof(suffix), "*%02x", static_cast<unsigned>(crc8Dvl(body)));
    std::string line(body);
    line += suffix;
    return line;
}

} // namespace slv::sim
