#pragma once
// Where each laser's sheet is imaged, from the calibration: the two compact sheet tables
// (shared/triangulation) map a pixel to the sheet coordinates s = x/z, w = 1/z of the point that
// laser would light there. Their cells cover exactly the pixels where that sheet can appear at a
// depth within the extraction's range; everywhere else a centre cannot be that laser's.
#include <cstdint>

#include "slv/stripe/settings.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::stripe {

struct SheetGeometry {
    const triangulation::CompactSheetTable* lasers[2] = {nullptr, nullptr};  // [0] laser 1, [1] laser 2
};

// Why a geometry cannot be used with settings; describe() says what to do.
enum class GeometryProblem : std::uint8_t {
    None,
    Missing,         // a laser has no table
    Damaged,         // a table fails its own check (magic, version, shape, checksum)
    WrongLaser,      // the table of lasers[k] is laser (1 - k)'s
    WrongImageSize,  // the table was built for another image size than the settings'
};
[[nodiscard]] const char* describe(GeometryProblem problem);
[[nodiscard]] GeometryProblem check_geometry(const SheetGeometry& geometry, const ExtractionSettings& settings);

// Depth (camera z, whole mm, rounded) of the point laser `laser` lights at pixel (u_q8, v_q8), if
// that sheet is imaged there within [min_depth_mm, max_depth_mm]; -1 otherwise.
[[nodiscard]] std::int32_t sheet_depth_mm(const SheetGeometry& geometry, const ExtractionSettings& settings, int laser,
                                          std::int32_t u_q8, std::int32_t v_q8);

// z = 2^36 / w in whole mm (w Q-5.36 > 0), rounded; w below 2^36 / 65535 gives 65535.
[[nodiscard]] std::int32_t depth_of_w(std::int64_t w_q36);

}  // namespace slv::stripe
