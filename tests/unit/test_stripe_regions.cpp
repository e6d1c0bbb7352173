// Eq. 4: which laser each minimum of T belongs to, by the sheet geometry; each laser's region and
// its pipe peak; ambiguity said, never guessed.
#include <catch2/catch.hpp>

#include <vector>

#include "linear_sheet.hpp"
#include "slv/stripe/stripe_regions.hpp"

using namespace slv::stripe;
using slv::test::LinearSheetGeometry;
using slv::test::LinearSheetModel;

namespace {

// The paper's parallel mounting: both stripes move up on a nearer surface; laser 2 is the upper.
// Laser 1 at depth z: row 870 - 100000 / z; laser 2: 870 - 260000 / z.
const LinearSheetGeometry& parallel() {
    static const LinearSheetGeometry g;
    return g;
}

// A converging mounting like the reference sensor's: laser 1 moves up and laser 2 down on a nearer
// surface; the stripes cross at 665 mm. Laser 1: 859.5 - 231545 / z, laser 2: 163.5 + 231545 / z.
const LinearSheetGeometry& converging() {
    static const LinearSheetGeometry g(LinearSheetModel{1280, 1024, 2500, 640, 300, 1200, {{860, -231545}, {163, 231545}}});
    return g;
}

PeakAttribution attribute(const std::vector<RowPeak>& peaks, const LinearSheetGeometry& g, DepthHint hint = {}) {
    ExtractionSettings s = g.settings();
    s.region_half_width = 40;
    return attribute_peaks(peaks.data(), static_cast<std::uint8_t>(peaks.size()), PeakFootprints{}, s, g.geometry(), hint);
}

}  // namespace

TEST_CASE("parallel mounting: the first and third peaks are the pipe (paper Fig. 4)", "[stripe][eq4]") {
    // Seabed at 500 mm (rows 350, 670), a pipe 65 mm high (rows 272, 641).
    const auto a = attribute({{272, 900}, {352, 2000}, {641, 800}, {670, 2500}}, parallel());
    REQUIRE(a.status == Attribution::Unique);
    const auto& r = a.regions;
    REQUIRE(r[1].found);  // laser 2 is the upper stripe
    REQUIRE(r[1].has_pipe_peak);
    REQUIRE(r[1].pipe_peak_row == 272);
    REQUIRE(r[1].seabed_peak_row == 352);
    REQUIRE(r[1].rows.top == 232);
    REQUIRE(r[1].rows.bottom == 392);
    REQUIRE(r[0].pipe_peak_row == 641);
    REQUIRE(r[0].seabed_peak_row == 670);
    REQUIRE(r[0].rows.top == 601);
    REQUIRE(r[0].rows.bottom == 710);
    REQUIRE(r[0].seabed_depth_mm == 500);
    REQUIRE(a.unattributed_peaks == 0);
    CHECK(a.other_readings == 0);  // parallel sheets: no other reading fits
}

TEST_CASE("a pipe top 300 mm above the seabed stays its laser's pipe", "[stripe][eq4]") {
    // Seabed at 700 mm: rows 499 (laser 2) and 727 (laser 1); the pipe's top at 400 mm: 220 and 620.
    // Laser 1's pipe peak lies nearer to laser 2's seabed than to its own.
    const auto a = attribute({{220, 900}, {499, 2000}, {620, 800}, {727, 2500}}, parallel());
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.laser_of_peak[0] == 1);
    CHECK(a.laser_of_peak[1] == 1);
    CHECK(a.laser_of_peak[2] == 0);
    CHECK(a.laser_of_peak[3] == 0);
    CHECK(a.regions[0].pipe_peak_row == 620);
    CHECK(a.regions[1].pipe_peak_row == 220);
    // The regions are split between laser 2's seabed and laser 1's pipe.
    CHECK(a.regions[1].rows.bottom < a.regions[0].rows.top);
    CHECK(a.regions[0].rows.top <= 620 - 20);
}

