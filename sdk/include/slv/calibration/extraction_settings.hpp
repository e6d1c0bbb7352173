#pragma once
// Extraction settings and sheet geometry that follow from the calibration alone: the depth range
// over which both lasers' stripes are in the image, the largest depth step between the two
// stripes on one seabed, and the compact sheet tables that tell, for every pixel, whether and at
// what depth each laser's sheet can be seen there. No working distance is assumed anywhere.
#include <array>
#include <memory>
#include <optional>

#include "slv/optics/sensor_geometry.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::calibration {

// Depths (camera z, mm) between which the central rays of both lasers are imaged inside the frame,
// capped at kMaxExtractionDepthMm (the compact tables' stated accuracy ends there).
struct DepthRange {
    double min_mm = 0.0;
    double max_mm = 0.0;
};
inline constexpr double kMaxExtractionDepthMm = 1200.0;
inline constexpr double kMaxSeabedTiltDeg = 30.0;
// Two lasers whose stripes are never further apart than this are refused as one laser given twice.
inline constexpr double kMinStripeSeparationPx = 4.0;  // seabed slope plus roll or pitch the settings allow for

// The image row where laser `laser` (0 = laser 1) meets a plane perpendicular to the optical axis
// at `depth_mm`, for its central ray, through the port. Empty if the ray misses the plane or its
// image is outside the frame.
[[nodiscard]] std::optional<double> stripe_row_at_depth(const optics::SensorGeometry& sensor, int laser,
                                                        double depth_mm);

// Empty if there is no depth at which both stripes are in the image.
[[nodiscard]] std::optional<DepthRange> visible_depth_range(const optics::SensorGeometry& sensor);

// The depths the extraction considers for a stripe: from the nearest depth at which either laser's
// central ray is imaged to the far end of `visible`. Nearer than `visible`, one stripe may still be
// in the image; the tables must cover it there, or a lone stripe could only be explained as the
// other laser's and would be triangulated with the wrong sheet.
[[nodiscard]] DepthRange stripe_depth_range(const optics::SensorGeometry& sensor, const DepthRange& visible);

// What the extraction needs from a calibration: its settings and both sheet tables (about 50 KB:
// keep it on the heap). `geometry()` points into this object.
struct ExtractionSetup {
    stripe::ExtractionSettings settings;
    std::array<triangulation::CompactSheetTable, 2> tables;
    DepthRange depth_range;         // both stripes in the image (visible_depth_range)
    DepthRange stripe_range;        // the settings' min/max depth and the tables' (stripe_depth_range)
    [[nodiscard]] stripe::SheetGeometry geometry() const { return stripe::SheetGeometry{{&tables[0], &tables[1]}}; }
};

// `base` with image size, depth range (stripe_depth_range), seabed step and region size derived
// from the sensor, and the sheet tables over that depth range. Throws std::invalid_argument saying what in the
// calibration makes extraction impossible (a stripe never in the image, a sheet not seen).
[[nodiscard]] std::unique_ptr<ExtractionSetup> derive_extraction_setup(const optics::SensorGeometry& sensor,
                                                                       stripe::ExtractionSettings base = {});

}  // namespace slv::calibration
