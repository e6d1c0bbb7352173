// The whole extraction on painted frames: every case of the pipe in view or not gets its status,
// and never a wrong point.
#include <catch2/catch.hpp>

#include "frame_painter.hpp"
#include "linear_sheet.hpp"
#include "round_pipe_frame.hpp"
#include "slv/stripe/extractor.hpp"

using namespace slv::stripe;
using slv::test::FramePainter;

namespace {

constexpr std::uint16_t kWidth = 320;
constexpr std::uint16_t kHeight = 256;
constexpr std::int32_t kSeabed1 = 180;  // laser 1's stripe row on the seabed
constexpr std::int32_t kSeabed2 = 60;   // laser 2's
constexpr std::int32_t kRaise = 20;     // rows a pipe lifts the stripe

// A quarter-size pinhole sensor: both seabed stripes at 500 mm (rows 180 and 60); the raised rows
// are 143 mm (laser 1) and 53 mm (laser 2) above the seabed.
const slv::test::LinearSheetGeometry& small_geometry() {
    static const slv::test::LinearSheetGeometry g(
        slv::test::LinearSheetModel{kWidth, kHeight, 625, 160, 300, 1200, {{230, -25000}, {230, -85000}}});
    return g;
}

ExtractionSettings small_frame_settings() {
    ExtractionSettings s = small_geometry().settings();
    s.region_half_width = 30;
    return s;
}

struct PipeSpan {
    int first = -1;  // columns of the pipe on this stripe; first < 0: no pipe
    int last = -1;
};

// A stripe on the seabed with an optional pipe segment, a 4-column shadow beside the pipe.
void paint_stripe(FramePainter& f, std::int32_t seabed_row, PipeSpan pipe) {
    for (int u = 0; u < kWidth; ++u) {
        const bool on_pipe = pipe.first >= 0 && u >= pipe.first && u <= pipe.last;
        const bool shadow = pipe.first >= 0 && ((u >= pipe.first - 4 && u < pipe.first) || (u > pipe.last && u <= pipe.last + 4));
        if (shadow) {
            continue;
        }
        const std::int32_t row_q8 = (on_pipe ? seabed_row - kRaise : seabed_row) * 256 + 64;  // + 1/4 px
        f.tent(static_cast<std::uint16_t>(u), row_q8, 3, 180);
    }
}

const FrameResult& extract(const FramePainter& f) {
    static StripeExtractor extractor;
    REQUIRE(extractor.configure(small_frame_settings(), small_geometry().geometry()).ok);
    return extractor.extract(f.view());
}

}  // namespace

TEST_CASE("a pipe across both stripes gives the four boundary points and their centroid", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {100, 200});
    paint_stripe(f, kSeabed2, {100, 200});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    for (const StripeProfile& s : r.stripes) {
        REQUIRE(s.status == StripeStatus::PipeFound);
        REQUIRE(s.has_pipe_peak);
        REQUIRE(s.pipe.first_column == 100);
        REQUIRE(s.pipe.last_column == 200);
        REQUIRE(s.valid_columns == kWidth - 8);
        REQUIRE(s.column_class[150] == ColumnClass::Pipe);
        REQUIRE(s.column_class[50] == ColumnClass::Seabed);
        REQUIRE(s.column_class[98] == ColumnClass::None);
    }
    // Centres: painted 1/4 px below the integer row; the tent's sampling error is far below 1/32 px.
    REQUIRE(std::abs(r.stripes[0].centre_v_q8[150] - ((kSeabed1 - kRaise) * 256 + 64)) <= 8);
    REQUIRE(std::abs(r.stripes[1].centre_v_q8[20] - (kSeabed2 * 256 + 64)) <= 8);
    REQUIRE(r.boundary.p1l.u_q8 == 100 * 256);
    REQUIRE(r.boundary.p1r.u_q8 == 200 * 256);
    REQUIRE(r.boundary.p2l.u_q8 == 100 * 256);
    REQUIRE(std::abs(r.boundary.p2r.v_q8 - ((kSeabed2 - kRaise) * 256 + 64)) <= 8);
    REQUIRE(r.centroid.u_q8 == 150 * 256);
    REQUIRE(std::abs(r.centroid.v_q8 - ((kSeabed1 + kSeabed2) / 2 - kRaise) * 256 - 64) <= 8);
}

