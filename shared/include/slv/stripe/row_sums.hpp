#pragma once
// Eq. 2's input: the sum of gray values of every row (along u).
#include <cstdint>

#include "slv/image/image_view.hpp"

namespace slv::stripe {

// Sum of one row's gray values. At most 1280 x 255 = 326400 < 2^19: no overflow in uint32.
[[nodiscard]] std::uint32_t sum_row(const std::uint8_t* row, std::uint16_t width);

// sums[v] = sum of row v, for every row of the image. sums must hold image.height entries.
void sum_rows(const image::ImageView& image, std::uint32_t* sums);

}  // namespace slv::stripe
