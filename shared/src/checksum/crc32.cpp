#include "slv/checksum/crc32.hpp"

namespace slv::checksum {

void Crc32::update(std::span<const std::uint8_t> bytes) {
    std::uint32_t crc = state_;
    for (const std::uint8_t byte : bytes) {
        crc ^= byte;
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    state_ = crc;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    Crc32 crc;
    crc.update(bytes);
    return crc.value();
}

}  // namespace slv::checksum
