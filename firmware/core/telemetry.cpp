#include "telemetry.hpp"

namespace slv::firmware {

const char* describe(Stage stage) {
    switch (stage) {
        case Stage::Acquire: return "acquire";
        case Stage::Extract: return "extract";
        case Stage::Features: return "features";
        case Stage::Emit: return "emit";
    }
    return "unknown stage";
}

const char* describe(DropReason reason) {
    switch (reason) {
        case DropReason::CameraError: return "camera error";
        case DropReason::Missed: return "missed while the loop was busy";
        case DropReason::NotConfigured: return "not configured";
        case DropReason::FrameMismatch: return "frame size differs from the settings";
        case DropReason::SinkRefused: return "output refused the frame";
    }
    return "unknown drop reason";
}

std::uint32_t total_dropped(const TelemetryCounters& counters) {
    std::uint32_t sum = 0;
    for (const std::uint32_t n : counters.dropped) sum += n;
    return sum;
}

}  // namespace slv::firmware
