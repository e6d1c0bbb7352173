// Every setting has a checked range; an out-of-range one is refused with the field and a reason.
#include <catch2/catch.hpp>

#include <cstring>
#include <functional>
#include <string>

#include "linear_sheet.hpp"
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
    refused([](auto& s) { s.min_depth_mm = 31; }, "min_depth_mm");
    refused([](auto& s) { s.max_depth_mm = 8001; }, "max_depth_mm");
    refused([](auto& s) { s.max_depth_mm = s.min_depth_mm; }, "max_depth_mm");
    refused([](auto& s) { s.max_seabed_step_mm = 0; }, "max_seabed_step_mm");
    refused([](auto& s) { s.max_pipe_height_mm = 4001; }, "max_pipe_height_mm");
    refused([](auto& s) { s.ambiguity_ratio_q8 = 0; }, "ambiguity_ratio_q8");
    refused([](auto& s) { s.min_pipe_bulge_q8 = 0; }, "min_pipe_bulge_q8");
    refused([](auto& s) { s.min_pipe_bulge_q8 = 257; }, "min_pipe_bulge_q8");
    refused([](auto& s) { s.ambiguity_ratio_q8 = 257; }, "ambiguity_ratio_q8");
    refused([](auto& s) { s.hint_tolerance_mm = 0; }, "hint_tolerance_mm");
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
    refused([](auto& s) { s.min_pipe_columns = 1; }, "min_pipe_columns");
    refused([](auto& s) { s.min_pipe_columns = 1281; }, "min_pipe_columns");
    refused([](auto& s) { s.seabed_tolerance_mm = 0; }, "seabed_tolerance_mm");
    refused([](auto& s) { s.min_pipe_height_mm = 0; }, "min_pipe_height_mm");
}

TEST_CASE("an extractor keeps its settings when new ones are refused", "[stripe][settings]") {
    static StripeExtractor extractor;
    static const slv::test::LinearSheetGeometry geometry;
    const ExtractionSettings s = geometry.settings();
    REQUIRE(extractor.configure(s, geometry.geometry()).ok);
    ExtractionSettings bad = s;
    bad.image_width = 0;
    const SettingsCheck check = extractor.configure(bad, geometry.geometry());
    REQUIRE_FALSE(check.ok);
    REQUIRE(extractor.settings().image_width == 1280);
}

TEST_CASE("an extractor refuses a sheet geometry that does not fit, naming the problem", "[stripe][settings]") {
    static StripeExtractor extractor;
    static const slv::test::LinearSheetGeometry geometry;
    const ExtractionSettings s = geometry.settings();
    SheetGeometry missing = geometry.geometry();
    missing.lasers[1] = nullptr;
    CHECK(std::string(extractor.configure(s, missing).field) == "geometry");
    CHECK(std::string(extractor.configure(s, missing).reason) == describe(GeometryProblem::Missing));
    SheetGeometry swapped{{geometry.geometry().lasers[1], geometry.geometry().lasers[0]}};
    CHECK(std::string(extractor.configure(s, swapped).reason) == describe(GeometryProblem::WrongLaser));
    static slv::triangulation::CompactSheetTable damaged;
    damaged = geometry.table(0);
    damaged.nodes[100].w_q36 += 1;  // no longer matches its checksum
    CHECK(std::string(extractor.configure(s, SheetGeometry{{&damaged, &geometry.table(1)}}).reason) ==
          describe(GeometryProblem::Damaged));
    ExtractionSettings other_size = s;
    other_size.image_width = 640;
    CHECK(std::string(extractor.configure(other_size, geometry.geometry()).reason) == describe(GeometryProblem::WrongImageSize));
    const std::uint8_t pixel = 0;
    CHECK(extractor.extract(slv::image::ImageView{&pixel, 1, 1, 1}).status == FrameStatus::NotConfigured);
}

TEST_CASE("an extractor without settings refuses to extract", "[stripe][settings]") {
    static StripeExtractor extractor;
    const std::uint8_t pixel = 0;
    const auto& r = extractor.extract(slv::image::ImageView{&pixel, 1, 1, 1});
    REQUIRE(r.status == FrameStatus::NotConfigured);
}
