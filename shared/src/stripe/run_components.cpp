#include "slv/stripe/run_components.hpp"

#include <cstring>

#include "word_loads.hpp"

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace slv::stripe {
namespace {

// First column >= u whose pixel is > threshold (or width). Most of a stripe region is background:
// skipping many pixels per test (32 on the M7, 16 on x86) is what keeps the run search cheap.
std::uint16_t next_above(const std::uint8_t* row, std::uint16_t u, std::uint16_t width, std::uint8_t threshold) {
#if defined(__ARM_FEATURE_SIMD32)
    const std::uint32_t limit = 0x01010101U * threshold;
    // 32 pixels per test (one LDM, eight UQSUB8: 0.6 instructions a pixel, against 2.2 for a word
    // per test) from the first 32-byte boundary, reached by bytes to a word and words from there;
    // a test that finds a pixel leaves it to the word test below.
    if (detail::word_aligned(row)) {
        for (; (u & 3U) != 0 && u < width; u = static_cast<std::uint16_t>(u + 1)) {
            if (row[u] > threshold) return u;
        }
        for (; (u & 31U) != 0 && u + 4U <= width; u = static_cast<std::uint16_t>(u + 4)) {
            std::uint32_t w = 0;
            std::memcpy(&w, row + u, 4);
            if (__uqsub8(w, limit) != 0) break;
        }
        if ((u & 31U) == 0) {
            const std::uint8_t* p = row + u;
            const std::uint8_t* const end32 = row + (width & ~31U);
            while (p < end32) {
                const detail::Words8 w = detail::load_words8(p);
                if ((__uqsub8(w.low.a, limit) | __uqsub8(w.low.b, limit) | __uqsub8(w.low.c, limit) | __uqsub8(w.low.d, limit) |
                     __uqsub8(w.high.a, limit) | __uqsub8(w.high.b, limit) | __uqsub8(w.high.c, limit) |
                     __uqsub8(w.high.d, limit)) != 0) {
                    p -= 32;
                    break;
                }
            }
            u = static_cast<std::uint16_t>(p - row);
        }
    }
    for (; u + 4 <= width; u = static_cast<std::uint16_t>(u + 4)) {
        std::uint32_t w = 0;
        std::memcpy(&w, row + u, 4);
        if (__uqsub8(w, limit) != 0) {  // some byte exceeds the threshold
            break;
        }
    }
#elif defined(__SSE2__)
    // x86: sixteen pixels per test; saturating subtract leaves a non-zero byte where gray > t.
    const __m128i limit = _mm_set1_epi8(static_cast<char>(threshold));
    const __m128i zero = _mm_setzero_si128();
    for (; u + 16 <= width; u = static_cast<std::uint16_t>(u + 16)) {
        const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + u));
        if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(w, limit), zero)) != 0xFFFF) {
            break;
        }
    }
#else
    // Byte-wise "has a byte > t" on eight bytes (exact for t < 128): adding 127 - t sets a byte's
    // top bit when the byte is > t, or'ing the byte in catches those already >= 128.
    if (threshold < 128) {
        const std::uint64_t ones = 0x0101010101010101ULL;
        const std::uint64_t add = ones * (127U - threshold);
        const std::uint64_t low7 = ones * 0x7FU;
        for (; u + 8 <= width; u = static_cast<std::uint16_t>(u + 8)) {
            std::uint64_t w = 0;
            std::memcpy(&w, row + u, 8);
            if ((((w & low7) + add) | w) & (ones * 0x80U)) {
                break;
            }
        }
    }
#endif
    while (u < width && row[u] <= threshold) {
        ++u;
    }
    return u;
}

}  // namespace

std::uint16_t RunComponents::find_root(std::uint16_t i) {
    while (root_[i] != i) {
        root_[i] = root_[root_[i]];  // path halving
        i = root_[i];
    }
    return i;
}

void RunComponents::join(std::uint16_t a, std::uint16_t b) {
    const std::uint16_t ra = find_root(a);
    const std::uint16_t rb = find_root(b);
    // The smaller index becomes the root, so labels do not depend on join order.
    if (ra < rb) {
        root_[rb] = ra;
    } else if (rb < ra) {
        root_[ra] = rb;
    }
}

bool RunComponents::label(const image::ImageView& image, RowRange rows, RunThresholds thresholds) {
    const std::uint8_t threshold = thresholds.low;
    high_ = thresholds.high;
    run_count_ = 0;
    components_ = 0;
    components_kept_ = 0;
    std::uint16_t previous_begin = 0;  // runs of the previous row: [previous_begin, previous_end)
    std::uint16_t previous_end = 0;
    for (std::uint32_t v = rows.top; v <= rows.bottom; ++v) {
        const std::uint8_t* row = image.row(static_cast<std::uint16_t>(v));
        const std::uint16_t row_begin = run_count_;
        std::uint16_t u = next_above(row, 0, image.width, threshold);
        while (u < image.width) {
            const std::uint16_t first = u;
            std::uint8_t brightest = 0;
            while (u < image.width && row[u] > threshold) {
                brightest = row[u] > brightest ? row[u] : brightest;
                ++u;
            }
            if (run_count_ == kMaxRuns) {
                run_count_ = 0;
                return false;
            }
            const std::uint16_t index = run_count_++;
            runs_[index] = PixelRun{static_cast<std::uint16_t>(v), first, static_cast<std::uint16_t>(u - 1), brightest};
            root_[index] = index;
            u = next_above(row, u, image.width, threshold);
        }
        // 8-connectivity: runs of adjacent rows touch if their column spans, widened by one, overlap.
        // Both lists are sorted by column, so one merge pass finds every touching pair.
        std::uint16_t p = previous_begin;
        for (std::uint16_t c = row_begin; c < run_count_; ++c) {
            while (p < previous_end && runs_[p].last + 1 < runs_[c].first) {
                ++p;
            }
            for (std::uint16_t q = p; q < previous_end && runs_[q].first <= runs_[c].last + 1; ++q) {
                join(c, q);
            }
        }
        previous_begin = row_begin;
        previous_end = run_count_;
    }
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        area_[i] = 0;
        brightest_[i] = 0;
    }
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        root_[i] = find_root(i);
        if (root_[i] == i) {
            ++components_;
        }
        area_[root_[i]] += std::uint32_t{runs_[i].last} - runs_[i].first + 1U;
        if (runs_[i].brightest > brightest_[root_[i]]) {
            brightest_[root_[i]] = runs_[i].brightest;
        }
    }
    return true;
}

void RunComponents::filter_by_area(std::uint16_t min_area) {
    components_kept_ = 0;
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        kept_[i] = area_[root_[i]] >= min_area && brightest_[root_[i]] > high_ ? 1 : 0;
        if (root_[i] == i && kept_[i] != 0) {
            ++components_kept_;
        }
    }
}

}  // namespace slv::stripe
