#include "slv/recording/crc32.hpp"

#include <array>

namespace slv::recording {
namespace {

constexpr std::array<std::uint32_t, 256> make_table() {
    std::array<std::uint32_t, 256> table{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        table[i] = c;
    }
    return table;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();
constexpr std::uint32_t kReflectedPoly = 0xEDB88320u;

// a * b modulo the CRC polynomial, in the reflected bit order of the register (bit 31 is x^0).
constexpr std::uint32_t multiply_mod(std::uint32_t a, std::uint32_t b) {
    std::uint32_t product = 0;
    for (std::uint32_t bit = 1u << 31; bit != 0; bit >>= 1) {
        if ((a & bit) != 0) product ^= b;
        b = (b & 1u) != 0 ? (b >> 1) ^ kReflectedPoly : b >> 1;  // b *= x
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

void Crc32::update(std::span<const std::uint8_t> bytes) {
    std::uint32_t c = state_;
    for (std::uint8_t b : bytes) c = kTable[(c ^ b) & 0xFFu] ^ (c >> 8);
    state_ = c;
}

std::uint32_t crc32_register_update(std::uint32_t reg, std::span<const std::uint8_t> bytes) {
    for (std::uint8_t b : bytes) reg = kTable[(reg ^ b) & 0xFFu] ^ (reg >> 8);
    return reg;
}

std::uint32_t crc32_between(std::uint32_t reg_at_begin, std::uint32_t reg_at_end, std::uint64_t length) {
    // reg_at_end = reg_at_begin * x^(8 length) + bare(span); the CRC starts from 0xFFFFFFFF instead.
    const std::uint32_t factor = zero_bytes_factor(length);
    return multiply_mod(factor, reg_at_begin ^ 0xFFFFFFFFu) ^ reg_at_end ^ 0xFFFFFFFFu;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    Crc32 crc;
    crc.update(bytes);
    return crc.value();
}

}  // namespace slv::recording
