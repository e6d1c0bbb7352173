// A pipe's stripe followed across the pipe and its bulge towards the camera on each sheet: the
// cue that tells a converging sensor's mirror readings apart (pipe_cross_section.hpp).
#include <catch2/catch.hpp>

#include <vector>

#include "round_pipe_frame.hpp"
#include "slv/stripe/pipe_cross_section.hpp"

using namespace slv::stripe;
using slv::test::converging_row_q8;
using slv::test::converging_test_geometry;
using slv::test::round_pipe_frame;

namespace {

// The row peaks of the round pipe frame (seabed 574 mm, top 487 mm): laser 1's top and seabed,
// laser 2's seabed and top.
std::vector<RowPeak> round_pipe_peaks() {
    std::vector<RowPeak> peaks;
    for (const auto& [laser, mm] : {std::pair{0, 487}, std::pair{0, 574}, std::pair{1, 574}, std::pair{1, 487}}) {
        peaks.push_back({static_cast<std::uint16_t>((converging_row_q8(laser, mm * 256) + 128) >> 8), 1000});
    }
    return peaks;  // rows 385, 457, 566, 638: sorted
}

}  // namespace

TEST_CASE("cross-section: a round pipe's stripe bulges towards the camera on its own sheet only", "[stripe][cross-section]") {
    const slv::test::FramePainter frame = round_pipe_frame();
    const std::vector<RowPeak> peaks = round_pipe_peaks();
    REQUIRE(peaks[0].row == 385);
    REQUIRE(peaks[3].row == 638);
    PeakFootprints footprints;
    find_peak_footprints(frame.view(), peaks.data(), 4, 16, footprints);
    const auto& g = converging_test_geometry();
    for (const std::uint8_t p : {std::uint8_t{0}, std::uint8_t{3}}) {
        const int own = p == 0 ? 0 : 1;
        INFO("laser " << own + 1 << "'s pipe peak");
        const StripeArc arc = follow_stripe_arc(frame.view(), peaks.data(), 4, p, footprints, 16);
        REQUIRE(arc.found);
        // The pipe spans columns 424-856 at the silhouette: the walk follows most of it.
        CHECK(arc.end[0].u < 470);
        CHECK(arc.end[1].u > 810);
        CHECK(arc.samples > 80);
        // On its own sheet: the top 487 mm, the ends near the axis' 532 mm, over a half-width of
        // nearly the 45 mm radius: about 0.8.
        const std::int32_t bulge = arc_bulge_q8(arc, *g.geometry().lasers[own]);
        CHECK(bulge >= 160);
        CHECK(bulge <= 256);
        // On the other sheet the same stripe is a trough: its nearest point is an end.
        CHECK(arc_bulge_q8(arc, *g.geometry().lasers[1 - own]) <= 8);
    }
}

TEST_CASE("cross-section: a flat stripe does not bulge, and no stripe cannot be judged", "[stripe][cross-section]") {
    slv::test::FramePainter frame(1280, 1024, 8);
    frame.stripe(300, 900, 400 * 256, 3, 180);
    const std::vector<RowPeak> peaks{{400, 1000}, {700, 1000}};
    PeakFootprints footprints;
    find_peak_footprints(frame.view(), peaks.data(), 2, 16, footprints);
    const StripeArc arc = follow_stripe_arc(frame.view(), peaks.data(), 2, 0, footprints, 16);
    REQUIRE(arc.found);
    CHECK(arc.end[0].u <= 303);
    CHECK(arc.end[1].u >= 897);
    const auto& g = converging_test_geometry();
    CHECK(arc_bulge_q8(arc, *g.geometry().lasers[0]) == 0);
    CHECK(arc_bulge_q8(arc, *g.geometry().lasers[1]) == 0);
    // Row 700 has no stripe: nothing to follow, and nothing to judge.
    const StripeArc none = follow_stripe_arc(frame.view(), peaks.data(), 2, 1, footprints, 16);
    CHECK_FALSE(none.found);
    CHECK(arc_bulge_q8(none, *g.geometry().lasers[0]) == -1);
    CHECK_FALSE(follow_stripe_arc(frame.view(), peaks.data(), 2, 0, PeakFootprints{}, 16).found);
}

TEST_CASE("cross-section: a dim flank is followed to a sixteenth of the way from the background, not a quarter",
          "[stripe][cross-section]") {
    // A stripe of peak 180 on columns 500-780 with dim ends (peak 40) on 300-499 and 781-980, over
    // a background of 8: a quarter of the way is 51 (the dim ends stop the walk), a sixteenth 24.
    slv::test::FramePainter frame(1280, 1024, 8);
    frame.stripe(500, 780, 400 * 256, 3, 180);
    frame.stripe(300, 499, 400 * 256, 3, 40);
    frame.stripe(781, 980, 400 * 256, 3, 40);
    const std::vector<RowPeak> peaks{{400, 1000}};
    PeakFootprints footprints;
    find_peak_footprints(frame.view(), peaks.data(), 1, 16, footprints);
    const StripeArc quarter = follow_stripe_arc(frame.view(), peaks.data(), 1, 0, footprints, 16);
    REQUIRE(quarter.found);
    CHECK(quarter.end[0].u >= 500);
    CHECK(quarter.end[1].u <= 780);
    const StripeArc sixteenth = follow_stripe_arc(frame.view(), peaks.data(), 1, 0, footprints, 16, 16);
    REQUIRE(sixteenth.found);
    CHECK(sixteenth.end[0].u <= 303);
    CHECK(sixteenth.end[1].u >= 977);
}