TEST_CASE("a yawed pipe crosses the two stripes at different columns", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {80, 170});
    paint_stripe(f, kSeabed2, {140, 250});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    REQUIRE(r.stripes[0].pipe.first_column == 80);
    REQUIRE(r.stripes[0].pipe.last_column == 170);
    REQUIRE(r.stripes[1].pipe.first_column == 140);
    REQUIRE(r.stripes[1].pipe.last_column == 250);
}

TEST_CASE("no pipe in view: both stripes, no features", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {});
    paint_stripe(f, kSeabed2, {});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::PipeNotInView);
    REQUIRE(r.stripes[0].status == StripeStatus::NoPipe);
    REQUIRE(r.stripes[0].valid_columns == kWidth);
    REQUIRE(r.stripes[1].column_class[10] == ColumnClass::Seabed);
}

TEST_CASE("only one stripe visible", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed2, {100, 200});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::OneStripe);
    REQUIRE(r.stripes[0].status == StripeStatus::NotFound);
    REQUIRE(r.stripes[1].status == StripeStatus::PipeFound);  // the lone stripe is laser 2's
}

TEST_CASE("a pipe at the image edge gives no boundary point there", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {0, 90});
    paint_stripe(f, kSeabed2, {0, 90});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::PipeAtImageEdge);
    REQUIRE(r.stripes[0].status == StripeStatus::PipeAtImageEdge);
    REQUIRE(r.stripes[0].pipe.last_column == 90);
}

TEST_CASE("a pipe on one stripe only", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {100, 200});
    paint_stripe(f, kSeabed2, {});
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::PipeOnOneStripe);
}

TEST_CASE("a dark frame has no stripe", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    f.noise(3, 7);
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::NoStripe);
    REQUIRE(r.stripes[0].valid_columns == 0);
    REQUIRE(r.stripes[1].valid_columns == 0);
}

TEST_CASE("noise and speckle blobs do not move the features", "[stripe][extractor]") {
    FramePainter f(kWidth, kHeight, 8);
    paint_stripe(f, kSeabed1, {100, 200});
    paint_stripe(f, kSeabed2, {100, 200});
    f.noise(4, 12345);
    f.blob(30, 150, 2, 250);  // marine snow inside laser 1's region
    f.blob(250, 75, 2, 250);  // and laser 2's
    const FrameResult& r = extract(f);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    REQUIRE(r.stripes[0].blobs_removed >= 1);
    REQUIRE(r.stripes[1].blobs_removed >= 1);
    REQUIRE(r.stripes[0].pipe.first_column == 100);
    REQUIRE(r.stripes[1].pipe.last_column == 200);
    for (std::uint16_t u = 0; u < kWidth; ++u) {
        if (r.stripes[0].column_class[u] == ColumnClass::Seabed) {
            REQUIRE(std::abs(r.stripes[0].centre_v_q8[u] - (kSeabed1 * 256 + 64)) <= 64);  // 1/4 px
        }
    }
}

TEST_CASE("a frame of the wrong size is refused", "[stripe][extractor]") {
    FramePainter f(kWidth + 2, kHeight, 8);
    static StripeExtractor extractor;
    REQUIRE(extractor.configure(small_frame_settings(), small_geometry().geometry()).ok);
    REQUIRE(extractor.extract(f.view()).status == FrameStatus::FrameMismatch);
    REQUIRE(extractor.extract(slv::image::ImageView{}).status == FrameStatus::FrameMismatch);
}

namespace {

// A converging mounting like the reference sensor's (full size): laser 1's stripe at row
// 860 - 231545 / z, laser 2's at 163 + 231545 / z; the sheets cross at 665 mm.
const slv::test::LinearSheetGeometry& converging_geometry() {
    static const slv::test::LinearSheetGeometry g(
        slv::test::LinearSheetModel{1280, 1024, 2500, 640, 300, 1200, {{860, -231545}, {163, 231545}}});
    return g;
}

// A free span in front of the crossing over a seabed behind it: seabed at 700 mm (laser 1 at row
// 529, laser 2 at 494), the pipe top at 480 mm (laser 1 at 378, laser 2 at 645) over columns
// 500-800, a 4-column shadow beside it. The stripes cross in the image: in row order the peaks
// are laser 1's pipe, laser 2's seabed, laser 1's seabed, laser 2's pipe. Split by rows, the same
// peaks read as a seabed at 633 mm on the other sheets (sheets swapped on the seabed).
FramePainter crossing_stripes_frame() {
    FramePainter f(1280, 1024, 8);
    for (int u = 0; u < 1280; ++u) {
        const bool pipe = u >= 500 && u <= 800;
        if (!pipe && u >= 496 && u <= 804) continue;  // shadow
        const auto column = static_cast<std::uint16_t>(u);
        f.tent(column, (pipe ? 378 : 529) * 256 + 64, 3, 180);
        f.tent(column, (pipe ? 645 : 494) * 256 + 64, 3, 180);
    }
    return f;
}

}  // namespace

