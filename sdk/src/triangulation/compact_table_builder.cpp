#include "slv/triangulation/compact_table_builder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace slv::triangulation {
namespace {

std::int32_t to_fixed(double value, int fraction_bits) {
    const double scaled = std::round(std::ldexp(value, fraction_bits));
    if (!(std::abs(scaled) < 2147483647.0)) throw std::logic_error("compact table: value out of int32 range");
    return static_cast<std::int32_t>(scaled);
}

}  // namespace

CompactSheetTable build_compact_table(const ExactSheetModel& model, int laser, const CompactTableSettings& settings) {
    if (settings.step_u_log2 < 1 || settings.step_u_log2 > 6 || settings.step_v_log2 < 1 || settings.step_v_log2 > 6) {
        throw std::invalid_argument("compact table: step_u_log2 and step_v_log2 must be 1..6");
    }
    if (!(settings.min_depth_mm > kMinCompactTableDepthMm && settings.max_depth_mm > settings.min_depth_mm &&
          settings.max_depth_mm < kMaxCompactTableDepthMm)) {
        throw std::invalid_argument("compact table: need 32 < min_depth_mm < max_depth_mm < 8000");
    }
    const auto& camera = model.sensor().camera;
    const int step_u = 1 << settings.step_u_log2, step_v = 1 << settings.step_v_log2;
    const int nodes_u = (camera.width - 1 + step_u - 1) / step_u + 1;
    const int rows_all = (camera.height - 1 + step_v - 1) / step_v + 1;
    // Every node row of the image first, then only the band of rows with points (plus the rows
    // that close its cells).
    std::vector<CompactNode> all(static_cast<std::size_t>(nodes_u) * static_cast<std::size_t>(rows_all), CompactNode{0, 0, 0});
    int first = rows_all, last = -1;
    for (int j = 0; j < rows_all; ++j) {
        for (int i = 0; i < nodes_u; ++i) {
            const auto p = model.triangulate(laser, static_cast<double>(i * step_u), static_cast<double>(j * step_v));
            if (!p) continue;
            const double z = p->point.z();
            if (z < settings.min_depth_mm || z > settings.max_depth_mm) continue;
            CompactNode& node = all[static_cast<std::size_t>(j) * static_cast<std::size_t>(nodes_u) + static_cast<std::size_t>(i)];
            node.s_q30 = to_fixed(p->point.x() / z, 30);
            node.t_q30 = to_fixed(p->point.y() / z, 30);
            node.w_q36 = to_fixed(1.0 / z, 36);
            first = std::min(first, j);
            last = std::max(last, j);
        }
    }
    if (last < 0) {
        throw std::invalid_argument("compact table: laser " + std::to_string(laser + 1) + "'s sheet is not seen in the image between " +
                                    std::to_string(settings.min_depth_mm) + " and " + std::to_string(settings.max_depth_mm) +
                                    " mm: check the calibration's lasers[" + std::to_string(laser) + "]");
    }
    if (last == first) last = std::min(rows_all - 1, first + 1);
    const int nodes_v = last - first + 1;
    if (nodes_u * nodes_v > kMaxCompactNodes) {
        throw std::invalid_argument("compact table: " + std::to_string(nodes_u * nodes_v) + " nodes exceed the device's " +
                                    std::to_string(kMaxCompactNodes) + ": use a larger step or a narrower depth range");
    }
    CompactSheetTable table;
    table.laser = static_cast<std::uint8_t>(laser);
    table.step_u_log2 = static_cast<std::uint8_t>(settings.step_u_log2);
    table.step_v_log2 = static_cast<std::uint8_t>(settings.step_v_log2);
    table.nodes_u = static_cast<std::uint16_t>(nodes_u);
    table.nodes_v = static_cast<std::uint16_t>(nodes_v);
    table.first_row = static_cast<std::uint16_t>(first * step_v);
    table.image_width = static_cast<std::uint16_t>(camera.width);
    table.image_height = static_cast<std::uint16_t>(camera.height);
    for (int j = 0; j < nodes_v; ++j)
        for (int i = 0; i < nodes_u; ++i)
            table.nodes[j * nodes_u + i] = all[static_cast<std::size_t>(j + first) * static_cast<std::size_t>(nodes_u) + static_cast<std::size_t>(i)];
    // E.g. a sheet seen only in the image's last node row leaves a single row of nodes.
    const CompactTableProblem problem = check_header(table);
    if (problem != CompactTableProblem::None) {
        throw std::invalid_argument(std::string("compact table: laser ") + std::to_string(laser + 1) +
                                    "'s grid is refused: " + describe(problem) + ": use another step or depth range");
    }
    table.checksum = table_checksum(table);
    return table;
}

std::size_t serialised_size(const CompactSheetTable& table) {
    return kCompactTableHeaderBytes + static_cast<std::size_t>(table.nodes_u) * table.nodes_v * kCompactNodeBytes;
}

std::vector<std::uint8_t> serialise(const CompactSheetTable& table) {
    std::vector<std::uint8_t> out(serialised_size(table));
    if (store_table(table, out.data(), out.size()) != out.size()) {
        throw std::invalid_argument(std::string("compact table not stored: ") + describe(check_header(table)));
    }
    return out;
}

CompactSheetTable deserialise_compact_table(const std::vector<std::uint8_t>& bytes) {
    CompactSheetTable table;
    const auto problem = load_table(bytes.data(), bytes.size(), table);
    if (problem != CompactTableProblem::None) {
        throw std::runtime_error(std::string("compact table (") + std::to_string(bytes.size()) + " bytes): " + describe(problem));
    }
    return table;
}

}  // namespace slv::triangulation
