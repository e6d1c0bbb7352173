#include "slv/stripe/sheet_geometry.hpp"

namespace slv::stripe {

const char* describe(GeometryProblem problem) {
    switch (problem) {
        case GeometryProblem::None: return "sheet geometry is usable";
        case GeometryProblem::Missing: return "a laser has no sheet table: build both from the calibration";
        case GeometryProblem::Damaged: return "a sheet table is damaged: rebuild or upload it again";
        case GeometryProblem::WrongLaser: return "the sheet tables are swapped: laser 1's table must come first";
        case GeometryProblem::WrongImageSize: return "a sheet table was built for another image size than the settings'";
    }
    return "unknown sheet geometry problem";
}

GeometryProblem check_geometry(const SheetGeometry& geometry, const ExtractionSettings& settings) {
    for (int laser = 0; laser < 2; ++laser) {
        const triangulation::CompactSheetTable* table = geometry.lasers[laser];
        if (table == nullptr) return GeometryProblem::Missing;
        if (triangulation::check_table(*table) != triangulation::CompactTableProblem::None) return GeometryProblem::Damaged;
        if (table->laser != laser) return GeometryProblem::WrongLaser;
        if (table->image_width != settings.image_width || table->image_height != settings.image_height) {
            return GeometryProblem::WrongImageSize;
        }
    }
    return GeometryProblem::None;
}

std::int32_t depth_of_w(std::int64_t w_q36) {
    // 2^36 / 65535 < 2^21: any smaller w is a depth beyond the 16-bit range.
    if (w_q36 <= (std::int64_t{1} << 36) / 65535) return 65535;
    return static_cast<std::int32_t>(((std::int64_t{1} << 36) + w_q36 / 2) / w_q36);
}

std::int32_t sheet_depth_mm(const SheetGeometry& geometry, const ExtractionSettings& settings, int laser, std::int32_t u_q8,
                            std::int32_t v_q8) {
    triangulation::SheetCoordinates c{};
    if (triangulation::lookup_sheet(*geometry.lasers[laser], u_q8, v_q8, c) != triangulation::CompactLookupStatus::Ok) {
        return -1;
    }
    const std::int32_t z = depth_of_w(c.w_q36);
    return z >= settings.min_depth_mm && z <= settings.max_depth_mm ? z : -1;
}

}  // namespace slv::stripe
