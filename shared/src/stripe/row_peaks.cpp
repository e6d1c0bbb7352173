#include "slv/stripe/row_peaks.hpp"

namespace slv::stripe {

StripeRoi find_stripe_roi(const std::uint32_t* sums, std::uint16_t height, std::uint16_t half_width) {
    StripeRoi roi;
    std::uint32_t best = 0;
    for (std::uint16_t v = 0; v < height; ++v) {
        if (sums[v] > best) {
            best = sums[v];
            roi.max_sum_row = v;
        }
    }
    const int top = int{roi.max_sum_row} - int{half_width};
    const int bottom = int{roi.max_sum_row} + int{half_width};
    roi.rows.top = static_cast<std::uint16_t>(top < 0 ? 0 : top);
    roi.rows.bottom = static_cast<std::uint16_t>(bottom > height - 1 ? height - 1 : bottom);
    return roi;
}

void second_difference(const std::uint32_t* sums, std::uint16_t height, RowRange rows, std::uint8_t n,
                       std::int32_t* t) {
    for (std::uint16_t v = rows.top; v <= rows.bottom; ++v) {
        t[v] = 0;
    }
    // Rows whose window [i-n, i+n] fits in the image.
    const int first = rows.top < n ? n : rows.top;
    const int last = int{rows.bottom} > height - 1 - n ? height - 1 - n : rows.bottom;
    if (first > last) {
        return;
    }
    // Sliding window sum: at most (2n+1) * 326400 < 2^25.
    std::uint32_t window = 0;
    for (int k = first - n; k <= first + n; ++k) {
        window += sums[k];
    }
    const auto width = static_cast<std::int32_t>(2 * n + 1);
    for (int i = first;; ++i) {
        t[i] = static_cast<std::int32_t>(window) - width * static_cast<std::int32_t>(sums[i]);
        if (i == last) {
            break;
        }
        window = window - sums[i - n] + sums[i + n + 1];
    }
}

std::uint8_t find_row_peaks(const std::int32_t* t, RowRange rows, std::int32_t min_depth,
                            std::uint16_t separation, RowPeak* peaks, std::uint8_t max_peaks) {
    std::uint8_t count = 0;
    for (int i = rows.top; i <= rows.bottom; ++i) {
        if (t[i] > -min_depth) {
            continue;
        }
        bool is_minimum = true;
        const int lo = i - separation < rows.top ? rows.top : i - separation;
        const int hi = i + separation > rows.bottom ? rows.bottom : i + separation;
        for (int j = lo; j <= hi && is_minimum; ++j) {
            // Strictly deeper anywhere, or equally deep earlier, wins.
            is_minimum = !(t[j] < t[i] || (t[j] == t[i] && j < i));
        }
        if (!is_minimum) {
            continue;
        }
        const RowPeak peak{static_cast<std::uint16_t>(i), -t[i]};
        if (count < max_peaks) {
            peaks[count++] = peak;
            continue;
        }
        // Table full: replace the shallowest if this one is deeper (rows stay sorted below).
        std::uint8_t shallowest = 0;
        for (std::uint8_t k = 1; k < count; ++k) {
            if (peaks[k].depth < peaks[shallowest].depth) {
                shallowest = k;
            }
        }
        if (peak.depth > peaks[shallowest].depth) {
            for (std::uint8_t k = shallowest; k + 1 < count; ++k) {
                peaks[k] = peaks[k + 1];
            }
            peaks[count - 1] = peak;
        }
    }
    return count;
}

}  // namespace slv::stripe
