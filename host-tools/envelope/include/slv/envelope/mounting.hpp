#pragma once
// The two laser mountings the envelope is measured for, their calibrations, and what follows from
// a calibration alone: the depths at which both stripes are in the image and the field's width.
#include <optional>
#include <string>
#include <vector>

#include "slv/calibration/calibration_file.hpp"

namespace slv::envelope {

enum class Mounting {
    Parallel,    // the paper's: both sheets tilted the same way (sdk/data/default-calibration.json)
    Converging,  // lasers at y = -70 / +70 mm tilted 8 deg towards the axis (sdk/data/converging-calibration.json)
};

[[nodiscard]] const char* describe(Mounting mounting);
// "parallel" or "converging"; empty otherwise.
[[nodiscard]] std::optional<Mounting> parse_mounting(const std::string& name);
[[nodiscard]] std::vector<Mounting> all_mountings();

// The shipped calibration of the mounting (the converging one is compiled in from
// sdk/data/converging-calibration.json, so nothing is read at run time).
[[nodiscard]] calibration::SensorCalibration mounting_calibration(Mounting mounting);
// The text of sdk/data/converging-calibration.json as built into this library.
[[nodiscard]] const char* converging_calibration_json();

struct DepthRange {
    double min_mm = 0.0;  // camera-frame depth (along the optical axis)
    double max_mm = 0.0;
};

// The depths at which the central rays of both lasers meet a plane square to the optical axis
// inside the image, at least `margin_rows` from its top and bottom (traced through the port with
// slv::calibration::stripe_row_at_depth), searched in 5 mm steps up to search_max_mm. Empty if there is none.
[[nodiscard]] std::optional<DepthRange> stripes_in_image_depths(const optics::SensorGeometry& sensor,
                                                                double margin_rows = 32.0,
                                                                double search_max_mm = 3000.0);

// Half the width of the field of view at depth z (the nearer of the left and right image borders
// on the row through the principal point), in millimetres across the optical axis.
[[nodiscard]] double field_half_width_mm(const optics::SensorGeometry& sensor, double depth_mm);

}  // namespace slv::envelope
