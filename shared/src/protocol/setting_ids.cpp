#include "slv/protocol/setting_ids.hpp"

#include <array>
#include <cstring>

namespace slv::protocol {
namespace {

using stripe::ExtractionSettings;

// One entry per member: the accessors are generated from the member's name so that the name in
// the table and the member read and written cannot disagree.
#define SLV_SETTING(ID, MEMBER, MIN, MAX)                                                                 \
    SettingField {                                                                                        \
        SettingId::ID, #MEMBER, static_cast<std::uint8_t>(sizeof(ExtractionSettings::MEMBER)), MIN, MAX,  \
            [](const ExtractionSettings& s) -> std::uint32_t { return s.MEMBER; },                        \
            [](ExtractionSettings& s, std::uint32_t v) { s.MEMBER = static_cast<decltype(s.MEMBER)>(v); } \
    }

constexpr std::array<SettingField, kSettingCount> kFields = {{
    SLV_SETTING(ImageWidth, image_width, 16, 1280),
    SLV_SETTING(ImageHeight, image_height, 16, 1024),
    SLV_SETTING(RoiHalfWidth, roi_half_width, 1, 1023),
    SLV_SETTING(DiffHalfWidth, diff_half_width, 1, 32),
    SLV_SETTING(RegionHalfWidth, region_half_width, 2, 255),
    SLV_SETTING(MinPeakSeparation, min_peak_separation, 1, 255),
    SLV_SETTING(MinPeakExcess, min_peak_excess, 1, 326400),
    SLV_SETTING(MinDepthMm, min_depth_mm, 32, 8000),
    SLV_SETTING(MaxDepthMm, max_depth_mm, 32, 8000),
    SLV_SETTING(PairMinDepthMm, pair_min_depth_mm, 0, 7999),
    SLV_SETTING(MaxSeabedStepMm, max_seabed_step_mm, 1, 4000),
    SLV_SETTING(MaxPipeHeightMm, max_pipe_height_mm, 1, 4000),
    SLV_SETTING(AmbiguityRatioQ8, ambiguity_ratio_q8, 1, 256),
    SLV_SETTING(MinPipeBulgeQ8, min_pipe_bulge_q8, 1, 256),
    SLV_SETTING(HintToleranceMm, hint_tolerance_mm, 1, 1000),
    SLV_SETTING(HintTolerancePermille, hint_tolerance_permille, 0, 500),
    SLV_SETTING(HintMaxAgeFrames, hint_max_age_frames, 0, 255),
    SLV_SETTING(MinContrast, min_contrast, 1, 255),
    SLV_SETTING(OtsuRowStep, otsu_row_step, 1, 4),
    SLV_SETTING(LowThresholdQ8, low_threshold_q8, 0, 256),
    SLV_SETTING(MinBlobArea, min_blob_area, 1, 4096),
    SLV_SETTING(MaxStripeThickness, max_stripe_thickness, 2, 64),
    SLV_SETTING(CentreFringe, centre_fringe, 0, 8),
    SLV_SETTING(PieceJump, piece_jump, 1, 64),
    SLV_SETTING(MaxColumnGap, max_column_gap, 0, 64),
    SLV_SETTING(MinPipeColumns, min_pipe_columns, 2, 1280),
    SLV_SETTING(SeabedToleranceMm, seabed_tolerance_mm, 1, 255),
    SLV_SETTING(MinPipeHeightMm, min_pipe_height_mm, 1, 255),
}};

#undef SLV_SETTING

}  // namespace

std::span<const SettingField> setting_fields() { return kFields; }

const SettingField* find_setting(std::uint8_t id) {
    for (const SettingField& field : kFields) {
        if (static_cast<std::uint8_t>(field.id) == id) return &field;
    }
    return nullptr;
}

const SettingField* find_setting(const char* name) {
    if (name == nullptr) return nullptr;
    for (const SettingField& field : kFields) {
        if (std::strcmp(field.name, name) == 0) return &field;
    }
    return nullptr;
}

bool fits_width(const SettingField& field, std::uint32_t value) {
    return field.bytes >= 4 || value < (std::uint32_t{1} << (8U * field.bytes));
}

}  // namespace slv::protocol
