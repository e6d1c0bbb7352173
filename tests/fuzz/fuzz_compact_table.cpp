// libFuzzer target: the device's compact triangulation table loaded from bytes (shared/, the code
// the firmware runs), then used for lookups across the image when it loads.
#include <cstddef>
#include <cstdint>

#include "slv/triangulation/compact_sheet_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static slv::triangulation::CompactSheetTable table;  // large: not on the stack, as on the device
    const auto problem = slv::triangulation::load_table(data, size, table);
    (void)slv::triangulation::describe(problem);
    if (problem != slv::triangulation::CompactTableProblem::None) {
        return 0;
    }
    // A table that loads must be safe to use anywhere in (and a little outside) the image it claims.
    const std::int32_t width_q8 = (std::int32_t{table.image_width} + 8) * 256;
    const std::int32_t height_q8 = (std::int32_t{table.image_height} + 8) * 256;
    for (std::int32_t v_q8 = -8 * 256; v_q8 < height_q8; v_q8 += 16 * 256 + 77) {
        for (std::int32_t u_q8 = -8 * 256; u_q8 < width_q8; u_q8 += 32 * 256 + 51) {
            slv::features::Point3Q16 point{};
            slv::triangulation::SheetCoordinates sheet{};
            (void)slv::triangulation::lookup_point(table, u_q8, v_q8, point);
            (void)slv::triangulation::lookup_sheet(table, u_q8, v_q8, sheet);
        }
    }
    return 0;
}
