// The walk from the pipe segment's ends out to the pipe's silhouette ends (pipe_ends.hpp), through
// the whole extraction on painted frames: dim flank columns below the hysteresis' low threshold
// join the pipe; a shadow, noise or the seabed line stop the walk.
#include <catch2/catch.hpp>

#include <memory>

#include "frame_painter.hpp"
#include "linear_sheet.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/stripe/pipe_ends.hpp"

using namespace slv::stripe;
using slv::test::FramePainter;

namespace {

constexpr std::uint16_t kWidth = 320;
constexpr std::uint16_t kHeight = 256;
constexpr std::int32_t kSeabed1 = 180;  // laser 1's stripe row on the seabed (500 mm)
constexpr std::int32_t kSeabed2 = 60;   // laser 2's
constexpr std::int32_t kRaise = 20;     // rows the pipe's top lifts the stripe
constexpr std::int32_t kBright = 180;   // peak of the stripe on the pipe's top and the seabed
constexpr std::int32_t kDim = 24;       // peak of the grazing flank: far below the low threshold

// The quarter-size pinhole sensor of test_stripe_extractor.cpp: laser 1 lights row 230 - 25000 / z,
// so row 160 is 143 mm above the seabed at row 180, row 178 is 19 mm above it.
const slv::test::LinearSheetGeometry& small_geometry() {
    static const slv::test::LinearSheetGeometry g(
        slv::test::LinearSheetModel{kWidth, kHeight, 625, 160, 300, 1200, {{230, -25000}, {230, -85000}}});
    return g;
}

const FrameResult& extract(const FramePainter& f) {
    static StripeExtractor extractor;
    ExtractionSettings s = small_geometry().settings();
    s.region_half_width = 30;
    REQUIRE(extractor.configure(s, small_geometry().geometry()).ok);
    return extractor.extract(f.view());
}

std::int32_t q8(std::int32_t row) { return row * 256 + 64; }  // 1/4 px below the pixel centre

// A bright seabed stripe with the pipe's top raised on [first, last] and a 4-column shadow on
// either side of [first - flank, last + flank]; on the `flank` columns just outside the top the
// stripe is dim and drops 2 rows a column towards the seabed (the grazing flank).
void paint_pipe(FramePainter& f, std::int32_t seabed_row, int first, int last, int flank) {
    for (int u = 0; u < kWidth; ++u) {
        const int outside = u < first ? first - u : (u > last ? u - last : 0);
        if (outside == 0) {
            f.tent(static_cast<std::uint16_t>(u), q8(seabed_row - kRaise), 3, kBright);
        } else if (outside <= flank) {
            f.tent(static_cast<std::uint16_t>(u), q8(seabed_row - kRaise + 2 * outside), 3, kDim);
        } else if (outside > flank + 4) {
            f.tent(static_cast<std::uint16_t>(u), q8(seabed_row), 3, kBright);
        }
    }
}

// Laser 1: the pipe's top on columns 100..200; its dim flank drops from the top (row 160) 2 rows a
// column to row 178 at column 91; the bright seabed stripe (row 180) runs beyond column 204 and
// from column 90 leftwards, where `row_q8` (column -> row, Q8) may lift its last columns.
template <class RowQ8>
void paint_flank_onto_seabed(FramePainter& f, RowQ8 row_q8) {
    for (int u = 0; u < kWidth; ++u) {
        const auto cu = static_cast<std::uint16_t>(u);
        if (u >= 100 && u <= 200) {
            f.tent(cu, q8(kSeabed1 - kRaise), 3, kBright);
        } else if (u >= 91 && u < 100) {
            f.tent(cu, q8(kSeabed1 - kRaise + 2 * (100 - u)), 3, kDim);
        } else if (u <= 90 || u > 204) {
            f.tent(cu, row_q8(u), 3, kBright);
        }
    }
}

std::uint16_t count_valid(const StripeProfile& s) {
    std::uint16_t n = 0;
    for (std::uint16_t u = 0; u < kWidth; ++u) n = static_cast<std::uint16_t>(n + (s.column_class[u] != ColumnClass::None ? 1 : 0));
    return n;
}

}  // namespace

