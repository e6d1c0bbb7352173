#pragma once
// The extraction settings (stripe/settings.hpp) by number: every field of ExtractionSettings has a
// stable id on the wire, its name (as validate() names it), its width and its range. The ranges
// are each field's own; limits between fields (max_depth_mm > min_depth_mm, ...) are validate()'s,
// which the device runs on every set. Ids are never reused: a new field takes the next free id.
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/stripe/settings.hpp"

namespace slv::protocol {

enum class SettingId : std::uint8_t {
    ImageWidth = 1,
    ImageHeight = 2,
    RoiHalfWidth = 3,
    DiffHalfWidth = 4,
    RegionHalfWidth = 5,
    MinPeakSeparation = 6,
    MinPeakExcess = 7,
    MinDepthMm = 8,
    MaxDepthMm = 9,
    PairMinDepthMm = 10,
    MaxSeabedStepMm = 11,
    MaxPipeHeightMm = 12,
    AmbiguityRatioQ8 = 13,
    MinPipeBulgeQ8 = 14,
    HintToleranceMm = 15,
    HintTolerancePermille = 16,
    HintMaxAgeFrames = 17,
    MinContrast = 18,
    OtsuRowStep = 19,
    LowThresholdQ8 = 20,
    MinBlobArea = 21,
    MaxStripeThickness = 22,
    CentreFringe = 23,
    PieceJump = 24,
    MaxColumnGap = 25,
    MinPipeColumns = 26,
    SeabedToleranceMm = 27,
    MinPipeHeightMm = 28,
};

inline constexpr std::uint8_t kNoSetting = 0;  // "no field" in a reply
inline constexpr std::size_t kSettingCount = 28;

struct SettingField {
    SettingId id;
    const char* name;    // the member's name, as validate() reports it
    std::uint8_t bytes;  // width of the member: 1, 2 or 4 (uint8/16/32)
    std::uint32_t min;   // the field's own range (validate() may narrow it through other fields)
    std::uint32_t max;
    std::uint32_t (*get)(const stripe::ExtractionSettings& settings);
    void (*set)(stripe::ExtractionSettings& settings, std::uint32_t value);  // value must fit `bytes`
};

// Every field, in id order.
[[nodiscard]] std::span<const SettingField> setting_fields();
// The field of `id`, or nullptr for an id this version does not know.
[[nodiscard]] const SettingField* find_setting(std::uint8_t id);
// The field validate() names `name`, or nullptr.
[[nodiscard]] const SettingField* find_setting(const char* name);
// Whether `value` fits the field's width (a u8 field cannot hold 300).
[[nodiscard]] bool fits_width(const SettingField& field, std::uint32_t value);

}  // namespace slv::protocol
