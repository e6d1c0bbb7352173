#include "loop_settings.hpp"

namespace slv::firmware {

stripe::SettingsCheck validate(const LoopSettings& s) {
    if (s.frame_period_us < 100 || s.frame_period_us > 1'000'000) {
        return {false, "frame_period_us", "must be 100..1000000 us"};
    }
    if (s.watchdog_timeout_us < 2 * s.frame_period_us || s.watchdog_timeout_us > 10'000'000) {
        return {false, "watchdog_timeout_us", "must be at least two frame periods and at most 10000000 us"};
    }
    const stripe::SettingsCheck extraction = stripe::validate(s.extraction);
    if (!extraction.ok) {
        return extraction;
    }
    if (s.feature_check.u_threshold_q8 < 1 || s.feature_check.u_threshold_q8 > features::kMaxUThresholdQ8) {
        return {false, "u_threshold_q8", "eq. 7's u_T must be 1..327680 (1/256 .. 1280 px)"};
    }
    if (s.feature_check.v_threshold_q8 < 1 || s.feature_check.v_threshold_q8 > features::kMaxVThresholdQ8) {
        return {false, "v_threshold_q8", "eq. 7's v_T must be 1..262144 (1/256 .. 1024 px)"};
    }
    return {};
}

}  // namespace slv::firmware
