#include "slv/stripe/row_sums.hpp"

#include <cstring>

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#endif

namespace slv::stripe {

std::uint32_t sum_row(const std::uint8_t* row, std::uint16_t width) {
    std::uint32_t sum = 0;
    const std::uint8_t* p = row;
    const std::uint8_t* const end = row + width;
#if defined(__ARM_FEATURE_SIMD32)
    // Cortex-M7: one USADA8 adds four bytes (|x - 0| summed), four words per iteration. memcpy
    // into scalars compiles to word loads and keeps unaligned views legal.
    for (const std::uint8_t* const end16 = row + (width & ~15U); p != end16; p += 16) {
        std::uint32_t a = 0;
        std::uint32_t b = 0;
        std::uint32_t c = 0;
        std::uint32_t d = 0;
        std::memcpy(&a, p, 4);
        std::memcpy(&b, p + 4, 4);
        std::memcpy(&c, p + 8, 4);
        std::memcpy(&d, p + 12, 4);
        sum = __usada8(a, 0U, sum);
        sum = __usada8(b, 0U, sum);
        sum = __usada8(c, 0U, sum);
        sum = __usada8(d, 0U, sum);
    }
#endif
    for (; p != end; ++p) {
        sum += *p;
    }
    return sum;
}

void sum_rows(const image::ImageView& image, std::uint32_t* sums) {
    for (std::uint16_t v = 0; v < image.height; ++v) {
        sums[v] = sum_row(image.row(v), image.width);
    }
}

}  // namespace slv::stripe