TEST_CASE("converging sheets: stripes that cross in the image are extracted in two bands of rows each",
          "[stripe][extractor]") {
    const FramePainter f = crossing_stripes_frame();
    static StripeExtractor extractor;
    ExtractionSettings s = converging_geometry().settings();
    REQUIRE(extractor.configure(s, converging_geometry().geometry()).ok);
    // Without a hint both readings explain the peaks equally, and they differ only in which laser
    // each seabed stripe is: the pipe is extracted (its ends fade, its rows are clear of the
    // seabeds'), no seabed centre is emitted.
    const FrameResult& open = extractor.extract(f.view());
    REQUIRE(open.attribution == Attribution::SeabedAmbiguous);
    REQUIRE(open.status == FrameStatus::FeaturesFound);
    for (int laser = 0; laser < 2; ++laser) {
        const StripeProfile& p = open.stripes[static_cast<std::size_t>(laser)];
        CHECK(p.pipe.first_column == 500);
        CHECK(p.pipe.last_column == 800);
        CHECK(p.seabed_peak_depth_mm == 0);
        for (std::uint16_t u = 0; u < 1280; ++u) {
            if (p.column_class[u] == ColumnClass::None) continue;
            REQUIRE(p.column_class[u] == ColumnClass::Pipe);
            REQUIRE(std::abs(p.centre_v_q8[u] - ((laser == 0 ? 378 : 645) * 256 + 64)) <= 16);
        }
        CHECK(p.valid_columns >= 295);
        CHECK(p.valid_columns <= 301);
    }

    // The DVL says 700 mm: the crossing reading. Each laser's region is two bands that skip the
    // other laser's stripe between them.
    REQUIRE(extractor.configure(s, converging_geometry().geometry()).ok);
    extractor.set_seabed_hint(700);
    const FrameResult& r = extractor.extract(f.view());
    REQUIRE(r.attribution == Attribution::ResolvedByHint);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    const StripeProfile& l1 = r.stripes[0];
    const StripeProfile& l2 = r.stripes[1];
    for (const StripeProfile* p : {&l1, &l2}) {
        CHECK(p->region_bands == 2);
        CHECK(p->status == StripeStatus::PipeFound);
        CHECK(p->pipe.first_column == 500);
        CHECK(p->pipe.last_column == 800);
    }
    CHECK(l1.band_gap_top > 378);
    CHECK(l1.band_gap_top <= 494);
    CHECK(l1.band_gap_bottom >= 494);
    CHECK(l1.band_gap_bottom < 529);
    CHECK(l2.band_gap_top > 494);
    CHECK(l2.band_gap_bottom < 645);
    CHECK(l1.seabed_peak_depth_mm >= 695);
    CHECK(l1.seabed_peak_depth_mm <= 705);
    // Every centre is its own laser's: laser 1 on rows 378 (pipe) and 529, laser 2 on 645 and 494.
    for (std::uint16_t u = 0; u < 1280; ++u) {
        const bool pipe = u >= 500 && u <= 800;
        if (l1.column_class[u] != ColumnClass::None) {
            REQUIRE(std::abs(l1.centre_v_q8[u] - ((pipe ? 378 : 529) * 256 + 64)) <= 16);
        }
        if (l2.column_class[u] != ColumnClass::None) {
            REQUIRE(std::abs(l2.centre_v_q8[u] - ((pipe ? 645 : 494) * 256 + 64)) <= 16);
        }
    }
    CHECK(l1.valid_columns > 1200);
    CHECK(l2.valid_columns > 1200);
    extractor.set_seabed_hint(0);
}

