// Otsu's threshold in exact integer arithmetic.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "slv/stripe/otsu.hpp"

using namespace slv::stripe;

TEST_CASE("Otsu on two spikes takes the first threshold that separates them", "[stripe][otsu]") {
    Histogram h{};
    h[10] = 900;
    h[200] = 100;
    const OtsuResult r = otsu_threshold(h);
    REQUIRE(r.separable);
    REQUIRE(r.threshold == 10);  // every t in [10, 199] separates equally well; the first wins
    REQUIRE(r.background_mean == 10);
    REQUIRE(r.foreground_mean == 200);
}

TEST_CASE("Otsu of a single gray value is not separable", "[stripe][otsu]") {
    Histogram h{};
    h[77] = 5000;
    const OtsuResult r = otsu_threshold(h);
    REQUIRE_FALSE(r.separable);
    REQUIRE(r.threshold == 0);
}

TEST_CASE("Otsu of an empty histogram is not separable", "[stripe][otsu]") {
    const Histogram h{};
    REQUIRE_FALSE(otsu_threshold(h).separable);
}

TEST_CASE("Otsu of a uniform histogram splits it in the middle", "[stripe][otsu]") {
    Histogram h{};
    h.fill(100);
    const OtsuResult r = otsu_threshold(h);
    REQUIRE(r.threshold == 127);
    REQUIRE(r.background_mean == 64);   // mean of 0..127 = 63.5, rounded half up
    REQUIRE(r.foreground_mean == 192);  // mean of 128..255 = 191.5
}

TEST_CASE("Otsu matches a brute-force search on a three-mode histogram", "[stripe][otsu]") {
    Histogram h{};
    for (int g = 0; g < 256; ++g) {
        // Background hump near 12, stripe flank, stripe core near 180.
        const int a = g < 30 ? 4000 - (g - 12) * (g - 12) * 10 : 0;
        const int b = (g >= 40 && g < 120) ? 30 : 0;
        const int c = (g >= 150 && g < 220) ? 200 - (g - 180) * (g - 180) / 8 : 0;
        h[static_cast<std::size_t>(g)] = static_cast<std::uint32_t>((a > 0 ? a : 0) + b + (c > 0 ? c : 0));
    }
    // Brute force in long double of the between-class variance, first maximum.
    long double total = 0;
    long double sum = 0;
    for (int g = 0; g < 256; ++g) {
        total += h[static_cast<std::size_t>(g)];
        sum += static_cast<long double>(g) * h[static_cast<std::size_t>(g)];
    }
    long double w0 = 0;
    long double s0 = 0;
    long double best = -1;
    int best_t = -1;
    for (int t = 0; t < 256; ++t) {
        w0 += h[static_cast<std::size_t>(t)];
        s0 += static_cast<long double>(t) * h[static_cast<std::size_t>(t)];
        const long double w1 = total - w0;
        if (w0 == 0 || w1 == 0) {
            continue;
        }
        const long double d = s0 / w0 - (sum - s0) / w1;
        const long double sigma = w0 * w1 * d * d;
        if (sigma > best) {
            best = sigma;
            best_t = t;
        }
    }
    REQUIRE(otsu_threshold(h).threshold == best_t);
}

TEST_CASE("Otsu on the largest region does not overflow", "[stripe][otsu]") {
    Histogram h{};
    h[0] = 1280U * 1024U - 1000U;
    h[255] = 1000;
    const OtsuResult r = otsu_threshold(h);
    REQUIRE(r.separable);
    REQUIRE(r.threshold == 0);
    REQUIRE(r.foreground_mean == 255);
}

TEST_CASE("histogram_of_rows counts only the rows asked for", "[stripe][otsu]") {
    std::array<std::uint8_t, 12> px{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4};
    const slv::image::ImageView view{px.data(), 3, 4, 3};
    Histogram h{};
    histogram_of_rows(view, RowRange{1, 2}, h);
    REQUIRE(h[1] == 0);
    REQUIRE(h[2] == 3);
    REQUIRE(h[3] == 3);
    REQUIRE(h[4] == 0);
    histogram_of_rows(view, RowRange{0, 3}, h, 2);  // rows 0 and 2
    REQUIRE(h[1] == 3);
    REQUIRE(h[2] == 0);
    REQUIRE(h[3] == 3);
    REQUIRE(h[4] == 0);
}

