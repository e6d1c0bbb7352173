#pragma once
// CRC-32 (IEEE 802.3, as zlib and PNG: reflected polynomial 0xEDB88320, init and xorout
// 0xFFFFFFFF; check value of "123456789" is 0xCBF43926), the shared core's one implementation
// (the device's sheet tables use it). Bitwise, no lookup table: the device checks a few tables at
// start-up, so 1 KiB of table is not worth its flash.
#include <cstdint>
#include <span>

namespace slv::checksum {

class Crc32 {
public:
    void update(std::span<const std::uint8_t> bytes);
    [[nodiscard]] std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

private:
    std::uint32_t state_ = 0xFFFFFFFFu;
};

[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace slv::checksum
