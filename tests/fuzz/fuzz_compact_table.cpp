// libFuzzer target: the device's compact triangulation table loaded from bytes (shared/, the code
// the firmware runs), then used for lookups across the image when it loads. Half the inputs (an
// odd last byte, which is then dropped) get their CRC resealed first, so that the fuzzer also
// reaches the header's range checks and the lookups behind the checksum
// (docs/triangulation.md: the CRC at bytes 24..27 covers bytes 0..23 and the nodes from byte 28).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "slv/checksum/crc32.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace {

constexpr std::size_t kChecksumOffset = 24;
constexpr std::size_t kNodesOffset = 28;

void reseal(std::vector<std::uint8_t>& bytes) {
    if (bytes.size() < kNodesOffset) {
        return;
    }
    slv::checksum::Crc32 crc;
    crc.update(std::span<const std::uint8_t>(bytes.data(), kChecksumOffset));
    crc.update(std::span<const std::uint8_t>(bytes.data() + kNodesOffset, bytes.size() - kNodesOffset));
    const std::uint32_t value = crc.value();
    for (std::size_t i = 0; i < 4; ++i) {
        bytes[kChecksumOffset + i] = static_cast<std::uint8_t>(value >> (8 * i));
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static slv::triangulation::CompactSheetTable table;  // large: not on the stack, as on the device
    if (size == 0) {
        (void)slv::triangulation::load_table(data, size, table);
        return 0;
    }
    std::vector<std::uint8_t> bytes(data, data + size - 1);
    if ((data[size - 1] & 1u) != 0) {
        reseal(bytes);
    }
    const auto problem = slv::triangulation::load_table(bytes.data(), bytes.size(), table);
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