TEST_CASE("histogram_of_rows adds a second band's rows to the counts when asked", "[stripe][otsu]") {
    std::array<std::uint8_t, 12> px{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4};
    const slv::image::ImageView view{px.data(), 3, 4, 3};
    Histogram h{};
    histogram_of_rows(view, RowRange{0, 0}, h);
    histogram_of_rows(view, RowRange{3, 3}, h, 1, true);
    CHECK(h[1] == 3);
    CHECK(h[2] == 0);
    CHECK(h[4] == 3);
    histogram_of_rows(view, RowRange{3, 3}, h);  // without: the counts start again
    CHECK(h[1] == 0);
    CHECK(h[4] == 3);
}

TEST_CASE("hysteresis: the seed threshold is Otsu's, capped at two contrasts above the background", "[stripe][otsu]") {
    // A clean free-span frame's region: the pipe's stripe bright, the far seabed's at 60-69 DN,
    // Otsu's threshold 74 over a background of 11. Low: halfway, 11 + 31.5 rounded = 43; seed:
    // min(74, 11 + 2 x 16) = 43, so the seabed stripe seeds its component.
    OtsuResult otsu;
    otsu.threshold = 74;
    otsu.background_mean = 11;
    RunThresholds t = hysteresis_thresholds(otsu, 128, 16);
    CHECK(t.low == 43);
    CHECK(t.high == 43);
    // A dim stripe alone: Otsu's threshold below the cap is kept.
    otsu.threshold = 30;
    t = hysteresis_thresholds(otsu, 128, 16);
    CHECK(t.low == 21);
    CHECK(t.high == 30);
    // Never below the low threshold (low_threshold_q8 256: low is Otsu's threshold itself).
    otsu.threshold = 120;
    t = hysteresis_thresholds(otsu, 256, 16);
    CHECK(t.low == 120);
    CHECK(t.high == 120);
    // The largest values do not wrap.
    otsu.threshold = 255;
    otsu.background_mean = 250;
    t = hysteresis_thresholds(otsu, 128, 255);
    CHECK(t.low == 253);
    CHECK(t.high == 255);
}

TEST_CASE("the histogram's column sampling counts exactly every step-th pixel, at any row alignment", "[stripe][otsu]") {
    // On the M7 the sampled histogram reads 16-pixel LDM blocks from aligned rows; elsewhere and on
    // unaligned rows it reads bytes: every way must count the same pixels as a plain loop.
    std::vector<std::uint8_t> buffer(4 + 6 * 1283);
    for (std::size_t k = 0; k < buffer.size(); ++k) buffer[k] = static_cast<std::uint8_t>((k * 2654435761U) >> 13);
    for (const std::uint16_t width : {std::uint16_t{17}, std::uint16_t{64}, std::uint16_t{1001}, std::uint16_t{1280}}) {
        for (std::uint32_t offset = 0; offset < 4; ++offset) {
            const std::uint32_t stride = width + (offset == 3 ? 3U : 0U);
            const slv::image::ImageView view{buffer.data() + offset, width, 6, stride};
            for (const std::uint8_t column_step : {std::uint8_t{1}, std::uint8_t{2}, std::uint8_t{4}}) {
                for (const std::uint8_t row_step : {std::uint8_t{1}, std::uint8_t{3}}) {
                    Histogram got{};
                    histogram_of_rows(view, RowRange{1, 5}, got, row_step, false, column_step);
                    Histogram want{};
                    for (std::uint32_t v = 1; v <= 5; v += row_step) {
                        for (std::uint32_t u = 0; u < width; u += column_step) ++want[view.row(static_cast<std::uint16_t>(v))[u]];
                    }
                    INFO("width " << width << " offset " << offset << " column step " << int{column_step} << " row step "
                                  << int{row_step});
                    CHECK(got == want);
                }
            }
        }
    }
}
