#pragma once
// The sensor's stripe extraction (the code the firmware runs, shared/stripe) set up on the host from
// a calibration alone: one object for every tool, test and replay that extracts frames, so none of
// them derives settings or guesses a working distance of its own.
#include <memory>
#include <optional>

#include "slv/calibration/calibration_file.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/image/image_view.hpp"
#include "slv/stripe/extractor.hpp"

namespace slv::extraction {

class SensorExtractor {
public:
    // Throws std::invalid_argument saying what in the calibration makes extraction impossible.
    explicit SensorExtractor(const optics::SensorGeometry& sensor, const stripe::ExtractionSettings& base = {});
    explicit SensorExtractor(const calibration::SensorCalibration& calibration) : SensorExtractor(calibration.geometry) {}

    // The camera-to-seabed distance along the optical axis as the DVL measures it (its altitude and
    // the mounting): a hint that may resolve an ambiguous attribution, never required. Empty: none.
    void set_altitude_hint(std::optional<double> camera_to_seabed_mm);

    // Extracts one frame of the calibration's image size; the result stays valid until the next call.
    const stripe::FrameResult& extract(const image::ImageView& frame);

    [[nodiscard]] const stripe::ExtractionSettings& settings() const { return setup_->settings; }
    [[nodiscard]] const calibration::ExtractionSetup& setup() const { return *setup_; }
    [[nodiscard]] const stripe::FrameResult& result() const { return extractor_->result(); }

private:
    std::unique_ptr<calibration::ExtractionSetup> setup_;
    std::unique_ptr<stripe::StripeExtractor> extractor_;  // about 150 KiB: never on the stack
};

}  // namespace slv::extraction
