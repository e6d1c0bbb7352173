#pragma once
// Otsu's threshold from an integer histogram, in exact integer arithmetic: the first threshold of
// largest between-class variance. That is cv::threshold(..., THRESH_OTSU)'s choice except on exact
// ties between different thresholds (symmetric histograms), which OpenCV's double arithmetic
// breaks arbitrarily; the tests check that OpenCV's answer is then one of the tied maximisers.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/run_components.hpp"

namespace slv::stripe {

using Histogram = std::array<std::uint32_t, 256>;

// The extractor's histogram samples every fourth column (histogram_of_rows' column_step).
inline constexpr std::uint8_t kOtsuColumnStep = 4;

// Histogram of every `row_step`-th row of [rows.top, rows.bottom], from rows.top, and in each row
// of every `column_step`-th pixel from column 0 (column_step 1, 2 or 4; the cost is about four
// instructions a counted pixel on the M7); with `accumulate` added to the counts already there (rows
// of several bands). Counts <= 1280 x 1024 < 2^21 as long as the bands do not share rows.
void histogram_of_rows(const image::ImageView& image, RowRange rows, Histogram& histogram, std::uint8_t row_step = 1,
                       bool accumulate = false, std::uint8_t column_step = 1);

struct OtsuResult {
    std::uint8_t threshold = 0;        // foreground is gray > threshold
    std::uint8_t background_mean = 0;  // rounded mean of the pixels <= threshold
    std::uint8_t foreground_mean = 0;  // rounded mean of the pixels > threshold
    bool separable = false;            // false if every pixel has the same gray value
};

[[nodiscard]] OtsuResult otsu_threshold(const Histogram& histogram);

// The hysteresis' two thresholds from Otsu's result. Low: a fraction low_threshold_q8 / 256 of the
// way from the background mean up to Otsu's threshold. Seed (a kept component's brightest pixel must
// exceed it): Otsu's threshold, but no higher than two contrasts above the background and not below
// low. Where a raised pipe's stripe is bright and the far seabed's dim, Otsu's threshold parts the
// two stripes and the seabed would seed no component.
[[nodiscard]] RunThresholds hysteresis_thresholds(const OtsuResult& otsu, std::uint16_t low_threshold_q8,
                                                  std::uint8_t min_contrast);

}  // namespace slv::stripe
