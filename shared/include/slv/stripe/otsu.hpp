#pragma once
// Otsu's threshold from an integer histogram, in exact integer arithmetic: the first threshold of
// largest between-class variance. That is cv::threshold(..., THRESH_OTSU)'s choice except on exact
// ties between different thresholds (symmetric histograms), which OpenCV's double arithmetic
// breaks arbitrarily; the tests check that OpenCV's answer is then one of the tied maximisers.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"

namespace slv::stripe {

using Histogram = std::array<std::uint32_t, 256>;

// Histogram of every `row_step`-th row of [rows.top, rows.bottom], from rows.top. Counts <= 1280 x
// 1024 < 2^21.
void histogram_of_rows(const image::ImageView& image, RowRange rows, Histogram& histogram, std::uint8_t row_step = 1);

struct OtsuResult {
    std::uint8_t threshold = 0;        // foreground is gray > threshold
    std::uint8_t background_mean = 0;  // rounded mean of the pixels <= threshold
    std::uint8_t foreground_mean = 0;  // rounded mean of the pixels > threshold
    bool separable = false;            // false if every pixel has the same gray value
};

[[nodiscard]] OtsuResult otsu_threshold(const Histogram& histogram);

}  // namespace slv::stripe
