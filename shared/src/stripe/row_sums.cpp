#include "slv/stripe/row_sums.hpp"

#include "word_loads.hpp"

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#endif

namespace slv::stripe {

std::uint32_t sum_row(const std::uint8_t* row, std::uint16_t width) {
    std::uint32_t sum = 0;
    const std::uint8_t* p = row;
    const std::uint8_t* const end = row + width;
#if defined(__ARM_FEATURE_SIMD32)
    // Cortex-M7: one USADA8 adds four bytes (|x - 0| summed); 32 bytes per iteration in one LDM
    // from the first word-aligned byte (0.34 instructions a byte; four LDRs per 16 bytes were 0.63).
    for (; p != end && !detail::word_aligned(p); ++p) {
        sum += *p;
    }
    for (const std::uint8_t* const end32 = p + ((end - p) & ~31); p != end32;) {
        const detail::Words8 w = detail::load_words8(p);
        sum = __usada8(w.low.d, 0U, __usada8(w.low.c, 0U, __usada8(w.low.b, 0U, __usada8(w.low.a, 0U, sum))));
        sum = __usada8(w.high.d, 0U, __usada8(w.high.c, 0U, __usada8(w.high.b, 0U, __usada8(w.high.a, 0U, sum))));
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
