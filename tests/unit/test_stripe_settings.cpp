// Every setting has a checked range; an out-of-range one is refused with the field and a reason.
#include <catch2/catch.hpp>

#include <cstring>
#include <functional>
#include <string>

#include "slv/stripe/extractor.hpp"

using namespace slv::stripe;

namespace {

void refused(const std::function<void(ExtractionSettings&)>& change, const char* field) {
    ExtractionSettings s;
    change(s);
    const SettingsCheck check = validate(s);
    INFO("expected refusal of " << field);
    REQUIRE_FALSE(check.ok);
    REQUIRE(std::string(check.field) == field);
    REQUIRE(std::strlen(check.reason) > 0);
}

}  // namespace

TEST_CASE("the defaults are valid", "[stripe][settings]") { REQUIRE(validate(ExtractionSettings{}).ok); }

TEST_CASE("out-of-range settings are refused with their field", "[stripe][settings]") {
    refused([](auto& s) { s.image_width = 1281; }, "image_width");
    refused([](auto& s) { s.image_width = 8; }, "image_width");
    refused([](auto& s) { s.image_height = 1025; }, "image_height");
    refused([](auto& s) { s.roi_half_width = 0; }, "roi_half_width");
    refused([](auto& s) { s.diff_half_width = 0; }, "diff_half_width");
    refused([](auto& s) { s.diff_half_width = 33; }, "diff_half_width");
    refused([](auto& s) { s.region_half_width = 1; }, "region_half_width");
    refused([](auto& s) { s.region_half_width = 256; }, "region_half_width");
    refused([](auto& s) { s.min_peak_separation = 0; }, "min_peak_separation");
    refused([](auto& s) { s.min_peak_excess = 0; }, "min_peak_excess");
    refused([](auto& s) { s.min_peak_excess = 326401; }, "min_peak_excess");
    refused([](auto& s) { s.max_pipe_offset = 0; }, "max_pipe_offset");
    refused([](auto& s) { s.min_contrast = 0; }, "min_contrast");
    refused([](auto& s) { s.low_threshold_q8 = 257; }, "low_threshold_q8");
    refused([](auto& s) { s.otsu_row_step = 0; }, "otsu_row_step");
    refused([](auto& s) { s.otsu_row_step = 5; }, "otsu_row_step");
    refused([](auto& s) { s.min_blob_area = 0; }, "min_blob_area");
    refused([](auto& s) { s.min_blob_area = 4097; }, "min_blob_area");
    refused([](auto& s) { s.max_stripe_thickness = 1; }, "max_stripe_thickness");
    refused([](auto& s) { s.max_stripe_thickness = 65; }, "max_stripe_thickness");
    refused([](auto& s) { s.centre_fringe = 9; }, "centre_fringe");
    refused([](auto& s) { s.piece_jump = 0; }, "piece_jump");
    refused([](auto& s) { s.max_column_gap = 65; }, "max_column_gap");
    refused([](auto& s) { s.min_pipe_offset = 0; }, "min_pipe_offset");
    refused([](auto& s) { s.min_pipe_columns = 1; }, "min_pipe_columns");
    refused([](auto& s) { s.min_pipe_columns = 1281; }, "min_pipe_columns");
    refused([](auto& s) { s.layout.lasers[0].nominal_row = 1024; }, "layout.nominal_row");
    refused([](auto& s) { s.layout.lasers[1].pipe_side = static_cast<PipeSide>(7); }, "layout.pipe_side");
    // Stripes closer than the largest pipe offset cannot be told apart.
    refused([](auto& s) { s.layout.lasers[0].nominal_row = 400; }, "max_pipe_offset");
}

TEST_CASE("an extractor keeps its settings when new ones are refused", "[stripe][settings]") {
    static StripeExtractor extractor;
    ExtractionSettings s;
    s.image_width = 320;
    s.image_height = 240;
    s.layout.lasers[0].nominal_row = 180;
    s.layout.lasers[1].nominal_row = 60;
    s.max_pipe_offset = 60;
    REQUIRE(extractor.configure(s).ok);
    ExtractionSettings bad = s;
    bad.image_width = 0;
    const SettingsCheck check = extractor.configure(bad);
    REQUIRE_FALSE(check.ok);
    REQUIRE(extractor.settings().image_width == 320);
}

TEST_CASE("an extractor without settings refuses to extract", "[stripe][settings]") {
    static StripeExtractor extractor;
    const std::uint8_t pixel = 0;
    const auto& r = extractor.extract(slv::image::ImageView{&pixel, 1, 1, 1});
    REQUIRE(r.status == FrameStatus::NotConfigured);
}
