#pragma once
// A read-only view of an 8-bit monochrome frame. Rows may be padded (stride >= width).
#include <cstdint>

namespace slv::image {

inline constexpr std::uint16_t kMaxWidth = 1280;   // sensor width, paper Table I
inline constexpr std::uint16_t kMaxHeight = 1024;  // sensor height

struct ImageView {
    const std::uint8_t* pixels = nullptr;  // row-major, pixels[v * stride + u]
    std::uint16_t width = 0;
    std::uint16_t height = 0;
    std::uint32_t stride = 0;  // bytes from one row to the next

    [[nodiscard]] constexpr const std::uint8_t* row(std::uint16_t v) const { return pixels + std::uint32_t{v} * stride; }
    [[nodiscard]] constexpr std::uint8_t at(std::uint16_t u, std::uint16_t v) const { return row(v)[u]; }
    [[nodiscard]] constexpr bool is_valid() const {
        return pixels != nullptr && width > 0 && height > 0 && width <= kMaxWidth && height <= kMaxHeight && stride >= width;
    }
};

}  // namespace slv::image