TEST_CASE("the pipe's dim flank columns reach the true silhouette ends", "[stripe][pipe_ends]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_pipe(f, kSeabed1, 100, 200, 6);  // the pipe's silhouette: columns 94..206
    paint_pipe(f, kSeabed2, 100, 200, 0);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    const StripeProfile& s = r.stripes[0];
    CHECK(s.pipe.first_column == 94);  // the segment alone ends at 100 and 200
    CHECK(s.pipe.last_column == 206);
    CHECK(s.pipe_end_added[0] == 6);
    CHECK(s.pipe_end_added[1] == 6);
    CHECK(s.pipe_end_stop[0] == PipeEndStop::Faded);
    CHECK(s.pipe_end_stop[1] == PipeEndStop::Faded);
    // The silhouette columns themselves (94, 206) are the boundary points, not profile centres.
    CHECK(s.column_class[94] == ColumnClass::None);
    CHECK(s.column_class[206] == ColumnClass::None);
    for (int k = 1; k <= 5; ++k) {
        INFO("flank column " << k << " outside the top");
        const auto left = static_cast<std::size_t>(100 - k);
        const auto right = static_cast<std::size_t>(200 + k);
        CHECK(s.column_class[left] == ColumnClass::Pipe);
        CHECK(s.column_class[right] == ColumnClass::Pipe);
        // The background-subtracted centre of the painted tent: its centre to the grid's sampling error.
        CHECK(std::abs(s.centre_v_q8[left] - q8(kSeabed1 - kRaise + 2 * k)) <= 16);
        CHECK(std::abs(s.centre_v_q8[right] - q8(kSeabed1 - kRaise + 2 * k)) <= 16);
        CHECK(s.peak[left] == 8 + kDim * (768 - 64) / 768);  // the tent sampled 1/4 px off its centre
    }
    CHECK(s.column_class[93] == ColumnClass::None);  // the shadow
    CHECK(s.valid_columns == count_valid(s));
    // Eq. 5's points are the new ends.
    CHECK(r.boundary.p1l.u_q8 == 94 * 256);
    CHECK(r.boundary.p1r.u_q8 == 206 * 256);
    CHECK(std::abs(r.boundary.p1l.v_q8 - q8(kSeabed1 - kRaise + 12)) <= 16);
    CHECK(std::abs(r.boundary.p1r.v_q8 - q8(kSeabed1 - kRaise + 12)) <= 16);
    // Laser 2's pipe has no flank: nothing added, the ends stay.
    CHECK(r.stripes[1].pipe.first_column == 100);
    CHECK(r.stripes[1].pipe.last_column == 200);
    CHECK(r.stripes[1].pipe_end_added[0] == 0);
    CHECK(r.stripes[1].pipe_end_stop[1] == PipeEndStop::Faded);
}

TEST_CASE("a flank that fades to a few DN is walked to its end; its faintest columns give no centre", "[stripe][pipe_ends]") {
    // A dim stripe, as in turbid water (40 DN over the background: the walk's threshold follows
    // the contrast down to 6 DN). Laser 1's flank on columns 99..93 (k = 1..7 outside the top)
    // dims towards the silhouette: tent peaks 24, 20, 16, 12, 8, 5 and 4 DN, whose 3-row sums stand
    // 54, 44, 35, 27, 17, 9 and 8 DN over the background. At 12 DN the walk stopped at column 95.
    constexpr std::int32_t kFlank[] = {24, 20, 16, 12, 8, 5, 4};
    constexpr std::int32_t kTurbid = 40;
    FramePainter f(kWidth, kHeight, 8);
    for (int u = 0; u < kWidth; ++u) {
        const auto cu = static_cast<std::uint16_t>(u);
        const int outside = u < 100 ? 100 - u : (u > 200 ? u - 200 : 0);
        if (outside == 0) {
            f.tent(cu, q8(kSeabed1 - kRaise), 3, kTurbid);
        } else if (outside <= 7) {
            f.tent(cu, q8(kSeabed1 - kRaise + 2 * outside), 3, kFlank[outside - 1]);
        } else if (outside > 11) {
            f.tent(cu, q8(kSeabed1), 3, kTurbid);
        }
    }
    paint_pipe(f, kSeabed2, 100, 200, 0);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    const StripeProfile& s = r.stripes[0];
    CHECK(s.pipe.first_column == 93);
    CHECK(s.pipe.last_column == 207);
    CHECK(s.pipe_end_stop[0] == PipeEndStop::Faded);
    CHECK(r.boundary.p1l.u_q8 == 93 * 256);
    CHECK(std::abs(r.boundary.p1l.v_q8 - q8(kSeabed1 - kRaise + 14)) <= 64);  // 1/4 px
    // Columns 93 and 94 (9 and 8 DN: below min_centre_excess) and 95, the column just inside them,
    // give no centre; 96 does.
    for (const int u : {93, 94, 95, 205, 206, 207}) {
        INFO("column " << u);
        CHECK(s.column_class[static_cast<std::size_t>(u)] == ColumnClass::None);
    }
    CHECK(s.column_class[96] == ColumnClass::Pipe);
    CHECK(s.column_class[204] == ColumnClass::Pipe);
    CHECK(s.valid_columns == count_valid(s));
    INFO("Otsu threshold " << int{s.threshold} << " over background " << int{s.background});
    CHECK(s.threshold - s.background < 4 * 12);  // a contrast that lowers the threshold
}

