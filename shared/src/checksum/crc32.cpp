#include "slv/checksum/crc32.hpp"

#include <array>

#ifndef SLV_CRC32_TABLE
#define SLV_CRC32_TABLE 0
#endif

namespace slv::checksum {
namespace {

constexpr std::uint32_t kReflectedPoly = 0xEDB88320u;

// One bit of the register: the whole definition of the CRC; the table is made of it.
constexpr std::uint32_t bit_step(std::uint32_t reg) { return (reg >> 1) ^ (kReflectedPoly & (0u - (reg & 1u))); }

constexpr std::array<std::uint32_t, 256> make_table() {
    std::array<std::uint32_t, 256> table{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int bit = 0; bit < 8; ++bit) c = bit_step(c);
        table[i] = c;
    }
    return table;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

// a * b modulo the CRC polynomial, in the reflected bit order of the register (bit 31 is x^0).
std::uint32_t multiply_mod(std::uint32_t a, std::uint32_t b) {
    std::uint32_t product = 0;
    for (std::uint32_t bit = 1u << 31; bit != 0; bit >>= 1) {
        if ((a & bit) != 0) product ^= b;
        b = bit_step(b);  // b *= x
    }
    return product;
}

// x^(8 n) modulo the polynomial: what feeding n zero bytes multiplies the register by.
std::uint32_t zero_bytes_factor(std::uint64_t n) {
    std::uint32_t factor = 1u << 31;  // x^0
    std::uint32_t square = 1u << 23;  // x^8: one byte
    for (; n != 0; n >>= 1) {
        if ((n & 1u) != 0) factor = multiply_mod(factor, square);
        square = multiply_mod(square, square);
    }
    return factor;
}

}  // namespace

std::uint32_t crc32_register_update_bitwise(std::uint32_t reg, std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t byte : bytes) {
        reg ^= byte;
        for (int bit = 0; bit < 8; ++bit) reg = bit_step(reg);
    }
    return reg;
}

std::uint32_t crc32_register_update_table(std::uint32_t reg, std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t byte : bytes) reg = kTable[(reg ^ byte) & 0xFFu] ^ (reg >> 8);
    return reg;
}

std::uint32_t crc32_register_update(std::uint32_t reg, std::span<const std::uint8_t> bytes) {
    if constexpr (SLV_CRC32_TABLE != 0) {
        return crc32_register_update_table(reg, bytes);
    } else {
        return crc32_register_update_bitwise(reg, bytes);
    }
}

bool crc32_uses_table() { return SLV_CRC32_TABLE != 0; }

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    Crc32 crc;
    crc.update(bytes);
    return crc.value();
}

std::uint32_t crc32_between(std::uint32_t reg_at_begin, std::uint32_t reg_at_end, std::uint64_t length) {
    // reg_at_end = reg_at_begin * x^(8 length) + bare(span); the CRC starts from 0xFFFFFFFF instead.
    const std::uint32_t factor = zero_bytes_factor(length);
    return multiply_mod(factor, reg_at_begin ^ 0xFFFFFFFFu) ^ reg_at_end ^ 0xFFFFFFFFu;
}

}  // namespace slv::checksum
