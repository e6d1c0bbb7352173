// Run-length 8-connected components, the area filter and the hysteresis seed.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "frame_painter.hpp"
#include "slv/stripe/run_components.hpp"

using namespace slv::stripe;
using slv::test::FramePainter;


TEST_CASE("diagonal neighbours are one component (8-connectivity)", "[stripe][components]") {
    FramePainter f(16, 8, 0);
    f.set(3, 2, 200);
    f.set(4, 3, 200);
    f.set(5, 4, 200);
    f.set(12, 2, 200);  // separate
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{0, 7}, RunThresholds{100, 100}));
    REQUIRE(c.run_count() == 4);
    REQUIRE(c.components() == 2);
    REQUIRE(c.component_area(0) == 3);
    REQUIRE(c.component_area(2) == 3);  // (4,3)
    REQUIRE(c.component_area(1) == 1);  // (12,2)
}

TEST_CASE("a U shape joins its arms through the bottom row", "[stripe][components]") {
    FramePainter f(10, 6, 0);
    for (std::uint16_t v = 0; v < 4; ++v) {
        f.set(1, v, 90);
        f.set(7, v, 90);
    }
    for (std::uint16_t u = 1; u <= 7; ++u) {
        f.set(u, 4, 90);
    }
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{0, 5}, RunThresholds{50, 50}));
    REQUIRE(c.components() == 1);
    REQUIRE(c.component_area(0) == 4 + 4 + 7);
}

TEST_CASE("pixels equal to the threshold are background", "[stripe][components]") {
    FramePainter f(8, 3, 0);
    f.set(2, 1, 60);
    f.set(3, 1, 61);
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{0, 2}, RunThresholds{60, 60}));
    REQUIRE(c.run_count() == 1);
    REQUIRE(c.run(0).first == 3);
    REQUIRE(c.run(0).last == 3);
    REQUIRE(c.run(0).brightest == 61);
}

TEST_CASE("the area filter removes small blobs and keeps large ones", "[stripe][components]") {
    FramePainter f(40, 20, 5);
    f.blob(2, 2, 2, 220);    // 4 px
    f.blob(20, 5, 5, 220);   // 25 px
    f.blob(30, 12, 3, 220);  // 9 px
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{0, 19}, RunThresholds{100, 100}));
    c.filter_by_area(9);
    REQUIRE(c.components() == 3);
    REQUIRE(c.components_kept() == 2);
    for (std::uint16_t i = 0; i < c.run_count(); ++i) {
        REQUIRE(c.kept(i) == (c.component_area(i) >= 9));
    }
}

TEST_CASE("hysteresis: a faint tail stays attached, a faint blob alone is dropped", "[stripe][components]") {
    FramePainter f(40, 10, 5);
    for (std::uint16_t u = 0; u < 10; ++u) {
        f.set(u, 4, 200);  // strong part
    }
    for (std::uint16_t u = 10; u < 20; ++u) {
        f.set(u, 4, 40);  // faint continuation
    }
    for (std::uint16_t u = 25; u < 38; ++u) {
        f.set(u, 7, 40);  // faint, alone
    }
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{0, 9}, RunThresholds{30, 100}));
    c.filter_by_area(5);
    REQUIRE(c.components() == 2);
    REQUIRE(c.components_kept() == 1);
    REQUIRE(c.run_count() == 2);
    REQUIRE(c.run(0).last == 19);  // strong and faint pixels form one run
    REQUIRE(c.kept(0));
    REQUIRE_FALSE(c.kept(1));
}

TEST_CASE("only the rows of the region are labelled", "[stripe][components]") {
    FramePainter f(10, 10, 0);
    f.blob(1, 0, 3, 200);
    f.blob(5, 6, 2, 200);
    RunComponents c;
    REQUIRE(c.label(f.view(), RowRange{5, 9}, RunThresholds{100, 100}));
    REQUIRE(c.components() == 1);
    REQUIRE(c.component_area(0) == 4);
}

TEST_CASE("a region with more runs than the table is refused, not truncated", "[stripe][components]") {
    // Alternating pixels: 640 runs per row; 13 rows exceed 8192 runs.
    FramePainter f(1280, 13, 0);
    for (std::uint16_t v = 0; v < 13; ++v) {
        for (std::uint16_t u = 0; u < 1280; u += 2) {
            f.set(u, v, 255);
        }
    }
    RunComponents c;
    REQUIRE_FALSE(c.label(f.view(), RowRange{0, 12}, RunThresholds{10, 10}));
    REQUIRE(c.run_count() == 0);
    REQUIRE(c.label(f.view(), RowRange{0, 11}, RunThresholds{10, 10}));
    REQUIRE(c.run_count() == 640 * 12);
    // The same columns in every row touch vertically: one component per column.
    REQUIRE(c.components() == 640);
}

TEST_CASE("runs are found wherever they start and end, for any width and row alignment", "[stripe][components]") {
    // The run search skips background 32 pixels at a time from a 32-pixel boundary on the M7, 16 on
    // x86 (run_components.cpp): runs at every offset against those blocks, rows at every alignment,
    // widths that end inside a block, checked against a plain scan.
    std::vector<std::uint8_t> buffer(4 + 4 * 1283);
    std::uint32_t state = 2024U;
    const auto next = [&state] { return state = state * 1664525U + 1013904223U; };
    int runs_checked = 0, mismatches = 0;
    for (const std::uint16_t width : {std::uint16_t{16}, std::uint16_t{33}, std::uint16_t{95}, std::uint16_t{640},
                                      std::uint16_t{1001}, std::uint16_t{1280}}) {
        for (std::uint32_t offset = 0; offset < 4; ++offset) {
            const std::uint32_t stride = width + (offset == 3 ? 3U : 0U);  // odd strides misalign later rows too
            const slv::image::ImageView view{buffer.data() + offset, width, 4, stride};
            for (int trial = 0; trial < 20; ++trial) {
                for (std::uint32_t k = 0; k < 4 * stride; ++k) {
                    const std::uint32_t r = next() >> 24;
                    // Mostly background at or just under the threshold (40), some single bright
                    // pixels and runs of a few.
                    buffer[offset + k] = static_cast<std::uint8_t>(r < 8 ? 200 : (r < 12 ? 41 : (r & 1U ? 40 : 10)));
                }
                RunComponents c;
                REQUIRE(c.label(view, RowRange{0, 3}, RunThresholds{40, 40}));
                std::uint16_t i = 0;
                for (std::uint16_t v = 0; v < 4; ++v) {
                    const std::uint8_t* row = view.row(v);
                    for (std::uint16_t u = 0; u < width;) {
                        if (row[u] <= 40) {
                            ++u;
                            continue;
                        }
                        const std::uint16_t first = u;
                        while (u < width && row[u] > 40) ++u;
                        const bool same = i < c.run_count() && c.run(i).row == v && c.run(i).first == first && c.run(i).last == u - 1;
                        mismatches += same ? 0 : 1;
                        ++i;
                        ++runs_checked;
                    }
                }
                mismatches += i == c.run_count() ? 0 : 1;
            }
        }
    }
    CAPTURE(runs_checked);
    CHECK(runs_checked > 10000);
    CHECK(mismatches == 0);
}
