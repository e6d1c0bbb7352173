#pragma once
// CRC-32 (IEEE 802.3, as zlib and PNG: reflected polynomial 0xEDB88320, init and xorout
// 0xFFFFFFFF; check value of "123456789" is 0xCBF43926): the product's one implementation. The
// device's sheet tables, the packet protocol's frames and the host's recordings all use it.
//
// Two ways to run the same register step, chosen at compile time (SLV_CRC32_TABLE): bit by bit,
// no table, or a byte at a time through a 256-entry table computed at compile time from that same
// bit step. Every build uses the table (shared/CMakeLists.txt): the host's recordings are hundreds
// of MB, and the device frames every packet it streams (bit by bit, some 60 instructions a byte on
// the M7; the table costs 1 KiB of flash). Both are built everywhere and checked against the same
// vectors on the host and the Cortex-M7 (tests/unit/test_crc32.cpp).
#include <cstdint>
#include <span>

namespace slv::checksum {

// The bare CRC register (no initial value, no final xor) after `bytes`.
[[nodiscard]] std::uint32_t crc32_register_update(std::uint32_t reg, std::span<const std::uint8_t> bytes);
// The two variants behind it, for the tests.
[[nodiscard]] std::uint32_t crc32_register_update_bitwise(std::uint32_t reg, std::span<const std::uint8_t> bytes);
[[nodiscard]] std::uint32_t crc32_register_update_table(std::uint32_t reg, std::span<const std::uint8_t> bytes);
// Whether crc32_register_update uses the table in this build.
[[nodiscard]] bool crc32_uses_table();

class Crc32 {
public:
    void update(std::span<const std::uint8_t> bytes) { state_ = crc32_register_update(state_, bytes); }
    [[nodiscard]] std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

private:
    std::uint32_t state_ = 0xFFFFFFFFu;
};

[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes);

// The register is linear: run over a stream from reg(0) = 0, the CRC-32 of any span of the stream
// follows from the register at the span's two ends and its length, without reading the span
// again (the recording reader checks overlapping candidate records this way in linear time).
[[nodiscard]] std::uint32_t crc32_between(std::uint32_t reg_at_begin, std::uint32_t reg_at_end, std::uint64_t length);

}  // namespace slv::checksum
