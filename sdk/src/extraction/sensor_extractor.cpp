#include "slv/extraction/sensor_extractor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace slv::extraction {

SensorExtractor::SensorExtractor(const optics::SensorGeometry& sensor, const stripe::ExtractionSettings& base)
    : setup_(calibration::derive_extraction_setup(sensor, base)), extractor_(std::make_unique<stripe::StripeExtractor>()) {
    const stripe::SettingsCheck check = extractor_->configure(setup_->settings, setup_->geometry());
    if (!check.ok) {
        throw std::invalid_argument(std::string("stripe extraction: ") + check.field + ": " + check.reason);
    }
}

void SensorExtractor::set_altitude_hint(std::optional<double> camera_to_seabed_mm) {
    const bool usable = camera_to_seabed_mm && std::isfinite(*camera_to_seabed_mm) && *camera_to_seabed_mm >= 1.0 &&
                        *camera_to_seabed_mm <= 65535.0;
    extractor_->set_seabed_hint(usable ? static_cast<std::uint16_t>(std::lround(*camera_to_seabed_mm)) : 0);
}

const stripe::FrameResult& SensorExtractor::extract(const image::ImageView& frame) { return extractor_->extract(frame); }

}  // namespace slv::extraction
