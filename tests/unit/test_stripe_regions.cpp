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
    return attribute_peaks(peaks.data(), static_cast<std::uint8_t>(peaks.size()), s, g.geometry(), hint);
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
    CHECK(attribute_peaks(peaks.data(), 4, near_side, converging().geometry(), DepthHint{}).status == Attribution::Unique);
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