TEST_CASE("the walk stops on the seabed line where the flank meets the seabed", "[stripe][pipe_ends]") {
    FramePainter f(kWidth, kHeight, 8);
    // Laser 1's flank comes down to the seabed stripe at column 90; no shadow there.
    paint_flank_onto_seabed(f, [](int) { return q8(kSeabed1); });
    paint_pipe(f, kSeabed2, 100, 200, 0);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    const StripeProfile& s = r.stripes[0];
    CHECK(s.pipe.first_column == 91);  // row 178: 19 mm above the seabed; row 180 is on it
    CHECK(s.pipe_end_added[0] == 9);
    CHECK(s.pipe_end_stop[0] == PipeEndStop::Seabed);
    CHECK(s.column_class[90] == ColumnClass::Seabed);
    CHECK(std::abs(s.centre_v_q8[90] - q8(kSeabed1)) <= 16);
    CHECK(s.pipe.last_column == 200);  // the shadow on the right
    CHECK(s.pipe_end_added[1] == 0);
    CHECK(s.valid_columns == count_valid(s));
}

TEST_CASE("a flank that comes down to the seabed ends where it meets it, not at the seabed tolerance", "[stripe][pipe_ends]") {
    FramePainter f(kWidth, kHeight, 8);
    // Laser 1 as in the test above, but the seabed stripe's last columns before the flank (87..90)
    // are its foot, 3.5, 3.0, 2.5 and 2.0 mm above the seabed: less than the 4 mm seabed
    // tolerance, more than the 1 mm at which the foot ends.
    const double seabed_z = 25000.0 / (230.0 - q8(kSeabed1) / 256.0);  // 502.5 mm
    const auto row_q8_at_height = [&](double h) {
        return static_cast<std::int32_t>((230.0 - 25000.0 / (seabed_z - h)) * 256.0 + 0.5);
    };
    paint_flank_onto_seabed(f, [&](int u) { return u >= 87 && u <= 90 ? row_q8_at_height(2.0 + 0.5 * (u - 87)) : q8(kSeabed1); });
    paint_pipe(f, kSeabed2, 100, 200, 0);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    const StripeProfile& s = r.stripes[0];
    CHECK(s.pipe.first_column == 87);
    CHECK(int{s.pipe_end_added[0]} == 13);
    CHECK(s.pipe_end_stop[0] == PipeEndStop::Seabed);
    CHECK(s.column_class[86] == ColumnClass::Seabed);
    CHECK(s.column_class[88] == ColumnClass::Pipe);
    CHECK(r.boundary.p1l.u_q8 == 87 * 256);
    CHECK(s.valid_columns == count_valid(s));
}

TEST_CASE("noise beside the pipe's ends adds nothing", "[stripe][pipe_ends]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_pipe(f, kSeabed1, 100, 200, 0);
    paint_pipe(f, kSeabed2, 100, 200, 0);
    f.noise(4, 4242);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    for (const StripeProfile& s : r.stripes) {
        CHECK(s.pipe.first_column == 100);
        CHECK(s.pipe.last_column == 200);
        CHECK(s.pipe_end_added[0] == 0);
        CHECK(s.pipe_end_added[1] == 0);
        for (const PipeEndStop stop : s.pipe_end_stop) {
            // Nothing stands above the noise, or what does lies off the pipe's curve.
            CHECK((stop == PipeEndStop::Faded || stop == PipeEndStop::OffCurve));
        }
    }
}

TEST_CASE("a profile without a pipe segment is not walked", "[stripe][pipe_ends]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_pipe(f, kSeabed1, 100, 200, 0);
    for (int u = 0; u < kWidth; ++u) f.tent(static_cast<std::uint16_t>(u), q8(kSeabed2), 3, kBright);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::PipeOnOneStripe);
    CHECK(r.stripes[1].pipe_end_stop[0] == PipeEndStop::NotRun);
    CHECK(r.stripes[1].pipe_end_added[1] == 0);
}

namespace {

// A hand-built pipe search over laser 1's stripe for extend_pipe_ends alone: the segment's centres
// (row 160, columns 120..200) and the seabed stripe's (row 180, columns 0..89), all on the sheet.
struct WalkCase {
    FramePainter frame{kWidth, kHeight, 8};
    ColumnCentres centres{};
    PipeSearch search{};
    std::array<ColumnClass, slv::image::kMaxWidth> classes{};

    void centre(int u, double row, ColumnClass cls) {
        const auto cu = static_cast<std::size_t>(u);
        centres.state[cu] = ColumnState::Valid;
        centres.v_q8[cu] = static_cast<std::int32_t>(row * 256.0 + 64.0);
        centres.peak[cu] = static_cast<std::uint8_t>(8 + kBright);
        search.on_sheet[cu] = true;
        classes[cu] = cls;
    }
};

// The walk's settings for the test sheet's depth range, walking at most `max_columns`.
EndSettings walk_settings(std::uint8_t max_columns) {
    EndSettings settings;
    settings.min_depth_mm = 300;
    settings.max_depth_mm = 1200;
    settings.max_columns = max_columns;
    return settings;
}

}  // namespace

