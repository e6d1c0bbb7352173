// Gray-gravity centres of every column.
#include <catch2/catch.hpp>

#include <memory>

#include "frame_painter.hpp"
#include "slv/stripe/column_centres.hpp"

using namespace slv::stripe;
using slv::test::FramePainter;

namespace {

struct Work {
    RunComponents components;
    ColumnScratch scratch;
    ColumnCentres centres;
};

void run(const FramePainter& f, RowRange region, const CentreSettings& s, Work& w, std::uint8_t high) {
    REQUIRE(w.components.label(f.view(), region, RunThresholds{s.threshold, high}));
    w.components.filter_by_area(3);
    column_centres(f.view(), region, w.components, s, w.scratch, w.centres);
}

}  // namespace

TEST_CASE("a symmetric profile has its centre on its middle row", "[stripe][centre]") {
    FramePainter f(4, 20, 10);
    const std::uint8_t profile[5] = {30, 80, 150, 80, 30};
    for (std::uint16_t u = 0; u < 4; ++u) {
        for (int k = 0; k < 5; ++k) {
            f.set(u, static_cast<std::uint16_t>(8 + k), profile[k]);
        }
    }
    auto w = std::make_unique<Work>();
    run(f, RowRange{0, 19}, CentreSettings{20, 10, 32, 2}, *w, 100);
    for (std::uint16_t u = 0; u < 4; ++u) {
        REQUIRE(w->centres.state[u] == ColumnState::Valid);
        REQUIRE(w->centres.v_q8[u] == 10 * 256);
        REQUIRE(w->centres.peak[u] == 150);
    }
}

TEST_CASE("an asymmetric profile has the hand-computed centre, rounded to 1/256 px", "[stripe][centre]") {
    FramePainter f(3, 20, 10);
    // Rows 5..7 = 110, 210, 60 over background 10: weights 100, 200, 50.
    for (std::uint16_t u = 0; u < 3; ++u) {
        f.set(u, 5, 110);
        f.set(u, 6, 210);
        f.set(u, 7, 60);
    }
    auto w = std::make_unique<Work>();
    run(f, RowRange{0, 19}, CentreSettings{40, 10, 32, 2}, *w, 100);
    // centre = (5*100 + 6*200 + 7*50) / 350 = 2050/350 = 5.857142... -> 1499.43/256 -> 1499
    REQUIRE(w->centres.state[1] == ColumnState::Valid);
    REQUIRE(w->centres.v_q8[1] == 1499);
}

TEST_CASE("the fringe adds the flanks below the threshold", "[stripe][centre]") {
    FramePainter f(3, 20, 10);
    for (std::uint16_t u = 0; u < 3; ++u) {
        f.set(u, 9, 40);  // below the threshold of 50, inside a fringe of 1
        f.set(u, 10, 200);
        f.set(u, 11, 100);
    }
    auto w = std::make_unique<Work>();
    // Weights over background 10. Without fringe: (10*190 + 11*90)/280; with: (9*30 + 10*190 + 11*90)/310.
    run(f, RowRange{0, 19}, CentreSettings{50, 10, 32, 0}, *w, 100);
    REQUIRE(w->centres.v_q8[1] == static_cast<std::int32_t>((10 * 256 * 280 + 90 * 256 + 140) / 280));
    run(f, RowRange{0, 19}, CentreSettings{50, 10, 32, 1}, *w, 100);
    REQUIRE(w->centres.v_q8[1] == static_cast<std::int32_t>((9 * 256 * 310 + (190 + 2 * 90) * 256 + 155) / 310));
}

TEST_CASE("a cross-section touching the region border is clipped, a thick one refused", "[stripe][centre]") {
    FramePainter f(3, 60, 0);
    for (std::uint16_t v = 0; v < 4; ++v) {
        f.set(0, v, 200);  // touches row 0, the region's top
    }
    for (std::uint16_t v = 10; v < 50; ++v) {
        f.set(1, v, 200);  // 40 rows: thicker than 32
    }
    f.set(2, 30, 200);
    f.set(2, 31, 200);
    f.set(2, 32, 200);
    auto w = std::make_unique<Work>();
    run(f, RowRange{0, 59}, CentreSettings{100, 0, 32, 2}, *w, 100);
    REQUIRE(w->centres.state[0] == ColumnState::Clipped);
    REQUIRE(w->centres.state[1] == ColumnState::Thick);
    REQUIRE(w->centres.state[2] == ColumnState::Valid);
    REQUIRE(w->centres.v_q8[2] == 31 * 256);
}

