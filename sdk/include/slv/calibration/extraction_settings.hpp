#pragma once
// Extraction settings that follow from the calibration: where each laser's stripe lies, on which
// side of it a pipe appears, and how far a pipe can move it. Which row peaks lie on the pipe is
// derived here from how the lasers are mounted, never assumed.
#include <optional>

#include "slv/optics/sensor_geometry.hpp"
#include "slv/stripe/settings.hpp"

namespace slv::calibration {

struct SurveyGeometry {
    double working_distance_mm = 450.0;  // camera to seabed along the optical axis
    double max_pipe_height_mm = 100.0;   // tallest pipe (diameter, plus burial margin) to expect
};

// The image row where laser `laser` (0 = laser 1) meets a plane perpendicular to the optical axis
// at `depth_mm`, for its central ray, through the port. Empty if the ray misses the plane or its
// image is outside the frame.
[[nodiscard]] std::optional<double> stripe_row_at_depth(const optics::SensorGeometry& sensor, int laser,
                                                        double depth_mm);

// `base` with image size, layout, max_pipe_offset and region_half_width derived from the sensor
// and the survey. Empty if a laser's stripe is not in the image at the working distance.
[[nodiscard]] std::optional<stripe::ExtractionSettings> derive_extraction_settings(
    const optics::SensorGeometry& sensor, const SurveyGeometry& survey, stripe::ExtractionSettings base = {});

}  // namespace slv::calibration