namespace {

// Every centre the frame emits for each laser lies on its own laser's row over the painted round
// pipe (within 1 px), and at least `min_pipe_centres` of each laser's are on the pipe. With
// pipe_only, the frame may emit no other centre (the seabed left open, or another laser's light).
void check_own_sheet(const FrameResult& r, const slv::test::RoundPipeScene& scene, bool pipe_only, int min_pipe_centres) {
    for (int laser = 0; laser < 2; ++laser) {
        const StripeProfile& p = r.stripes[static_cast<std::size_t>(laser)];
        INFO("laser " << laser + 1);
        int checked = 0;
        for (std::uint16_t u = 0; u < 1280; ++u) {
            if (p.column_class[u] == ColumnClass::None) continue;
            INFO("column " << u);
            if (pipe_only) REQUIRE(p.column_class[u] == ColumnClass::Pipe);
            if (p.column_class[u] != ColumnClass::Pipe) continue;
            const std::int32_t z_q8 = slv::test::round_pipe_depth_q8(scene, u);
            REQUIRE(z_q8 > 0);
            REQUIRE(std::abs(p.centre_v_q8[u] - slv::test::converging_row_q8(laser, z_q8)) <= 256);
            ++checked;
        }
        CHECK(checked > min_pipe_centres);
    }
}

const FrameResult& extract_round_pipe(StripeExtractor& extractor, const slv::test::FramePainter& f,
                                      const ExtractionSettings& s = slv::test::converging_test_geometry().settings()) {
    REQUIRE(extractor.configure(s, slv::test::converging_test_geometry().geometry()).ok);
    return extractor.extract(f.view());
}

}  // namespace

TEST_CASE("converging sheets: a round pipe's mirror reading is a trough, so the frame is read without a hint",
          "[stripe][extractor]") {
    // Seabed 574 mm under the pipe, sloping by 40 mm over the image's width (its stripes slant by
    // about 25 rows), a pipe of radius 45 mm with its top at 487 mm, in front of the crossing:
    // laser 1 at rows 385 (top) and about 457, laser 2 at about 566 and 638. The lasers swapped (a
    // seabed near 1040 mm, a pipe 250 mm tall) explain the row peaks as well, and the slanted
    // seabed stripes do not reach beyond the pipe at their peaks' rows (no footprint rule applies);
    // so do the seabeds alone swapped.
    slv::test::RoundPipeScene scene;
    scene.seabed_slope_mm_per_1000_columns = 31;
    const slv::test::FramePainter f = slv::test::round_pipe_frame(scene);
    static StripeExtractor extractor;
    ExtractionSettings s = slv::test::converging_test_geometry().settings();
    REQUIRE(extractor.configure(s, slv::test::converging_test_geometry().geometry()).ok);
    const FrameResult& r = extractor.extract(f.view());
    // The mirror's pipes are troughs: the pipes are attributed, the seabeds stay open.
    REQUIRE(r.attribution == Attribution::SeabedAmbiguous);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    for (int laser = 0; laser < 2; ++laser) {
        const StripeProfile& p = r.stripes[static_cast<std::size_t>(laser)];
        INFO("laser " << laser + 1);
        CHECK(p.pipe_peak_row == (laser == 0 ? 385 : 638));
        int checked = 0;
        for (std::uint16_t u = 0; u < 1280; ++u) {
            if (p.column_class[u] != ColumnClass::Pipe) continue;
            const std::int32_t z_q8 = slv::test::round_pipe_depth_q8(scene, u);
            REQUIRE(z_q8 > 0);
            REQUIRE(std::abs(p.centre_v_q8[u] - slv::test::converging_row_q8(laser, z_q8)) <= 256);
            ++checked;
        }
        CHECK(checked > 300);
    }
    // Without the cross-section (no bulge is enough) the same frame is ambiguous.
    s.min_pipe_bulge_q8 = 256;
    REQUIRE(extractor.configure(s, slv::test::converging_test_geometry().geometry()).ok);
    const FrameResult& no_cue = extractor.extract(f.view());
    CHECK(describe(no_cue.attribution) == std::string(describe(Attribution::Ambiguous)));
    CHECK(no_cue.status == FrameStatus::StripesAmbiguous);
}

