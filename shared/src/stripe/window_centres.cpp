#include "slv/stripe/window_centres.hpp"

#include <cstring>

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#endif

namespace slv::stripe {

const char* describe(WindowStatus status) {
    switch (status) {
        case WindowStatus::Ok: return "ok";
        case WindowStatus::NotStarted: return "no frame begun: call begin() with the windows first";
        case WindowStatus::RowSkipped: return "a row came out of order or was missed: this frame's windows are incomplete";
        case WindowStatus::RowsMissing: return "the frame ended before the last row a window needs";
        case WindowStatus::BadGeometry: return "frame size beyond the image limits, or fewer rows than a window";
    }
    return "unknown window status";
}

WindowStatus WindowedCentres::begin(std::span<const std::uint16_t> tops, std::uint16_t width, std::uint16_t height) {
    started_ = false;
    if (width == 0 || width > image::kMaxWidth || height < kWindowRows || height > image::kMaxHeight || tops.size() < width) {
        return WindowStatus::BadGeometry;
    }
    width_ = width;
    height_ = height;
    next_row_ = 0;
    skipped_ = false;
    const auto last_top = static_cast<std::uint16_t>(height - kWindowRows);
    // The spans in column order.
    // Locals: the stores into the spans would otherwise make the counts go through memory.
    std::uint32_t raw = 0;
    std::uint32_t windows = 0;
    std::uint16_t min_top = last_top;
    std::uint16_t max_top = 0;
    Span open{0, 0, 0, kNoWindow};  // the span being built (count 0: none yet)
    for (std::uint32_t u = 0; u < width; ++u) {
        const std::uint16_t t = tops[u];
        if (t == kNoWindow) continue;
        const std::uint16_t top = t > last_top ? last_top : t;
        ++windows;
        if (open.count > 0 && open.top == top && open.column + open.count == u) {
            ++open.count;
            continue;
        }
        if (open.count > 0) in_column_order_[raw++] = open;
        open = Span{0, 1, static_cast<std::uint16_t>(u), top};
        min_top = top < min_top ? top : min_top;
        max_top = top > max_top ? top : max_top;
    }
    if (open.count > 0) in_column_order_[raw++] = open;
    count_ = static_cast<std::uint16_t>(windows);
    max_top_ = max_top;
    stride_ = static_cast<std::uint16_t>((count_ + 7U) & ~7U);  // whole pairs of words a row: the brightest search takes 8 windows at once
    span_count_ = static_cast<std::uint16_t>(raw);
    // Sorted by top (stable: a counting sort over the tops in use), first_span_of_top_[v] the first
    // span with top >= v; rows outside [min_top, max_top] get 0 or all spans.
    if (raw == 0) min_top = 0;
    for (std::uint32_t v = 0; v <= height; ++v) first_span_of_top_[v] = 0;
    for (std::uint32_t k = 0; k < raw; ++k) ++first_span_of_top_[in_column_order_[k].top + 1U];
    for (std::uint32_t v = std::uint32_t{min_top} + 1; v <= height; ++v) {
        first_span_of_top_[v] = static_cast<std::uint16_t>(first_span_of_top_[v] + first_span_of_top_[v - 1]);
    }
    // Placed by a running index per top, then the index moved back: first_span_of_top_[top] ends
    // at the next top's first span.
    for (std::uint32_t k = 0; k < raw; ++k) {
        const Span& span = in_column_order_[k];
        spans_[first_span_of_top_[span.top]++] = span;
    }
    for (std::uint32_t v = max_top + 1U; v > min_top; --v) first_span_of_top_[v] = first_span_of_top_[v - 1];
    first_span_of_top_[min_top] = 0;
    // The windows of each span, in the sorted order.
    std::uint32_t first = 0;  // <= 1280
    for (std::uint32_t k = 0; k < raw; ++k) {
        spans_[k].first = static_cast<std::uint16_t>(first);
        first += spans_[k].count;
    }
    started_ = true;
    return WindowStatus::Ok;
}

namespace {

// n bytes from src to dst, four at a time (unaligned word loads and stores: the Cortex-M7 and
// x86 both take them).
inline void copy_bytes(std::uint8_t* dst, const std::uint8_t* src, std::uint32_t n) {
    for (; n >= 4; n -= 4, src += 4, dst += 4) {
        std::uint32_t word;
        std::memcpy(&word, src, 4);
        std::memcpy(dst, &word, 4);
    }
    for (; n > 0; --n) *dst++ = *src++;
}

}  // namespace

WindowStatus WindowedCentres::add_row(std::uint16_t v, const std::uint8_t* pixels) {
    if (!started_) return WindowStatus::NotStarted;
    WindowStatus status = WindowStatus::Ok;
    if (v != next_row_ || v >= height_) {
        skipped_ = true;
        status = WindowStatus::RowSkipped;
        if (v >= height_) return status;
    }
    next_row_ = static_cast<std::uint16_t>(v + 1);
    // The spans holding row v: tops in [v - kWindowRows + 1, v].
    const std::uint16_t from = first_span_of_top_[v + 1U > kWindowRows ? v + 1U - kWindowRows : 0U];
    const std::uint16_t to = first_span_of_top_[v + 1U];
    for (std::uint32_t k = from; k < to; ++k) {
        const Span& span = spans_[k];
        copy_bytes(&pixels_[(v - span.top) * std::uint32_t{stride_} + span.first], pixels + span.column, span.count);
    }
    return status;
}

void WindowedCentres::find_brightest(WindowScratch& scratch) const {
    const std::uint32_t stride = stride_;
#if defined(__ARM_FEATURE_SIMD32)
    // Eight windows at a time, two words of each row (stride_ is whole pairs of words; padding
    // lanes past count_ are ignored). USUB8 best - w sets a lane's GE flag
    // where best >= w; SEL keeps those lanes of best and of their rows, so a lower row wins only
    // where it is strictly brighter: 1.3 M7 instructions a pixel.
    for (std::uint32_t i = 0; i < count_; i += 8) {
        const std::uint8_t* p = &pixels_[i];
        std::uint32_t best_a = 0, best_b = 0;
        std::memcpy(&best_a, p, 4);
        std::memcpy(&best_b, p + 4, 4);
        std::uint32_t rows_a = 0, rows_b = 0, row_word = 0;
        for (std::uint32_t k = 1; k < kWindowRows; ++k) {
            p += stride;
            std::uint32_t a = 0, b = 0;
            std::memcpy(&a, p, 4);
            std::memcpy(&b, p + 4, 4);
            row_word += 0x01010101U;
            (void)__usub8(best_a, a);
            best_a = __sel(best_a, a);
            rows_a = __sel(rows_a, row_word);
            (void)__usub8(best_b, b);
            best_b = __sel(best_b, b);
            rows_b = __sel(rows_b, row_word);
        }
        for (std::uint32_t lane = 0; lane < 8 && i + lane < count_; ++lane) {
            const std::uint32_t best = lane < 4 ? best_a : best_b;
            const std::uint32_t rows = lane < 4 ? rows_a : rows_b;
            scratch.brightest_gray[i + lane] = static_cast<std::uint8_t>(best >> (8 * (lane & 3U)));
            scratch.brightest_row[i + lane] = static_cast<std::uint16_t>((rows >> (8 * (lane & 3U))) & 0xFFU);
        }
    }
#else
    for (std::uint32_t i = 0; i < count_; ++i) {
        std::uint8_t gray = pixels_[i];
        std::uint16_t row = 0;
        for (std::uint32_t k = 1; k < kWindowRows; ++k) {
            const std::uint8_t g = pixels_[k * stride + i];
            if (g > gray) {
                gray = g;
                row = static_cast<std::uint16_t>(k);
            }
        }
        scratch.brightest_gray[i] = gray;
        scratch.brightest_row[i] = row;
    }
#endif
}

WindowStatus WindowedCentres::finish(const CentreSettings& settings, WindowScratch& scratch, ColumnCentres& out, WindowCounts& counts) {
    counts = WindowCounts{};
    out.state.fill(ColumnState::Empty);
    out.v_q8.fill(0);
    out.peak.fill(0);
    if (!started_) return WindowStatus::NotStarted;
    if (skipped_) return WindowStatus::RowSkipped;  // stale bytes in some window: no centre from any
    // The last window ends kWindowRows - 1 rows below its top.
    if (count_ > 0 && max_top_ + kWindowRows > next_row_) return WindowStatus::RowsMissing;
    counts.windows = count_;
    if (count_ == 0) return WindowStatus::Ok;
    // Each window's brightest pixel, the upper one on ties (column_centres' rule within a
    // component); none where nothing is above the threshold.
    find_brightest(scratch);
    // Locals throughout: the byte stores below may alias any member, which would otherwise be
    // reloaded a window.
    const std::uint32_t count = count_;
    const std::uint8_t threshold = settings.threshold;
    for (std::uint32_t i = 0; i < count; ++i) {
        const std::uint8_t gray = scratch.brightest_gray[i];
        scratch.peaks.best_key[i] = gray > threshold ? gray : 0U;
        scratch.peaks.best_row[i] = scratch.brightest_row[i];
        scratch.window_centres.state[i] = ColumnState::Empty;  // centres_at_peaks leaves it where no centre
    }
    const image::ImageView windows{pixels_.data(), count_, kWindowRows, stride_};
    centres_at_peaks(windows, RowRange{0, kWindowRows - 1}, settings, scratch.peaks, scratch.window_centres);
    std::uint32_t valid = 0, clipped = 0, thick = 0, empty = 0;  // <= 1280 each
    const std::uint32_t spans = span_count_;
    for (std::uint32_t k = 0; k < spans; ++k) {
        const Span span = spans_[k];
        const std::int32_t top_q8 = std::int32_t{span.top} << 8;  // < 2^18
        const ColumnState* const state = &scratch.window_centres.state[span.first];
        const std::uint8_t* const peak = &scratch.window_centres.peak[span.first];
        const std::int32_t* const v_q8 = &scratch.window_centres.v_q8[span.first];
        for (std::uint32_t j = 0; j < span.count; ++j) {
            const std::uint32_t u = span.column + j;
            // An Empty window's peak and row were not written this frame; the rest are.
            switch (state[j]) {
                case ColumnState::Valid:
                    ++valid;
                    out.state[u] = ColumnState::Valid;
                    out.peak[u] = peak[j];
                    out.v_q8[u] = v_q8[j] + top_q8;  // rows from the window's top: + top * 256, Q23.8
                    break;
                case ColumnState::Clipped:
                    ++clipped;
                    out.state[u] = ColumnState::Clipped;
                    out.peak[u] = peak[j];
                    break;
                case ColumnState::Thick:
                    ++thick;
                    out.state[u] = ColumnState::Thick;
                    out.peak[u] = peak[j];
                    break;
                case ColumnState::Empty: ++empty; break;
            }
        }
    }
    counts.valid = static_cast<std::uint16_t>(valid);
    counts.clipped = static_cast<std::uint16_t>(clipped);
    counts.thick = static_cast<std::uint16_t>(thick);
    counts.empty = static_cast<std::uint16_t>(empty);
    return WindowStatus::Ok;
}

}  // namespace slv::stripe