TEST_CASE("the larger component wins a column over a brighter small blob", "[stripe][centre]") {
    FramePainter f(30, 40, 0);
    f.stripe(0, 29, 20 * 256, 3, 120);  // the stripe: 30 columns
    f.blob(10, 5, 2, 250);              // a bright 4-px blob above it in columns 10-11
    auto w = std::make_unique<Work>();
    run(f, RowRange{0, 39}, CentreSettings{30, 0, 32, 2}, *w, 60);
    REQUIRE(w->centres.state[10] == ColumnState::Valid);
    REQUIRE(w->centres.v_q8[10] == 20 * 256);
    REQUIRE(w->centres.v_q8[11] == 20 * 256);
}

TEST_CASE("columns without a kept component are empty", "[stripe][centre]") {
    FramePainter f(10, 10, 0);
    f.stripe(2, 5, 5 * 256, 2, 200);
    auto w = std::make_unique<Work>();
    run(f, RowRange{0, 9}, CentreSettings{30, 0, 32, 2}, *w, 60);
    REQUIRE(w->centres.state[0] == ColumnState::Empty);
    REQUIRE(w->centres.state[6] == ColumnState::Empty);
    REQUIRE(w->centres.state[3] == ColumnState::Valid);
}

TEST_CASE("merging a second band keeps the first band's centres; a column lit in both has none", "[stripe][centre]") {
    // Columns 0-5 a stripe on row 5 (band 0..9), columns 4-9 one on row 15 (band 10..19): columns 4
    // and 5 have a cross-section in both bands, which one sheet cannot give.
    FramePainter f(10, 20, 10);
    for (std::uint16_t u = 0; u < 10; ++u) {
        if (u <= 5) {
            f.set(u, 4, 80);
            f.set(u, 5, 150);
            f.set(u, 6, 80);
        }
        if (u >= 4) {
            f.set(u, 14, 80);
            f.set(u, 15, 150);
            f.set(u, 16, 80);
        }
    }
    auto w = std::make_unique<Work>();
    const CentreSettings s{20, 10, 32, 1};
    run(f, RowRange{0, 9}, s, *w, 100);
    REQUIRE(w->components.label(f.view(), RowRange{10, 19}, RunThresholds{20, 100}));
    w->components.filter_by_area(3);
    column_centres(f.view(), RowRange{10, 19}, w->components, s, w->scratch, w->centres, true);
    for (std::uint16_t u = 0; u < 10; ++u) {
        INFO("column " << u);
        if (u <= 3) {
            CHECK(w->centres.state[u] == ColumnState::Valid);
            CHECK(w->centres.v_q8[u] == 5 * 256);
        } else if (u <= 5) {
            CHECK(w->centres.state[u] == ColumnState::Thick);
        } else {
            CHECK(w->centres.state[u] == ColumnState::Valid);
            CHECK(w->centres.v_q8[u] == 15 * 256);
        }
    }
    // Without merging, the second band's centres replace the first's.
    column_centres(f.view(), RowRange{10, 19}, w->components, s, w->scratch, w->centres);
    CHECK(w->centres.state[0] == ColumnState::Empty);
    CHECK(w->centres.state[5] == ColumnState::Valid);
}

TEST_CASE("a seabed column at a piece's end under 3/4 as bright as its inner neighbour is mixed", "[stripe][centre]") {
    using C = ColumnClass;
    const std::uint8_t peaks[6] = {100, 74, 100, 75, 100, 10};
    // Column 1 ends a piece (column 0 has no centre): 74 < 3/4 of 100.
    CHECK(dim_seabed_end(C::None, C::Seabed, C::Seabed, peaks, 1));
    // Column 3: exactly 3/4 of its inner neighbour (column 2, the piece continues to the left).
    CHECK_FALSE(dim_seabed_end(C::Seabed, C::Seabed, C::None, peaks, 3));
    // Column 1 inside a piece, or alone: not an end.
    CHECK_FALSE(dim_seabed_end(C::Seabed, C::Seabed, C::Seabed, peaks, 1));
    CHECK_FALSE(dim_seabed_end(C::None, C::Seabed, C::None, peaks, 1));
    // Beside the pipe segment the neighbour has a centre: not an end either.
    CHECK_FALSE(dim_seabed_end(C::Pipe, C::Seabed, C::Seabed, peaks, 1));
    // The rule is for seabed columns: a dim pipe column at an end keeps its centre.
    CHECK_FALSE(dim_seabed_end(C::Pipe, C::Pipe, C::None, peaks, 5));
    // The inner neighbour is the one with a centre, on either side.
    const std::uint8_t rising[3] = {10, 74, 100};
    CHECK(dim_seabed_end(C::None, C::Seabed, C::Seabed, rising, 1));        // against column 2's 100
    CHECK_FALSE(dim_seabed_end(C::Seabed, C::Seabed, C::None, rising, 1));  // against column 0's 10
}