namespace {

// A pipe of radius `radius` mm with its top at `top` mm on a level seabed at `seabed` mm.
slv::test::RoundPipeScene resting_pipe(std::int32_t seabed, std::int32_t top, std::int32_t radius) {
    slv::test::RoundPipeScene scene;
    scene.seabed_mm = seabed;
    scene.top_mm = top;
    scene.radius_mm = radius;
    return scene;
}

// The frame read with its pipe stripes followed through each other, features found, every centre
// its own laser's and at least 60 of each on the pipe.
const FrameResult& expect_pipes_cross(StripeExtractor& extractor, const slv::test::FramePainter& f, const slv::test::RoundPipeScene& scene) {
    const FrameResult& r = extract_round_pipe(extractor, f);
    INFO(describe(r.attribution) << "; " << describe(r.refused_attribution) << ": " << describe(r.refusal));
    REQUIRE(r.attribution == Attribution::PipesCross);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    check_own_sheet(r, scene, false, 60);
    return r;
}

// Seabed at 665 mm, where the converging test sheets cross, sloping by `slope` mm over 1000
// columns; a pipe of radius 50 mm with its top at 520 mm.
slv::test::RoundPipeScene pipe_over_crossing_seabed(int slope) {
    slv::test::RoundPipeScene scene = resting_pipe(665, 520, 50);
    scene.seabed_slope_mm_per_1000_columns = slope;
    return scene;
}

}  // namespace

TEST_CASE("converging sheets: a seabed at the sheets' crossing is both lasers' stripe; the pipes are read, the seabed is not",
          "[stripe][extractor]") {
    // Seabed at 665 mm, where the sheets cross: both seabed stripes on row 512. A pipe of radius
    // 50 mm with its top at 520 mm: laser 1 at row 415, laser 2 at 608. No other reading fits (the
    // seabeds swapped with a pipe step by 145 mm), so the frame is read without a hint; the seabed's
    // centres are left out (either laser's), every pipe centre is its own laser's.
    const slv::test::RoundPipeScene scene = pipe_over_crossing_seabed(0);
    static StripeExtractor extractor;
    const FrameResult& r = extract_round_pipe(extractor, slv::test::round_pipe_frame(scene));
    INFO(describe(r.refusal));
    REQUIRE(r.attribution == Attribution::SeabedAmbiguous);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    CHECK(r.refusal == ReadingRefusal::None);
    check_own_sheet(r, scene, true, 300);
}

TEST_CASE("converging sheets: where the seabed at the crossing slopes, the two seabed stripes part and neither is a pipe",
          "[stripe][extractor]") {
    // As above, the seabed sloping by 12 mm over 1000 columns: at the image's edges it lies 8 mm
    // off the crossing, and the lasers' seabed stripes there lie up to 9 rows apart. On one sheet
    // the other laser's seabed stripe is a step (the envelope's seed-2 free span #23 has it raised,
    // "[envelope-safety]"). Every centre emitted is its own laser's, and no seabed centre.
    const slv::test::RoundPipeScene scene = pipe_over_crossing_seabed(12);
    static StripeExtractor extractor;
    const FrameResult& r = extract_round_pipe(extractor, slv::test::round_pipe_frame(scene));
    INFO(describe(r.refusal));
    REQUIRE(r.attribution == Attribution::SeabedAmbiguous);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    check_own_sheet(r, scene, true, 300);
}

TEST_CASE("converging sheets: a pipe just behind the sheets' crossing is not read as the stripes crossing in front of it",
          "[stripe][extractor]") {
    // Seabed at 740 mm, a pipe of radius 40 mm with its top at 680 mm, just behind the crossing at
    // 665 mm: laser 1 on the pipe's top at row 520, laser 2 at 503, the seabeds at 547 and 476.
    // Each pipe peak is also the other laser's at about 650 mm, in front of the crossing: that way
    // of sharing them out interleaves the lasers' rows (the stripes would cross), and it makes both
    // pipes troughs. The cross-sections decide; without them (no bulge is enough) it is ambiguous.
    const slv::test::RoundPipeScene scene = resting_pipe(740, 680, 40);
    const slv::test::FramePainter f = slv::test::round_pipe_frame(scene);
    static StripeExtractor extractor;
    ExtractionSettings s = slv::test::converging_test_geometry().settings();
    const FrameResult& r = extract_round_pipe(extractor, f, s);
    INFO(describe(r.attribution) << "; " << describe(r.refusal));
    REQUIRE(r.attribution == Attribution::ResolvedByCrossSection);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    check_own_sheet(r, scene, false, 200);
    s.min_pipe_bulge_q8 = 256;
    CHECK(extract_round_pipe(extractor, f, s).status == FrameStatus::StripesAmbiguous);
}

