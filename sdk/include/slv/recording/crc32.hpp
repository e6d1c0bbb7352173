#pragma once
// CRC-32 (IEEE 802.3, as zlib and PNG: reflected polynomial 0xEDB88320, init and xorout
// 0xFFFFFFFF; check value of "123456789" is 0xCBF43926), table driven.
#include <cstddef>
#include <cstdint>
#include <span>

namespace slv::recording {

class Crc32 {
public:
    void update(std::span<const std::uint8_t> bytes);
    [[nodiscard]] std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

private:
    std::uint32_t state_ = 0xFFFFFFFFu;
};

[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes);

// The bare CRC register (no initial value, no final xor) run over a stream: reg(0) = 0, then
// crc32_register_update per byte. It is linear, so the CRC-32 of any span of the stream follows
// from the register at the span's two ends and its length, without reading the span again
// (the recording reader checks overlapping candidate records this way in linear time).
[[nodiscard]] std::uint32_t crc32_register_update(std::uint32_t reg, std::span<const std::uint8_t> bytes);
[[nodiscard]] std::uint32_t crc32_between(std::uint32_t reg_at_begin, std::uint32_t reg_at_end, std::uint64_t length);

}  // namespace slv::recording
