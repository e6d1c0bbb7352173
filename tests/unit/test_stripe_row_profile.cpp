// Row sums (eq. 2 input), the ROI of eq. 2, eq. 3's second-order difference and its minima.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/row_sums.hpp"

using namespace slv::stripe;

TEST_CASE("sum_row adds every byte for every width and alignment", "[stripe][rows]") {
    std::vector<std::uint8_t> bytes(1300 + 8);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<std::uint8_t>((i * 37U + 11U) & 0xFFU);
    }
    for (std::size_t offset = 0; offset < 4; ++offset) {
        for (std::uint16_t width : {1, 2, 3, 7, 8, 9, 15, 16, 17, 31, 33, 640, 1279, 1280}) {
            std::uint32_t expected = 0;
            for (std::uint16_t u = 0; u < width; ++u) {
                expected += bytes[offset + u];
            }
            REQUIRE(sum_row(bytes.data() + offset, width) == expected);
        }
    }
}

TEST_CASE("sum_row of a saturated full-width row does not overflow", "[stripe][rows]") {
    const std::vector<std::uint8_t> row(1280, 255);
    REQUIRE(sum_row(row.data(), 1280) == 1280U * 255U);
}

TEST_CASE("sum_rows honours the stride", "[stripe][rows]") {
    // 3 rows of width 5 stored with stride 8; padding bytes must not be counted.
    std::vector<std::uint8_t> pixels(24, 200);
    for (std::uint16_t v = 0; v < 3; ++v) {
        for (std::uint16_t u = 0; u < 5; ++u) {
            pixels[v * 8U + u] = static_cast<std::uint8_t>(v + 1);
        }
    }
    const slv::image::ImageView view{pixels.data(), 5, 3, 8};
    std::array<std::uint32_t, 3> sums{};
    sum_rows(view, sums.data());
    REQUIRE(sums == std::array<std::uint32_t, 3>{5, 10, 15});
}

TEST_CASE("eq. 2: the ROI is centred on the first row of maximum sum and clipped", "[stripe][eq2]") {
    std::array<std::uint32_t, 20> sums{};
    sums[3] = 50;
    sums[12] = 90;
    sums[15] = 90;  // a tie: the first maximum wins
    StripeRoi roi = find_stripe_roi(sums.data(), 20, 4);
    REQUIRE(roi.max_sum_row == 12);
    REQUIRE(roi.rows.top == 8);
    REQUIRE(roi.rows.bottom == 16);
    roi = find_stripe_roi(sums.data(), 20, 15);
    REQUIRE(roi.rows.top == 0);
    REQUIRE(roi.rows.bottom == 19);
}

TEST_CASE("eq. 3: T(i) = sum of the 2n+1 window minus (2n+1) s(i)", "[stripe][eq3]") {
    std::array<std::uint32_t, 12> sums{10, 10, 10, 10, 40, 100, 40, 10, 10, 10, 10, 10};
    std::array<std::int32_t, 12> t{};
    t.fill(12345);
    second_difference(sums.data(), 12, RowRange{0, 11}, 2, t.data());
    // Rows 0, 1, 10, 11: the window leaves the image, T = 0.
    REQUIRE(t[0] == 0);
    REQUIRE(t[1] == 0);
    REQUIRE(t[10] == 0);
    REQUIRE(t[11] == 0);
    REQUIRE(t[2] == (10 + 10 + 10 + 10 + 40) - 5 * 10);
    REQUIRE(t[5] == (10 + 40 + 100 + 40 + 10) - 5 * 100);
    REQUIRE(t[4] == (10 + 10 + 40 + 100 + 40) - 5 * 40);
    // Only rows of the range are written.
    t.fill(7);
    second_difference(sums.data(), 12, RowRange{4, 6}, 2, t.data());
    REQUIRE(t[3] == 7);
    REQUIRE(t[7] == 7);
    REQUIRE(t[5] == -300);
}

TEST_CASE("eq. 3 with the largest window on saturated rows stays in range", "[stripe][eq3]") {
    std::vector<std::uint32_t> sums(200, 0);
    sums[100] = 1280U * 255U;
    std::vector<std::int32_t> t(200, 0);
    second_difference(sums.data(), 200, RowRange{0, 199}, 32, t.data());
    REQUIRE(t[100] == -64 * static_cast<std::int32_t>(1280 * 255));
    REQUIRE(t[99] == 1280 * 255);
}

TEST_CASE("minima of T: threshold, separation, ties and the deepest kept", "[stripe][eq3]") {
    std::array<std::int32_t, 40> t{};
    t[5] = -100;
    t[8] = -300;   // suppresses row 5 (within 4 rows)
    t[20] = -200;
    t[22] = -200;  // equally deep, later: suppressed by row 20
    t[35] = -40;   // below the threshold
    std::array<RowPeak, 8> peaks{};
    std::uint8_t n = find_row_peaks(t.data(), RowRange{0, 39}, 50, 4, peaks.data(), 8);
    REQUIRE(n == 2);
    REQUIRE(peaks[0].row == 8);
    REQUIRE(peaks[0].depth == 300);
    REQUIRE(peaks[1].row == 20);
    // A table of one keeps the deepest.
    n = find_row_peaks(t.data(), RowRange{0, 39}, 50, 4, peaks.data(), 1);
    REQUIRE(n == 1);
    REQUIRE(peaks[0].row == 8);
    // Rows outside the range are not looked at.
    n = find_row_peaks(t.data(), RowRange{15, 39}, 50, 4, peaks.data(), 8);
    REQUIRE(n == 1);
    REQUIRE(peaks[0].row == 20);
}

TEST_CASE("a full peak table keeps the deepest peaks in row order", "[stripe][eq3]") {
    std::array<std::int32_t, 100> t{};
    const std::array<std::int32_t, 6> depth{50, 400, 60, 300, 70, 500};
    for (std::size_t i = 0; i < depth.size(); ++i) {
        t[10 + 15 * i] = -depth[i];
    }
    std::array<RowPeak, 3> peaks{};
    const std::uint8_t n = find_row_peaks(t.data(), RowRange{0, 99}, 10, 5, peaks.data(), 3);
    REQUIRE(n == 3);
    REQUIRE(peaks[0].row == 25);
    REQUIRE(peaks[1].row == 55);
    REQUIRE(peaks[2].row == 85);
}
