#pragma once
// The two laser mountings the envelope is measured for, their calibrations, and the width of the
// field of view (the depths at which both stripes are in the image: calibration::visible_depth_range).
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

// Half the width of the field of view at depth z (the nearer of the left and right image borders
// on the row through the principal point), in millimetres across the optical axis.
[[nodiscard]] double field_half_width_mm(const optics::SensorGeometry& sensor, double depth_mm);

}  // namespace slv::envelope
