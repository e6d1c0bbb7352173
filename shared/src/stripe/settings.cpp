#include "slv/stripe/settings.hpp"

#include "slv/image/image_view.hpp"

namespace slv::stripe {
namespace {

SettingsCheck refuse(const char* field, const char* reason) { return SettingsCheck{false, field, reason}; }

bool in_range(std::uint32_t value, std::uint32_t lo, std::uint32_t hi) { return value >= lo && value <= hi; }

}  // namespace

SettingsCheck validate(const ExtractionSettings& s) {
    if (!in_range(s.image_width, 16, image::kMaxWidth)) {
        return refuse("image_width", "must be 16..1280 px");
    }
    if (!in_range(s.image_height, 16, image::kMaxHeight)) {
        return refuse("image_height", "must be 16..1024 px");
    }
    if (!in_range(s.roi_half_width, 1, 1023)) {
        return refuse("roi_half_width", "h_l must be 1..1023 rows");
    }
    if (!in_range(s.diff_half_width, 1, 32)) {
        return refuse("diff_half_width", "n must be 1..32 rows");
    }
    if (2U * s.diff_half_width + 1U > s.image_height) {
        return refuse("diff_half_width", "the window 2n+1 must fit in the image height");
    }
    if (!in_range(s.region_half_width, 2, 255)) {
        return refuse("region_half_width", "h_t must be 2..255 rows");
    }
    if (!in_range(s.min_peak_separation, 1, 255)) {
        return refuse("min_peak_separation", "must be 1..255 rows");
    }
    if (!in_range(s.min_peak_excess, 1, 326400)) {
        return refuse("min_peak_excess", "must be 1..326400 (1280 x 255) DN");
    }
    if (!in_range(s.min_depth_mm, 32, 8000)) {
        return refuse("min_depth_mm", "must be 32..8000 mm");
    }
    if (!in_range(s.max_depth_mm, 32, 8000) || s.max_depth_mm <= s.min_depth_mm) {
        return refuse("max_depth_mm", "must be 32..8000 mm and larger than min_depth_mm");
    }
    if (s.pair_min_depth_mm >= s.max_depth_mm) {
        return refuse("pair_min_depth_mm", "must be below max_depth_mm");
    }
    if (!in_range(s.max_seabed_step_mm, 1, 4000)) {
        return refuse("max_seabed_step_mm", "must be 1..4000 mm");
    }
    if (!in_range(s.min_pipe_bulge_q8, 1, 256)) {
        return refuse("min_pipe_bulge_q8", "must be 1..256 (Q8: up to 1)");
    }
    if (!in_range(s.max_pipe_height_mm, 1, 4000)) {
        return refuse("max_pipe_height_mm", "must be 1..4000 mm");
    }
    if (!in_range(s.ambiguity_ratio_q8, 1, 256)) {
        return refuse("ambiguity_ratio_q8", "must be 1..256 (Q0.8 fraction)");
    }
    if (!in_range(s.hint_tolerance_mm, 1, 1000)) {
        return refuse("hint_tolerance_mm", "must be 1..1000 mm");
    }
    if (!in_range(s.hint_tolerance_permille, 0, 500)) {
        return refuse("hint_tolerance_permille", "must be 0..500 (per mille of the hinted depth)");
    }
    if (!in_range(s.min_contrast, 1, 255)) {
        return refuse("min_contrast", "must be 1..255 DN");
    }
    if (!in_range(s.otsu_row_step, 1, 4)) {
        return refuse("otsu_row_step", "must be 1..4 rows");
    }
    if (s.low_threshold_q8 > 256) {
        return refuse("low_threshold_q8", "must be 0..256 (Q0.8 fraction of the way to Otsu's threshold)");
    }
    if (!in_range(s.min_blob_area, 1, 4096)) {
        return refuse("min_blob_area", "must be 1..4096 px");
    }
    if (!in_range(s.max_stripe_thickness, 2, 64)) {
        return refuse("max_stripe_thickness", "must be 2..64 px");
    }
    if (s.centre_fringe > 8) {
        return refuse("centre_fringe", "must be 0..8 px");
    }
    if (!in_range(s.piece_jump, 1, 64)) {
        return refuse("piece_jump", "must be 1..64 px");
    }
    if (s.max_column_gap > 64) {
        return refuse("max_column_gap", "must be 0..64 columns");
    }
    if (!in_range(s.min_pipe_columns, 2, s.image_width)) {
        return refuse("min_pipe_columns", "must be 2..image_width columns");
    }
    if (s.seabed_tolerance_mm < 1) {
        return refuse("seabed_tolerance_mm", "must be 1..255 mm");
    }
    if (s.min_pipe_height_mm < 1) {
        return refuse("min_pipe_height_mm", "must be 1..255 mm");
    }
    return SettingsCheck{};
}

}  // namespace slv::stripe
