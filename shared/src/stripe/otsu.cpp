#include "slv/stripe/otsu.hpp"

#include <cstring>

namespace slv::stripe {
namespace {

// Unsigned integers of 160 bits as five little-endian 32-bit limbs: the between-class variance
// comparison needs N^2 * D with N < 2^50 and D < 2^40, and the target has no 128-bit type.
using Wide = std::array<std::uint32_t, 5>;

Wide to_wide(std::uint64_t value) {
    return {static_cast<std::uint32_t>(value), static_cast<std::uint32_t>(value >> 32), 0, 0, 0};
}

// a * b, truncated to 160 bits (callers keep the product below 2^160).
Wide multiply(const Wide& a, const Wide& b) {
    Wide product{};
    for (std::size_t i = 0; i < a.size(); ++i) {
        std::uint64_t carry = 0;
        for (std::size_t j = 0; i + j < product.size(); ++j) {
            const std::uint64_t cell = std::uint64_t{a[i]} * b[j] + product[i + j] + carry;
            product[i + j] = static_cast<std::uint32_t>(cell);
            carry = cell >> 32;
        }
    }
    return product;
}

bool greater(const Wide& a, const Wide& b) {
    for (std::size_t i = a.size(); i-- > 0;) {
        if (a[i] != b[i]) {
            return a[i] > b[i];
        }
    }
    return false;
}

std::uint8_t rounded_mean(std::uint64_t sum, std::uint64_t count) {
    return static_cast<std::uint8_t>((sum + count / 2) / count);
}

}  // namespace

void histogram_of_rows(const image::ImageView& image, RowRange rows, Histogram& histogram, std::uint8_t row_step, bool accumulate) {
    // Four interleaved partial histograms: a region is mostly a few background gray values, and
    // with one table each increment waits for the previous store to the same bin (a store-to-load
    // stall on the host). Partial counts < 2^21 each; the merged ones too.
    std::array<std::uint32_t, 4 * 256> partial{};
    for (std::uint32_t v = rows.top; v <= rows.bottom; v += row_step) {
        const std::uint8_t* p = image.row(static_cast<std::uint16_t>(v));
        const std::uint8_t* const end = p + image.width;
        // Eight pixels per two word loads: on the target the bin updates are the whole cost.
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
        histogram[g] = (accumulate ? histogram[g] : 0U) + partial[g] + partial[256 + g] + partial[512 + g] + partial[768 + g];
    }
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
    Wide best_numerator{};
    Wide best_denominator = to_wide(1);
    std::uint64_t w0 = 0;
    std::uint64_t sum0 = 0;
    std::uint64_t best_w0 = 0;
    std::uint64_t best_sum0 = 0;
    for (std::uint32_t t = 0; t < 256; ++t) {
        w0 += histogram[t];
        sum0 += std::uint64_t{t} * histogram[t];
        const std::uint64_t w1 = total - w0;
        if (w0 == 0 || w1 == 0) {
            continue;
        }
        const auto a = static_cast<std::int64_t>(w0 * total_sum);
        const auto b = static_cast<std::int64_t>(total * sum0);
        const auto n = static_cast<std::uint64_t>(a > b ? a - b : b - a);
        const Wide numerator = multiply(to_wide(n), to_wide(n));
        const Wide denominator = to_wide(w0 * w1);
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