TEST_CASE("converging mounting, raised pipe, four equally spaced peaks", "[stripe][eq4]") {
    // Seabed at 450 mm: rows 345 (laser 1) and 678 (laser 2); a 75 mm pipe: 242 and 781.
    const auto a = attribute({{242, 900}, {345, 2000}, {678, 2500}, {781, 800}}, converging());
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.regions[0].pipe_peak_row == 242);
    CHECK(a.regions[0].seabed_peak_row == 345);
    CHECK(a.regions[1].pipe_peak_row == 781);
    CHECK(a.regions[1].seabed_peak_row == 678);
}

TEST_CASE("converging mounting, seabed only, both lasers fit either stripe: ambiguous until a hint decides", "[stripe][eq4]") {
    // Seabed at 550 mm: rows 438 (laser 1) and 584 (laser 2); swapped, both stripes fit 842 mm.
    const std::vector<RowPeak> peaks{{438, 2000}, {584, 2000}};
    const auto a = attribute(peaks, converging());
    CHECK(a.status == Attribution::Ambiguous);
    CHECK_FALSE(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
    CHECK(a.unattributed_peaks == 2);
    DepthHint hint;
    hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = 560;
    const auto b = attribute(peaks, converging(), hint);
    REQUIRE(b.status == Attribution::ResolvedByHint);
    CHECK(b.regions[0].seabed_peak_row == 438);
    CHECK(b.regions[1].seabed_peak_row == 584);
    hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = 2000;  // fits neither: still ambiguous
    CHECK(attribute(peaks, converging(), hint).status == Attribution::Ambiguous);
}

TEST_CASE("converging mounting, raised pipe: a symmetric sensor's mirror reading is ambiguous until a hint decides",
          "[stripe][eq4]") {
    // Seabed at 550 mm (438, 584), pipe top at 475 mm (372, 651). Read with the lasers swapped, the
    // pipe peaks would lie in front of the other laser's seabed and interleave: refused. But the
    // mirror reading (seabed peaks 372 and 651 at 1108 mm, an object 268 mm high at 840 mm) fits the
    // geometry as well: nothing in one frame tells them apart.
    const std::vector<RowPeak> peaks{{372, 900}, {438, 2000}, {584, 2000}, {651, 900}};
    const auto a = attribute(peaks, converging());
    CHECK(a.status == Attribution::Ambiguous);
    CHECK_FALSE(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
    DepthHint hint;
    hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = 520;  // the DVL: 30 mm off is still decisive
    const auto b = attribute(peaks, converging(), hint);
    REQUIRE(b.status == Attribution::ResolvedByHint);
    CHECK(b.regions[0].seabed_peak_row == 438);
    CHECK(b.regions[0].pipe_peak_row == 372);
    CHECK(b.regions[1].seabed_peak_row == 584);
    CHECK(b.regions[1].pipe_peak_row == 651);
    // Limiting the range to the near side of the crossing removes the mirror reading.
    ExtractionSettings near_side = converging().settings();
    near_side.max_depth_mm = 660;
    near_side.region_half_width = 40;
    CHECK(attribute_peaks(peaks.data(), 4, PeakFootprints{}, near_side, converging().geometry(), DepthHint{}).status == Attribution::Unique);
}

TEST_CASE("no pipe in view: one peak per stripe", "[stripe][eq4]") {
    const auto a = attribute({{350, 2000}, {670, 2500}}, parallel());
    REQUIRE(a.status == Attribution::Unique);
    const auto& r = a.regions;
    REQUIRE(r[0].found);
    REQUIRE(r[1].found);
    REQUIRE_FALSE(r[0].has_pipe_peak);
    REQUIRE_FALSE(r[1].has_pipe_peak);
    REQUIRE(r[0].seabed_peak_row == 670);
    REQUIRE(r[1].seabed_peak_row == 350);
}

TEST_CASE("a lone stripe goes to the only laser whose sheet can be imaged there", "[stripe][eq4]") {
    // Row 670 is laser 1 at 500 mm; laser 2 would be at 1300 mm, beyond the range.
    const auto a = attribute({{670, 2500}}, parallel());
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
}

TEST_CASE("a peak that neither sheet can produce is dropped and counted", "[stripe][eq4]") {
    // Row 900 is below both parallel sheets' images within 300-1200 mm.
    const auto a = attribute({{350, 2000}, {670, 2500}, {900, 3000}}, parallel());
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.laser_of_peak[2] == -1);
    CHECK(a.unattributed_peaks == 1);
    CHECK(a.regions[0].rows.bottom == 710);
}

TEST_CASE("seabed peaks too far apart in depth are not one seabed", "[stripe][eq4]") {
    // Laser 2 at row 100 is 338 mm, laser 1 at 700 is 588 mm: 250 mm apart, more than the step allowed.
    const auto a = attribute({{100, 2000}, {700, 2500}}, parallel());
    CHECK(a.status == Attribution::Unique);
    CHECK(a.regions[0].found != a.regions[1].found);  // only one of them is explained as a seabed
}

TEST_CASE("no peaks: nothing attributed", "[stripe][eq4]") {
    const auto a = attribute({}, parallel());
    CHECK(a.status == Attribution::NoPeaks);
    CHECK_FALSE(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
}

namespace {

// A 1280 x 1024 frame with bright stripes (3 rows, gray 200) over column ranges, background 10.
struct StripeFrame {
    std::vector<std::uint8_t> pixels = std::vector<std::uint8_t>(1280 * 1024, 10);
    void stripe(int row, int first, int last) {
        for (int v = row - 1; v <= row + 1; ++v)
            for (int u = first; u <= last; ++u) pixels[static_cast<std::size_t>(v) * 1280 + u] = 200;
    }
    [[nodiscard]] slv::image::ImageView view() const { return {pixels.data(), 1280, 1024, 1280}; }
};

PeakFootprints footprints_of(const StripeFrame& f, const std::vector<RowPeak>& peaks) {
    PeakFootprints out;
    find_peak_footprints(f.view(), peaks.data(), static_cast<std::uint8_t>(peaks.size()), 16, out);
    return out;
}

}  // namespace

TEST_CASE("footprints: the columns of each peak's stripe, sampled every 8th column", "[stripe][eq4]") {
    StripeFrame f;
    f.stripe(300, 0, 1279);   // a seabed across the image
    f.stripe(500, 0, 399);    // a seabed broken by a pipe ...
    f.stripe(450, 400, 799);  // ... whose stripe fills the gap
    f.stripe(500, 800, 1279);
    const std::vector<RowPeak> peaks{{300, 1}, {450, 1}, {500, 1}};
    const PeakFootprints fp = footprints_of(f, peaks);
    REQUIRE(fp.valid);
    CHECK(fp.columns[0] == 160);
    CHECK(fp.columns[1] == 50);
    CHECK(fp.columns[2] == 110);
    CHECK(footprints_overlap(fp, 0, 2));        // two full-width stripes: two lasers
    CHECK_FALSE(footprints_overlap(fp, 1, 2));  // the pipe fills its seabed's gap: one laser
    CHECK(footprints_overlap(fp, 0, 1));
    PeakFootprints none;
    CHECK_FALSE(footprints_overlap(none, 0, 2));  // without footprints, no refusal
}

TEST_CASE("a peak on the columns of a laser's seabed is not that laser's raised surface", "[stripe][eq4]") {
    // Parallel mounting with tables from 200 mm, seabed at 600 mm: laser 2 at row 437, laser 1 at
    // 703, both across the image. Row 437 is also where laser 1 would image a surface at 231 mm,
    // 369 mm in front of its seabed; but that surface would hide laser 1's seabed in its columns.
    static const LinearSheetGeometry near(LinearSheetModel{1280, 1024, 2500, 640, 200, 1200, {{870, -100000}, {870, -260000}}});
    StripeFrame f;
    f.stripe(437, 0, 1279);
    f.stripe(703, 0, 1279);
    const std::vector<RowPeak> peaks{{437, 2000}, {703, 2500}};
    ExtractionSettings s = near.settings();
    s.region_half_width = 40;
    s.pair_min_depth_mm = 1100;  // a lone laser 1 would not be missing its partner: a full rival
    s.max_pipe_height_mm = 400;  // a surface 369 mm above the seabed may be a pipe here
    const PeakAttribution a = attribute_peaks(peaks.data(), 2, footprints_of(f, peaks), s, near.geometry(), DepthHint{});
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.laser_of_peak[0] == 1);
    CHECK(a.laser_of_peak[1] == 0);
    // Rows alone cannot tell the readings apart.
    CHECK(attribute_peaks(peaks.data(), 2, PeakFootprints{}, s, near.geometry(), DepthHint{}).status == Attribution::Ambiguous);
}

TEST_CASE("a lone stripe nearer than both stripes can be seen goes to the laser still in the image", "[stripe][eq4]") {
    // Parallel mounting: laser 2 (870 - 260000 / z) leaves the top of the image below 299 mm.
    // A lone peak at row 520 is laser 1 at 286 mm, or laser 2 at 743 mm; at 743 mm laser 1's
    // stripe would be in the image as well, and it is not: laser 1.
    // Tables from 200 mm, where only laser 1 is in the image.
    static const LinearSheetGeometry near(LinearSheetModel{1280, 1024, 2500, 640, 200, 1200, {{870, -100000}, {870, -260000}}});
    ExtractionSettings s = near.settings();
    s.region_half_width = 40;
    s.pair_min_depth_mm = 299;
    const std::vector<RowPeak> peaks{{520, 2000}};
    const PeakAttribution a = attribute_peaks(peaks.data(), 1, PeakFootprints{}, s, near.geometry(), DepthHint{});
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.laser_of_peak[0] == 0);
    CHECK(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
    // Where both stripes are expected at every depth, the lone peak fits either laser.
    s.pair_min_depth_mm = 0;
    CHECK(attribute_peaks(peaks.data(), 1, PeakFootprints{}, s, near.geometry(), DepthHint{}).status == Attribution::Ambiguous);
}

TEST_CASE("the hint decides only when the mirror reading lies a tolerance farther from it", "[stripe][eq4]") {
    // Converging seabed-only frame (rows 438 / 584): 550 mm, or 842 mm mirrored.
    const std::vector<RowPeak> peaks{{438, 2000}, {584, 2000}};
    DepthHint hint;
    hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = 600;  // 50 from one, 242 from the other
    // The default tolerance at 600 mm: 20 mm + 6 % = 56 mm; 242 >= 50 + 56.
    const PeakAttribution decided = attribute(peaks, converging(), hint);
    CHECK(decided.status == Attribution::ResolvedByHint);
    CHECK(decided.regions[0].seabed_peak_row == 438);
    CHECK(decided.other_readings >= 1);  // the mirror reading the hint ruled out
    ExtractionSettings s = converging().settings();
    s.region_half_width = 40;
    s.hint_tolerance_mm = 160;  // 196 mm at 600 mm: 242 is less than 50 + 196 mm, undecided
    CHECK(attribute_peaks(peaks.data(), 2, PeakFootprints{}, s, converging().geometry(), hint).status ==
          Attribution::Ambiguous);
    s.hint_tolerance_mm = 20;
    s.hint_tolerance_permille = 300;  // the part that scales with depth: 20 + 180 mm, undecided too
    CHECK(attribute_peaks(peaks.data(), 2, PeakFootprints{}, s, converging().geometry(), hint).status ==
          Attribution::Ambiguous);
    // A hint farther than its tolerance from every reading says nothing.
    hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = 700;  // 150 and 142 mm off
    CHECK(attribute(peaks, converging(), hint).status == Attribution::Ambiguous);
}

namespace {

// Converging-mounting frames with footprints: each stripe 3 rows high over its columns.
struct ScenePeak {
    int row;
    int first, last;  // columns; a second range for a seabed broken by a pipe
    int first2 = -1, last2 = -1;
    std::int32_t depth = 2000;
};

ExtractionSettings converging_settings() {
    ExtractionSettings s = converging().settings();
    s.region_half_width = 40;
    return s;
}

PeakAttribution attribute_scene(const std::vector<ScenePeak>& scene, DepthHint hint = {},
                                const ExtractionSettings& s = converging_settings()) {
    StripeFrame f;
    std::vector<RowPeak> peaks;
    for (const ScenePeak& p : scene) {
        f.stripe(p.row, p.first, p.last);
        if (p.first2 >= 0) f.stripe(p.row, p.first2, p.last2);
        peaks.push_back({static_cast<std::uint16_t>(p.row), p.depth});
    }
    return attribute_peaks(peaks.data(), static_cast<std::uint8_t>(peaks.size()), footprints_of(f, peaks), s,
                           converging().geometry(), hint);
}

// Only the seabeds open: each pipe peak on its laser, in the reading whose rows do not interleave.
void check_seabeds_open(const PeakAttribution& a, std::uint16_t pipe1, std::uint16_t pipe2) {
    REQUIRE(a.status == Attribution::SeabedAmbiguous);
    CHECK(a.regions[0].pipe_peak_row == pipe1);
    CHECK(a.regions[1].pipe_peak_row == pipe2);
    CHECK(a.regions[0].band_count == 1);
    CHECK(a.regions[1].band_count == 1);
}

DepthHint hint_at(std::int32_t mm) {
    DepthHint h;
    h.seabed_depth_mm[0] = h.seabed_depth_mm[1] = mm;
    return h;
}

}  // namespace

TEST_CASE("footprints: a surface seen on both sides of another peak's columns encloses it", "[stripe][eq4]") {
    StripeFrame f;
    f.stripe(500, 0, 499);  // a seabed broken by a pipe
    f.stripe(500, 800, 1279);
    f.stripe(450, 500, 799);  // the pipe
    f.stripe(300, 0, 1279);   // the other laser's unbroken seabed
    const std::vector<RowPeak> peaks{{300, 1}, {450, 1}, {500, 1}};
    const PeakFootprints fp = footprints_of(f, peaks);
    CHECK(footprint_encloses(fp, 2, 1));  // the broken seabed reaches beyond both ends of the pipe
    CHECK(footprint_encloses(fp, 0, 1));
    CHECK_FALSE(footprint_encloses(fp, 1, 2));
    CHECK_FALSE(footprint_encloses(fp, 0, 2));  // same ends: not beyond them
    CHECK_FALSE(footprint_encloses(PeakFootprints{}, 2, 1));
}

TEST_CASE("converging mounting: a raised surface never encloses its own seabed (the mirror reading swaps them)",
          "[stripe][eq4]") {
    // Seabed at 550 mm (rows 438 / 584) broken by a pipe in columns 500-799, its top at 475 mm
    // (372 / 651). The mirror reading makes 372 / 651 a seabed at 1108 mm under a wide surface at
    // 840 mm (438 / 584) seen on both sides of it: refused by the footprints. Another reading swaps
    // only the seabed peaks (seabed at 840 mm, the pipe 366 mm above it): higher than a pipe top
    // can be (max_pipe_height_mm 320). The true reading is the only one.
    const auto a = attribute_scene({{372, 500, 799}, {438, 0, 499, 800, 1279}, {584, 0, 499, 800, 1279}, {651, 500, 799}});
    REQUIRE(a.status == Attribution::Unique);
    CHECK(a.regions[0].seabed_peak_row == 438);
    CHECK(a.regions[0].pipe_peak_row == 372);
    CHECK(a.regions[1].seabed_peak_row == 584);
    CHECK(a.regions[1].pipe_peak_row == 651);
}

TEST_CASE("converging mounting: stripes that cross near the crossing fit three readings, none is used", "[stripe][eq4]") {
    // Laser 1's row is 860 - 231545 / z, laser 2's 163 + 231545 / z: the sheets cross at 664 mm.
    // Seabed behind the crossing at 720 mm (laser 2 at row 485, laser 1 at 538), a pipe in front
    // of it with its top at 640 mm (laser 1 at 498, laser 2 at 525): the rows interleave, laser 2,
    // 1, 2, 1. Split by rows, the same peaks read as a seabed at 640 mm (rows 498 / 525) under a
    // pipe 23 mm high (485 / 538), each on the other laser's sheet; and the pipe peaks alone,
    // swapped, as a pipe 28 mm high (691 mm) on the true seabed. No hint tells the last one from
    // the true one: nothing is used, with or without a hint.
    const std::vector<ScenePeak> scene{{485, 0, 499, 800, 1279}, {498, 500, 799}, {525, 500, 799}, {538, 0, 499, 800, 1279}};
    const auto a = attribute_scene(scene);
    CHECK(a.status == Attribution::Ambiguous);
    CHECK_FALSE(a.regions[0].found);
    CHECK_FALSE(a.regions[1].found);
    CHECK(attribute_scene(scene, hint_at(720)).status == Attribution::Ambiguous);
    CHECK(attribute_scene(scene, hint_at(640)).status == Attribution::Ambiguous);
}

TEST_CASE("converging mounting: stripes that cross in the image get two bands of rows each", "[stripe][eq4]") {
    // Seabed at 700 mm behind the crossing (laser 2 at row 494, laser 1 at 529), a free span's top
    // at 480 mm in front of it (laser 1 at 378, laser 2 at 645): in row order laser 1, 2, 1, 2.
    // Split by rows, the peaks read as a seabed at 633 mm, each seabed on the other laser's sheet.
    const std::vector<ScenePeak> scene{{378, 500, 799}, {494, 0, 499, 800, 1279}, {529, 0, 499, 800, 1279}, {645, 500, 799}};
    // Both readings give the pipe peaks to the same lasers: without a hint only the seabeds are
    // left open, in the reading split by rows.
    check_seabeds_open(attribute_scene(scene), 378, 645);
    // The hint at 700 mm (tolerance 62 mm; the other reading is 67 mm off) takes the crossing
    // reading: each laser's region is two bands, split halfway between neighbouring peaks.
    const auto crossing = attribute_scene(scene, hint_at(700));
    REQUIRE(crossing.status == Attribution::ResolvedByHint);
    const StripeRegion& l1 = crossing.regions[0];
    const StripeRegion& l2 = crossing.regions[1];
    REQUIRE(l1.band_count == 2);
    REQUIRE(l2.band_count == 2);
    CHECK(l1.seabed_peak_row == 529);
    CHECK(l1.pipe_peak_row == 378);
    CHECK(l2.seabed_peak_row == 494);
    CHECK(l2.pipe_peak_row == 645);
    CHECK(l1.bands[0].top == 338);
    CHECK(l1.bands[0].bottom == 436);
    CHECK(l2.bands[0].top == 437);
    CHECK(l2.bands[0].bottom == 511);
    CHECK(l1.bands[1].top == 512);
    CHECK(l1.bands[1].bottom == 587);
    CHECK(l2.bands[1].top == 588);
    CHECK(l2.bands[1].bottom == 685);
    CHECK(l1.rows.top == 338);
    CHECK(l1.rows.bottom == 587);
    // At 633 mm the hint takes the reading split by rows: one band each.
    const auto split = attribute_scene(scene, hint_at(633));
    REQUIRE(split.status == Attribution::ResolvedByHint);
    CHECK(split.regions[0].band_count == 1);
    CHECK(split.regions[1].band_count == 1);
    CHECK(split.regions[0].seabed_peak_row == 494);
    CHECK(split.regions[0].pipe_peak_row == 378);
    // Between the two (a hint nearer one by less than a tolerance): the seabeds stay open.
    CHECK(attribute_scene(scene, hint_at(667)).status == Attribution::SeabedAmbiguous);
}

TEST_CASE("converging mounting: a seabed at the sheets' crossing is both lasers' stripe, not attributed", "[stripe][eq4]") {
    // Seabed at 664 mm: both stripes on row 512; a pipe top at 580 mm: laser 1 at 461, laser 2 at
    // 562. Rows cannot split the seabed stripe. The reading with seabeds on 461 and 562 (about
    // 790 mm) and the true seabed as a raised surface must not win. Nor may the readings that give
    // one laser a seabed only on the pipe's columns (461 at 580 mm, or 562) and the other the
    // seabed around it: they leave the first laser's light on the outer columns unexplained.
    const std::vector<ScenePeak> scene{{461, 500, 799}, {512, 0, 499, 800, 1279, 4000}, {562, 500, 799}};
    for (const DepthHint hint : {DepthHint{}, hint_at(664), hint_at(790)}) {
        const auto a = attribute_scene(scene, hint);
        REQUIRE(a.status == Attribution::SeabedAmbiguous);
        CHECK(a.laser_of_peak[0] == 0);
        CHECK(a.laser_of_peak[1] == -1);  // both lasers': left to neither
        CHECK(a.laser_of_peak[2] == 1);
        CHECK(a.regions[0].pipe_peak_row == 461);
        CHECK(a.regions[1].pipe_peak_row == 562);
    }
}

TEST_CASE("converging mounting: a seabed at the sheets' crossing no other reading rivals leaves only the seabed open",
          "[stripe][eq4]") {
    // Seabed at 664 mm: both stripes on row 512; a free span's top at 500 mm: laser 1 at row 396,
    // laser 2 at 627. Seabeds on 396 and 512 (500 and 663 mm) step by more than max_seabed_step_mm,
    // so no other reading fits: the pipes are attributed, the seabed is both lasers' and neither's.
    const std::vector<ScenePeak> scene{{396, 500, 799}, {512, 0, 499, 800, 1279, 4000}, {627, 500, 799}};
    for (const DepthHint hint : {DepthHint{}, hint_at(664)}) {
        const auto a = attribute_scene(scene, hint);
        REQUIRE(a.status == Attribution::SeabedAmbiguous);
        CHECK(a.laser_of_peak[0] == 0);
        CHECK(a.laser_of_peak[1] == -1);
        CHECK(a.laser_of_peak[2] == 1);
        CHECK(a.unattributed_peaks == 0);
        for (int laser = 0; laser < 2; ++laser) {
            const StripeRegion& r = a.regions[static_cast<std::size_t>(laser)];
            INFO("laser " << laser + 1);
            REQUIRE(r.found);
            CHECK(r.seabed_peak_row == 512);
            REQUIRE(r.has_pipe_peak);
            CHECK(r.pipe_peak_row == (laser == 0 ? 396 : 627));
            // Each region holds its pipe's rows and the shared seabed's, never the other pipe's.
            CHECK(r.band_count == 1);
            CHECK(r.rows.top <= (laser == 0 ? 396 - 40 : 512 - 40));
            CHECK(r.rows.bottom >= (laser == 0 ? 512 + 40 : 627 + 40));
            CHECK((laser == 0 ? r.rows.bottom < 627 - 40 : r.rows.top > 396 + 40));
        }
    }
}

TEST_CASE("converging mounting: two pipe peaks either laser could light near the crossing are not shared out by rows",
          "[stripe][eq4]") {
    // Seabed at 740 mm behind the crossing (laser 2 at 476, laser 1 at 547), a pipe top at 650 mm
    // just in front of it (laser 1 at 504, laser 2 at 519). Each pipe peak is also the other
    // laser's at 679 mm; rows alone would give 504 to laser 2 and 519 to laser 1.
    const std::vector<ScenePeak> scene{{476, 0, 499, 800, 1279}, {504, 500, 799}, {519, 500, 799}, {547, 0, 499, 800, 1279}};
    CHECK(attribute_scene(scene).status == Attribution::Ambiguous);
    CHECK(attribute_scene(scene, hint_at(740)).status == Attribution::Ambiguous);
}

TEST_CASE("converging mounting: readings that differ only in the seabeds' lasers attribute the pipe and leave the seabeds open",
          "[stripe][eq4]") {
    // Seabed at 600 mm on the near side of the crossing (laser 1 at row 474, laser 2 at 549), a pipe
    // top at 520 mm (415 / 608). Traded, the seabed peaks read as a seabed at 744 mm under the same
    // pipe peaks on the same lasers (224 mm high): the pipe is certain, the seabeds are not. The
    // reading whose lasers' rows do not interleave is the one given.
    const std::vector<ScenePeak> scene{{415, 500, 799}, {474, 0, 499, 800, 1279}, {549, 0, 499, 800, 1279}, {608, 500, 799}};
    const auto a = attribute_scene(scene);
    check_seabeds_open(a, 415, 608);
    CHECK(a.regions[0].seabed_peak_row == 474);
    CHECK(a.regions[1].seabed_peak_row == 549);
    CHECK(a.laser_of_peak[0] == 0);
    CHECK(a.laser_of_peak[3] == 1);
    CHECK(a.other_readings >= 1);
    // The DVL at 600 mm (tolerance 56 mm, the other reading 144 mm off) decides the seabeds too.
    const auto hinted = attribute_scene(scene, hint_at(600));
    REQUIRE(hinted.status == Attribution::ResolvedByHint);
    CHECK(hinted.regions[0].seabed_peak_row == 474);
    // Limited to the near side of the crossing, the traded reading does not fit: unique.
    ExtractionSettings near_side = converging_settings();
    near_side.max_depth_mm = 660;
    CHECK(attribute_scene(scene, DepthHint{}, near_side).status == Attribution::Unique);
}

TEST_CASE("converging mounting: a support's top between the seabeds is not taken for a seabed with the hint's help",
          "[stripe][eq4]") {
    // A free span over a support block, seabed at 760 mm behind the crossing (laser 2 at row 468,
    // laser 1 at 555), the pipe's top at 480 mm (378 / 645) over columns 200-1079, the support's
    // top beside it (laser 1 at 487: 621 mm, laser 2 at 534: 624 mm, a slight roll) over columns
    // 100-199 and 1080-1199. The true reading interleaves the lasers' rows three times: it cannot
    // be split by rows, so the frame is not attributed. A separable reading takes laser 1's support
    // top for laser 2's seabed and leaves the true seabed unexplained; with a hint near both it won
    // (peaks 2 and 3 on the wrong lasers) while the true reading got no credit for the support.
    const std::vector<ScenePeak> scene{{378, 200, 1079, -1, -1, 143000}, {468, 0, 99, 1200, 1279, 39000},
                                       {487, 100, 199, 1080, 1199, 85000}, {534, 100, 199, 1080, 1199, 77000},
                                       {555, 0, 99, 1200, 1279, 37000},    {645, 200, 1079, -1, -1, 141000}};
    CHECK(attribute_scene(scene).status == Attribution::Ambiguous);
    for (const std::int32_t hint_mm : {740, 760, 780}) {
        INFO("hint " << hint_mm << " mm");
        CHECK(attribute_scene(scene, hint_at(hint_mm)).status == Attribution::Ambiguous);
    }
}
