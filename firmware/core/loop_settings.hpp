#pragma once
// The settings the frame loop runs with: the extraction's, eq. 7's, and the loop's own timing.
#include <cstdint>

#include "slv/features/feature_check.hpp"
#include "slv/stripe/settings.hpp"

namespace slv::firmware {

struct LoopSettings {
    // The camera's frame period: a stage (or the whole loop) taking longer is an overrun.
    std::uint32_t frame_period_us = 11'111;  // 90 frames/s; 100..1'000'000 us
    // No watchdog kick for this long is a stuck loop. At least two frame periods, at most 10 s.
    std::uint32_t watchdog_timeout_us = 250'000;
    stripe::ExtractionSettings extraction{};
    features::FeatureCheckSettings feature_check = features::kDefaultFeatureCheckSettings;
};

// Names the first refused field (the extraction's own validate() for its fields).
[[nodiscard]] stripe::SettingsCheck validate(const LoopSettings& settings);

}  // namespace slv::firmware
