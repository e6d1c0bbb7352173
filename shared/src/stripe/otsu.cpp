#include "slv/stripe/otsu.hpp"

#include <cstring>

#include "word_loads.hpp"

namespace slv::stripe {
namespace {

// The between-class variance comparison needs N^2 * D exactly, with N < 2^50 and D < 2^42
// (products up to 2^142), and the target has no 128-bit type: 128- and 192-bit unsigned values
// as 64-bit words, low word first, built from 32 x 32 -> 64 multiplies (UMULL on the M7).
struct U128 {
    std::uint64_t lo;
    std::uint64_t hi;
};
struct U192 {
    std::uint64_t w0;
    std::uint64_t w1;
    std::uint64_t w2;
};

U128 multiply(std::uint64_t a, std::uint64_t b) {
    constexpr std::uint64_t low = 0xFFFFFFFFULL;
    const std::uint64_t p00 = (a & low) * (b & low);
    const std::uint64_t p01 = (a & low) * (b >> 32);
    const std::uint64_t p10 = (a >> 32) * (b & low);
    const std::uint64_t p11 = (a >> 32) * (b >> 32);
    const std::uint64_t middle = (p00 >> 32) + (p01 & low) + (p10 & low);  // < 3 * 2^32
    return U128{(p00 & low) | (middle << 32), p11 + (p01 >> 32) + (p10 >> 32) + (middle >> 32)};
}

// a * d, for a < 2^128 and d < 2^64 (a product below 2^192).
U192 multiply(const U128& a, std::uint64_t d) {
    const U128 low = multiply(a.lo, d);
    const U128 high = multiply(a.hi, d);
    const std::uint64_t w1 = low.hi + high.lo;
    return U192{low.lo, w1, high.hi + (w1 < low.hi ? 1U : 0U)};
}

bool greater(const U192& a, const U192& b) {
    if (a.w2 != b.w2) return a.w2 > b.w2;
    if (a.w1 != b.w1) return a.w1 > b.w1;
    return a.w0 > b.w0;
}

std::uint8_t rounded_mean(std::uint64_t sum, std::uint64_t count) {
    return static_cast<std::uint8_t>((sum + count / 2) / count);
}

}  // namespace

namespace {

// Every second (step 2) or fourth (step 4) pixel of a row from column 0: bytes 0 and 2, or byte
// 0, of each word.
template <unsigned step>
void histogram_of_sampled_columns(const std::uint8_t* p, std::uint16_t width, Histogram& histogram) {
    static_assert(step == 2 || step == 4);
    const std::uint8_t* const end = p + width;
#if defined(__ARM_FEATURE_SIMD32)
    if (detail::word_aligned(p)) {
        for (const std::uint8_t* const end16 = p + (width & ~15U); p != end16;) {
            const detail::Words4 w = detail::load_words4(p);
            ++histogram[w.a & 0xFFU];
            ++histogram[w.b & 0xFFU];
            ++histogram[w.c & 0xFFU];
            ++histogram[w.d & 0xFFU];
            if constexpr (step == 2) {
                ++histogram[(w.a >> 16) & 0xFFU];
                ++histogram[(w.b >> 16) & 0xFFU];
                ++histogram[(w.c >> 16) & 0xFFU];
                ++histogram[(w.d >> 16) & 0xFFU];
            }
        }
    }
#endif
    for (; p < end; p += step) {
        ++histogram[*p];
    }
}

}  // namespace

void histogram_of_rows(const image::ImageView& image, RowRange rows, Histogram& histogram, std::uint8_t row_step, bool accumulate,
                       std::uint8_t column_step) {
    if (!accumulate) {
        histogram.fill(0U);
    }
    if (column_step == 2 || column_step == 4) {
        for (std::uint32_t v = rows.top; v <= rows.bottom; v += row_step) {
            const std::uint8_t* row = image.row(static_cast<std::uint16_t>(v));
            if (column_step == 2) {
                histogram_of_sampled_columns<2>(row, image.width, histogram);
            } else {
                histogram_of_sampled_columns<4>(row, image.width, histogram);
            }
        }
        return;
    }
#if defined(__ARM_FEATURE_SIMD32)
    // Cortex-M7: one table, updated in place (four instructions a pixel: extract, load, add,
    // store; the host's partial tables below cost a fifth more here in their index offsets).
    // Counts < 2^21.
    for (std::uint32_t v = rows.top; v <= rows.bottom; v += row_step) {
        const std::uint8_t* p = image.row(static_cast<std::uint16_t>(v));
        const std::uint8_t* const end = p + image.width;
        for (const std::uint8_t* const end4 = p + (image.width & ~3U); p != end4; p += 4) {
            std::uint32_t a = 0;
            std::memcpy(&a, p, 4);
            ++histogram[a & 0xFFU];
            ++histogram[(a >> 8) & 0xFFU];
            ++histogram[(a >> 16) & 0xFFU];
            ++histogram[a >> 24];
        }
        for (; p != end; ++p) {
            ++histogram[*p];
        }
    }
#else
    // Four interleaved partial histograms: a region is mostly a few background gray values, and
    // with one table each increment waits for the previous store to the same bin (a store-to-load
    // stall on the host). Partial counts < 2^21 each; the merged ones too.
    std::array<std::uint32_t, 4 * 256> partial{};
    for (std::uint32_t v = rows.top; v <= rows.bottom; v += row_step) {
        const std::uint8_t* p = image.row(static_cast<std::uint16_t>(v));
        const std::uint8_t* const end = p + image.width;
        for (const std::uint8_t* const end8 = p + (image.width & ~7U); p != end8; p += 8) {
            std::uint32_t a = 0;
            std::uint32_t b = 0;
            std::memcpy(&a, p, 4);
            std::memcpy(&b, p + 4, 4);
            ++partial[a & 0xFFU];
            ++partial[256U + ((a >> 8) & 0xFFU)];
            ++partial[512U + ((a >> 16) & 0xFFU)];
            ++partial[768U + (a >> 24)];
            ++partial[b & 0xFFU];
            ++partial[256U + ((b >> 8) & 0xFFU)];
            ++partial[512U + ((b >> 16) & 0xFFU)];
            ++partial[768U + (b >> 24)];
        }
        for (; p != end; ++p) {
            ++partial[*p];
        }
    }
    for (std::size_t g = 0; g < 256; ++g) {
        histogram[g] += partial[g] + partial[256 + g] + partial[512 + g] + partial[768 + g];
    }
#endif
}

OtsuResult otsu_threshold(const Histogram& histogram) {
    std::uint64_t total = 0;      // < 2^21
    std::uint64_t total_sum = 0;  // < 255 * 2^21 < 2^29
    for (std::uint32_t g = 0; g < 256; ++g) {
        total += histogram[g];
        total_sum += std::uint64_t{g} * histogram[g];
    }
    OtsuResult result;
    // Between-class variance at threshold t is proportional to N^2 / (w0 w1) with
    // N = w0 * total_sum - total * sum0 (|N| < 2^50). Compare N_a^2 * D_b with N_b^2 * D_a exactly.
    U128 best_numerator{0, 0};
    std::uint64_t best_denominator = 1;
    std::uint64_t w0 = 0;
    std::uint64_t sum0 = 0;
    std::uint64_t best_w0 = 0;
    std::uint64_t best_sum0 = 0;
    for (std::uint32_t t = 0; t < 256; ++t) {
        // An empty bin leaves w0 and sum0, so the variance, as at t - 1: never strictly greater.
        if (histogram[t] == 0) {
            continue;
        }
        w0 += histogram[t];
        sum0 += std::uint64_t{t} * histogram[t];
        const std::uint64_t w1 = total - w0;
        if (w0 == 0 || w1 == 0) {
            continue;
        }
        const auto a = static_cast<std::int64_t>(w0 * total_sum);
        const auto b = static_cast<std::int64_t>(total * sum0);
        const auto n = static_cast<std::uint64_t>(a > b ? a - b : b - a);
        const U128 numerator = multiply(n, n);
        const std::uint64_t denominator = w0 * w1;
        if (greater(multiply(numerator, best_denominator), multiply(best_numerator, denominator))) {
            best_numerator = numerator;
            best_denominator = denominator;
            result.threshold = static_cast<std::uint8_t>(t);
            result.separable = true;
            best_w0 = w0;
            best_sum0 = sum0;
        }
    }
    if (result.separable) {
        result.background_mean = rounded_mean(best_sum0, best_w0);
        result.foreground_mean = rounded_mean(total_sum - best_sum0, total - best_w0);
    }
    return result;
}

RunThresholds hysteresis_thresholds(const OtsuResult& otsu, std::uint16_t low_threshold_q8, std::uint8_t min_contrast) {
    // (threshold - background) <= 255, times <= 256: < 2^16. background + 2 x 255 < 2^10.
    const unsigned low = otsu.background_mean + ((unsigned{otsu.threshold} - otsu.background_mean) * low_threshold_q8 + 128U) / 256U;
    const unsigned cap = otsu.background_mean + 2U * min_contrast;
    const unsigned capped = otsu.threshold < cap ? otsu.threshold : cap;
    // low <= threshold (q8 <= 256): both fit a byte.
    return RunThresholds{static_cast<std::uint8_t>(low), static_cast<std::uint8_t>(capped > low ? capped : low)};
}

}  // namespace slv::stripe
