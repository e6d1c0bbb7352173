// Eq. 4: from minima of T to each laser's region and its pipe segment's peak.
#include <catch2/catch.hpp>

#include <vector>

#include "slv/stripe/stripe_regions.hpp"

using namespace slv::stripe;

namespace {

ExtractionSettings parallel() {
    ExtractionSettings s;  // laser 1 nominal row 670, laser 2 350, both pipes above
    s.region_half_width = 40;
    s.max_pipe_offset = 160;
    return s;
}

ExtractionSettings converging() {
    ExtractionSettings s;
    s.layout.lasers[0] = LaserStripeLayout{PipeSide::Above, 340};
    s.layout.lasers[1] = LaserStripeLayout{PipeSide::Below, 680};
    return s;
}

std::array<StripeRegion, 2> regions(const std::vector<RowPeak>& peaks, const ExtractionSettings& s) {
    return find_stripe_regions(peaks.data(), static_cast<std::uint8_t>(peaks.size()), s);
}

}  // namespace

TEST_CASE("parallel mounting: the first and third peaks are the pipe (paper Fig. 4)", "[stripe][eq4]") {
    const auto r = regions({{272, 900}, {352, 2000}, {641, 800}, {670, 2500}}, parallel());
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
}

TEST_CASE("converging mounting: the first and fourth peaks are the pipe", "[stripe][eq4]") {
    const auto r = regions({{300, 900}, {340, 2000}, {680, 2500}, {720, 800}}, converging());
    REQUIRE(r[0].pipe_peak_row == 300);
    REQUIRE(r[0].seabed_peak_row == 340);
    REQUIRE(r[1].pipe_peak_row == 720);
    REQUIRE(r[1].seabed_peak_row == 680);
}

TEST_CASE("no pipe in view: one peak per stripe", "[stripe][eq4]") {
    const auto r = regions({{350, 2000}, {670, 2500}}, parallel());
    REQUIRE(r[0].found);
    REQUIRE(r[1].found);
    REQUIRE_FALSE(r[0].has_pipe_peak);
    REQUIRE_FALSE(r[1].has_pipe_peak);
    REQUIRE(r[0].seabed_peak_row == 670);
    REQUIRE(r[0].rows.top == 630);
    REQUIRE(r[0].rows.bottom == 710);
}

TEST_CASE("one stripe only is given to the laser whose nominal row is nearest", "[stripe][eq4]") {
    auto r = regions({{600, 700}, {650, 2000}}, parallel());
    REQUIRE(r[0].found);
    REQUIRE_FALSE(r[1].found);
    REQUIRE(r[0].pipe_peak_row == 600);
    r = regions({{330, 2000}}, parallel());
    REQUIRE(r[1].found);
    REQUIRE_FALSE(r[0].found);
}

TEST_CASE("a third, weaker group (clutter) is ignored", "[stripe][eq4]") {
    const auto r = regions({{100, 300}, {352, 2000}, {670, 2500}}, parallel());
    REQUIRE(r[1].seabed_peak_row == 352);
    REQUIRE_FALSE(r[1].has_pipe_peak);
    REQUIRE(r[0].seabed_peak_row == 670);
}

TEST_CASE("the regions of two stripes never overlap", "[stripe][eq4]") {
    ExtractionSettings s = parallel();
    s.region_half_width = 120;
    s.max_pipe_offset = 100;
    const auto r = regions({{400, 2000}, {560, 2000}}, s);
    REQUIRE(r[1].rows.bottom < r[0].rows.top);
    REQUIRE(r[1].rows.bottom == 480);
}

TEST_CASE("no peaks, no regions", "[stripe][eq4]") {
    const auto r = regions({}, parallel());
    REQUIRE_FALSE(r[0].found);
    REQUIRE_FALSE(r[1].found);
}

TEST_CASE("regions are clipped to the image", "[stripe][eq4]") {
    ExtractionSettings s = parallel();
    s.layout.lasers[0].nominal_row = 1000;
    s.layout.lasers[1].nominal_row = 20;
    const auto r = regions({{10, 2000}, {1015, 2000}}, s);
    REQUIRE(r[1].rows.top == 0);
    REQUIRE(r[0].rows.bottom == 1023);
}
