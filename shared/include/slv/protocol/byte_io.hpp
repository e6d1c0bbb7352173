#pragma once
// Little-endian byte-by-byte writing and reading of packet fields (no memcpy of structs, so the
// bytes do not depend on the compiler's layout or the machine's byte order).
#include <cstddef>
#include <cstdint>
#include <span>

namespace slv::protocol {

// Writes into a caller's span; a write past its end is dropped and sets overflow().
class ByteWriter {
public:
    explicit ByteWriter(std::span<std::uint8_t> out) : out_(out) {}

    void u8(std::uint8_t value) {
        if (pos_ < out_.size()) {
            out_[pos_++] = value;
        } else {
            overflow_ = true;
        }
    }
    void u16(std::uint16_t value) { put(value, 2); }
    void u24(std::uint32_t value) { put(value, 3); }
    void u32(std::uint32_t value) { put(value, 4); }
    void u64(std::uint64_t value) { put(value, 8); }
    void i32(std::int32_t value) { put(static_cast<std::uint32_t>(value), 4); }

    [[nodiscard]] std::size_t size() const { return pos_; }
    [[nodiscard]] bool overflow() const { return overflow_; }

private:
    void put(std::uint64_t value, int bytes) {
        for (int i = 0; i < bytes; ++i) u8(static_cast<std::uint8_t>(value >> (8 * i)));
    }

    std::span<std::uint8_t> out_;
    std::size_t pos_ = 0;
    bool overflow_ = false;
};

// Reads from a span; a read past its end gives 0 and sets short_read().
class ByteReader {
public:
    explicit ByteReader(std::span<const std::uint8_t> in) : in_(in) {}

    std::uint8_t u8() {
        if (pos_ < in_.size()) return in_[pos_++];
        short_read_ = true;
        return 0;
    }
    std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
    std::uint32_t u24() { return static_cast<std::uint32_t>(get(3)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
    std::uint64_t u64() { return get(8); }
    std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(get(4))); }

    [[nodiscard]] std::size_t position() const { return pos_; }
    [[nodiscard]] std::size_t remaining() const { return pos_ < in_.size() ? in_.size() - pos_ : 0; }
    [[nodiscard]] bool short_read() const { return short_read_; }

private:
    std::uint64_t get(int bytes) {
        std::uint64_t value = 0;
        for (int i = 0; i < bytes; ++i) value |= std::uint64_t{u8()} << (8 * i);
        return value;
    }

    std::span<const std::uint8_t> in_;
    std::size_t pos_ = 0;
    bool short_read_ = false;
};

}  // namespace slv::protocol
