#include "slv/stripe/row_sums.hpp"

#include <cstring>

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#endif

namespace slv::stripe {

std::uint32_t sum_row(const std::uint8_t* row, std::uint16_t width) {
    std::uint32_t sum = 0;
    std::uint16_t u = 0;
#if defined(__ARM_FEATURE_SIMD32)
    // Cortex-M7: one USADA8 adds four bytes (|x - 0| summed), two words per iteration. The
    // camera interface delivers rows on word boundaries; memcpy keeps unaligned views legal.
    for (; u + 8 <= width; u = static_cast<std::uint16_t>(u + 8)) {
        std::uint32_t a = 0;
        std::uint32_t b = 0;
        std::memcpy(&a, row + u, 4);
        std::memcpy(&b, row + u + 4, 4);
        sum = __usada8(a, 0U, sum);
        sum = __usada8(b, 0U, sum);
    }
#endif
    for (; u < width; ++u) {
        sum += row[u];
    }
    return sum;
}

void sum_rows(const image::ImageView& image, std::uint32_t* sums) {
    for (std::uint16_t v = 0; v < image.height; ++v) {
        sums[v] = sum_row(image.row(v), image.width);
    }
}

}  // namespace slv::stripe
