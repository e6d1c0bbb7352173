#pragma once
// Builds the device's compact sheet tables (shared/triangulation/compact_sheet_table.hpp) from the
// exact model, and stores them as a small binary file for the firmware image.
#include <filesystem>

#include "slv/triangulation/compact_sheet_table.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

namespace slv::triangulation {

// The depths a compact table can hold (w = 1 / z in needs z > 32 mm; see compact_sheet_table.hpp).
inline constexpr double kMinCompactTableDepthMm = 32.0;
inline constexpr double kMaxCompactTableDepthMm = 8000.0;

struct CompactTableSettings {
    int step_u_log2 = 5;          // 32 px between node columns
    int step_v_log2 = 4;          // 16 px between node rows
    double min_depth_mm = 150.0;  // nodes outside the depth range are holes
    double max_depth_mm = 1200.0; // eq. 5 needs the pipe and the seabed near the working distance
};

// Throws std::invalid_argument when the sheet is not seen in the image within the depth range, or
// when its rows need more than kMaxCompactNodes nodes (choose a coarser step or a narrower range).
[[nodiscard]] CompactSheetTable build_compact_table(const ExactSheetModel& model, int laser,
                                                    const CompactTableSettings& settings = {});

// The bytes of a table as the device stores it: header then the nodes in use, little-endian.
[[nodiscard]] std::vector<std::uint8_t> serialise(const CompactSheetTable& table);
// Throws std::runtime_error saying what is wrong (short, bad magic/version/shape/checksum).
[[nodiscard]] CompactSheetTable deserialise_compact_table(const std::vector<std::uint8_t>& bytes);
// The size in bytes of the serialised table.
[[nodiscard]] std::size_t serialised_size(const CompactSheetTable& table);

}  // namespace slv::triangulation