TEST_CASE("seabeds open: a flank that runs on into a seabed stripe ends where it joins it", "[stripe][pipe_ends]") {
    // The flank comes down from the top (row 160 at column 120) two thirds of a row a column and
    // joins the bright seabed stripe at row 180 at column 90 with no jump (near the sheets'
    // crossing, a silhouette end on the other laser's seabed row looks so).
    auto c = std::make_unique<WalkCase>();
    for (int u = 0; u < kWidth; ++u) {
        const auto cu = static_cast<std::uint16_t>(u);
        if (u <= 90) {
            c->frame.tent(cu, q8(180), 3, kBright);
        } else if (u < 120) {
            c->frame.tent(cu, static_cast<std::int32_t>((160.0 + (120 - u) * 2.0 / 3.0) * 256.0 + 64.0), 3, kBright);
        } else if (u <= 200) {
            c->frame.tent(cu, q8(160), 3, kBright);
        }
    }
    for (int u = 0; u <= 89; ++u) c->centre(u, 180.0, ColumnClass::Seabed);
    for (int u = 120; u <= 200; ++u) c->centre(u, 160.0, ColumnClass::Pipe);
    c->search.status = StripeStatus::PipeFound;
    c->search.segment = PipeSegment{120, 200};
    EndSettings settings = walk_settings(64);
    const RowRange region{100, 250};
    // The seabed's laser known, and no seabed line: the walk follows the seabed stripe as flank.
    auto known = std::make_unique<WalkCase>(*c);
    PipeEnds ends;
    extend_pipe_ends(known->frame.view(), region, small_geometry().table(0), settings, known->search, known->centres, known->classes, ends);
    CHECK(ends.stop[0] == PipeEndStop::Limit);
    CHECK(ends.stop[1] == PipeEndStop::Faded);
    // Seabeds open, the seabed stripe's rows told: the walk goes back to where the flank joined it.
    settings.seabed_open = true;
    settings.seabed_rows = RowRange{176, 184};
    extend_pipe_ends(c->frame.view(), region, small_geometry().table(0), settings, c->search, c->centres, c->classes, ends);
    CHECK(ends.stop[0] == PipeEndStop::SeabedStripe);
    CHECK(ends.stop[1] == PipeEndStop::Faded);
    CHECK(c->search.segment.first_column >= 89);
    CHECK(c->search.segment.first_column <= 93);
    CHECK(ends.added[0] == 120 - c->search.segment.first_column);
    for (int u = 60; u <= 88; ++u) {
        INFO("column " << u);
        CHECK(c->classes[static_cast<std::size_t>(u)] == ColumnClass::Seabed);
    }
    CHECK(c->classes[100] == ColumnClass::Pipe);  // the flank
    // The flank's centres, taken by the walk, lie on it.
    CHECK(std::abs(c->centres.v_q8[105] - static_cast<std::int32_t>((160.0 + 15 * 2.0 / 3.0) * 256.0 + 64.0)) <= 32);
}

TEST_CASE("seabeds open: a shallow flank that crosses the seabed stripe's rows is walked to its end", "[stripe][pipe_ends]") {
    // A wide pipe's flank near its silhouette, a tenth of a row a column: from the segment's end
    // (row 170 at column 150) it comes down into the seabed stripe's rows (176..184) at column 90
    // and fades at column 60 (row 179). Its centres stay level enough in those rows to look like a
    // seabed stripe, but nowhere part from the flank's course: it is walked on to its end.
    auto c = std::make_unique<WalkCase>();
    const auto row_at = [](int u) { return u >= 150 ? 170.0 : 170.0 + (150 - u) * 0.1; };
    for (int u = 60; u <= 250; ++u) {
        c->frame.tent(static_cast<std::uint16_t>(u), static_cast<std::int32_t>(row_at(u) * 256.0 + 64.0), 3, kBright);
    }
    for (int u = 150; u <= 250; ++u) c->centre(u, row_at(u), ColumnClass::Pipe);
    c->search.status = StripeStatus::PipeFound;
    c->search.segment = PipeSegment{150, 250};
    EndSettings settings = walk_settings(120);
    settings.seabed_open = true;
    settings.max_open_columns = 120;
    settings.seabed_rows = RowRange{176, 184};
    PipeEnds ends;
    extend_pipe_ends(c->frame.view(), RowRange{100, 250}, small_geometry().table(0), settings, c->search, c->centres, c->classes, ends);
    CHECK(ends.stop[0] == PipeEndStop::Faded);
    CHECK(c->search.segment.first_column == 60);
    CHECK(c->classes[75] == ColumnClass::Pipe);
}
