#pragma once
// Eq. 2 (the stripe ROI) and eq. 3 (second-order difference of the row sums) and the minima of T
// that mark the stripe segments.
#include <cstdint>

namespace slv::stripe {

inline constexpr std::uint8_t kMaxRowPeaks = 8;  // minima of T kept per frame

struct RowRange {
    std::uint16_t top = 0;     // inclusive
    std::uint16_t bottom = 0;  // inclusive
};

// Eq. 2: v_l is the row of maximum sum (the first one on ties); the ROI is [v_l - h_l, v_l + h_l]
// clipped to the image.
struct StripeRoi {
    std::uint16_t max_sum_row = 0;
    RowRange rows{};
};
[[nodiscard]] StripeRoi find_stripe_roi(const std::uint32_t* sums, std::uint16_t height, std::uint16_t half_width);

// Eq. 3: T(i) = sum_{k=-n..n} s(i+k) - (2n+1) s(i), for the rows of `rows` whose window lies in the
// image; the rows of `rows` whose window does not fit get T = 0; rows outside `rows` are not
// written. t is indexed by row. |T| <= (2n+1) * 326400 < 2^25 for n <= 32.
void second_difference(const std::uint32_t* sums, std::uint16_t height, RowRange rows, std::uint8_t n,
                       std::int32_t* t);

struct RowPeak {
    std::uint16_t row = 0;
    std::int32_t depth = 0;  // -T(row) > 0
};

// Minima of T in `rows`: T(i) <= -min_depth and no deeper (or equally deep, earlier) row within
// +-separation. At most max_peaks are returned, the deepest ones, sorted by row.
[[nodiscard]] std::uint8_t find_row_peaks(const std::int32_t* t, RowRange rows, std::int32_t min_depth,
                                          std::uint16_t separation, RowPeak* peaks, std::uint8_t max_peaks);

}  // namespace slv::stripe