TEST_CASE("converging sheets: with the hint, a wide pipe whose flanks cross the other laser's band leaves the seabeds open",
          "[stripe][extractor]") {
    // Seabed at 748 mm behind the crossing (laser 2 at row 473, laser 1 at 550), a pipe of radius
    // 93 mm with its top at 562 mm in front of it (laser 1 at 448, laser 2 at 575): the stripes cross
    // in the image. The DVL's 748 mm takes the reading whose rows interleave, but laser 1's flank
    // runs from 448 down past the band edge at row 460 towards its widest point (row 505): bands
    // cannot hold it. The reading with the seabeds traded parts the rows: the pipe is read in it
    // with the seabeds open, as without the hint.
    const slv::test::RoundPipeScene scene = resting_pipe(748, 562, 93);
    const slv::test::FramePainter f = slv::test::round_pipe_frame(scene);
    static StripeExtractor extractor;
    REQUIRE(extractor.configure(slv::test::converging_test_geometry().settings(), slv::test::converging_test_geometry().geometry()).ok);
    extractor.set_seabed_hint(748);
    const FrameResult& r = extractor.extract(f.view());
    INFO(describe(r.attribution) << "; " << describe(r.refused_attribution) << ": " << describe(r.refusal));
    REQUIRE(r.attribution == Attribution::SeabedAmbiguous);
    REQUIRE(r.status == FrameStatus::FeaturesFound);
    check_own_sheet(r, scene, true, 300);
    extractor.set_seabed_hint(0);
}

TEST_CASE("converging sheets: a pipe whose surface passes the sheets' crossing has its two stripes followed through each other",
          "[stripe][extractor]") {
    // Seabed at 760 mm behind the crossing (laser 2 at row 468 above, laser 1 at 555 below), a pipe
    // of radius 60 mm with its top at 640 mm in front of it (laser 1 at 498, laser 2 at 525): each
    // stripe runs from its silhouette ends (700 mm, still behind the crossing) through the other
    // where the surface passes 665 mm. Rows part the seabeds only; each pipe stripe is followed
    // column by column, and only one way of parting them where they met makes both pipes on their
    // own sheets. Every centre is its own laser's; the mixed columns have none.
    const slv::test::RoundPipeScene scene = resting_pipe(760, 640, 60);
    const slv::test::FramePainter f = slv::test::round_pipe_frame(scene);
    static StripeExtractor extractor;
    const FrameResult& r = expect_pipes_cross(extractor, f, scene);
    // The boundary points at the silhouette's ends, within a column.
    int first = 1280, last = -1;
    for (int u = 0; u < 1280; ++u) {
        if (slv::test::round_pipe_depth_q8(scene, u) < 0) continue;
        first = u < first ? u : first;
        last = u;
    }
    for (const StripeProfile& p : r.stripes) {
        CHECK(std::abs(int{p.pipe.first_column} - first) <= 1);
        CHECK(std::abs(int{p.pipe.last_column} - last) <= 1);
    }
    // Without the shape (no bulge is enough) the stripes cannot be told apart.
    ExtractionSettings s = slv::test::converging_test_geometry().settings();
    s.min_pipe_bulge_q8 = 256;
    const FrameResult& blind = extract_round_pipe(extractor, f, s);
    CHECK(blind.status == FrameStatus::StripesAmbiguous);
    CHECK(blind.refusal == ReadingRefusal::CrossingNotFollowed);
}

TEST_CASE("converging sheets: a pipe whose top touches the sheets' crossing has its stripes parted as they met", "[stripe][extractor]") {
    // Seabed at 760 mm, a pipe of radius 48 mm with its top at 664 mm, a millimetre in front of the
    // crossing: the two stripes meet on the top and part again on the same sides.
    const slv::test::RoundPipeScene scene = resting_pipe(760, 664, 48);
    static StripeExtractor extractor;
    expect_pipes_cross(extractor, slv::test::round_pipe_frame(scene), scene);
}
