#pragma once
// A sheet geometry for tests without a sensor: two compact sheet tables of an ideal pinhole camera
// and planar laser sheets, built in integer arithmetic so the host and the Cortex-M7 get the same
// bytes. Laser k's stripe on a plane at depth z lies at row v = a_k + b_k / z (b_k < 0: a nearer
// surface moves both stripes to smaller v, as the parallel mounting of the paper), so
//   w = 1 / z = (v - a_k) / b_k,   s = x / z = (u - u0) / f.
// With the defaults, laser 1's seabed at 500 mm is at row 670 and laser 2's at 350 (the synthetic
// frames' stripes); a pipe 75 mm high moves them to rows 640 and 297.
#include <cstdint>

#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::test {

struct LinearSheet {
    std::int32_t a_row = 870;        // row at infinity
    std::int32_t b_px_mm = -100000;  // row offset times depth (px mm)
};

struct LinearSheetModel {
    std::uint16_t width = 1280;
    std::uint16_t height = 1024;
    std::int32_t f_px = 2500;
    std::int32_t u0 = 640;
    std::uint16_t min_depth_mm = 300;
    std::uint16_t max_depth_mm = 1200;
    LinearSheet lasers[2] = {{870, -100000}, {870, -260000}};
};

// The table of one laser: 32 x 16 px cells over the rows where the sheet is imaged in the range.
inline void build_linear_table(const LinearSheetModel& m, int laser, triangulation::CompactSheetTable& table) {
    table = triangulation::CompactSheetTable{};
    const LinearSheet& sheet = m.lasers[laser];
    table.laser = static_cast<std::uint8_t>(laser);
    table.step_u_log2 = 5;
    table.step_v_log2 = 4;
    table.image_width = m.width;
    table.image_height = m.height;
    table.nodes_u = static_cast<std::uint16_t>((m.width - 1 + 31) / 32 + 1);
    const int rows_all = (m.height - 1 + 15) / 16 + 1;
    // w of a node row, 0 outside the range (with one row of margin so cells at the range ends close).
    const auto w_at = [&](int v) -> std::int64_t {
        const std::int64_t w = ((std::int64_t{v} - sheet.a_row) * (std::int64_t{1} << 36)) / sheet.b_px_mm;
        const std::int64_t w_near = (std::int64_t{1} << 36) / (m.min_depth_mm - 20);
        const std::int64_t w_far = (std::int64_t{1} << 36) / (m.max_depth_mm + 100);
        return w >= w_far && w <= w_near ? w : 0;
    };
    int first = -1, last = -1;
    for (int j = 0; j < rows_all; ++j) {
        if (w_at(j * 16) > 0) {
            first = first < 0 ? j : first;
            last = j;
        }
    }
    table.first_row = static_cast<std::uint16_t>(first * 16);
    table.nodes_v = static_cast<std::uint16_t>(last - first + 1);
    for (int j = 0; j < table.nodes_v; ++j) {
        const int v = (first + j) * 16;
        const std::int64_t w = w_at(v);
        for (int i = 0; i < table.nodes_u; ++i) {
            triangulation::CompactNode& node = table.nodes[j * table.nodes_u + i];
            node.s_q30 = static_cast<std::int32_t>(((std::int64_t{i} * 32 - m.u0) * (std::int64_t{1} << 30)) / m.f_px);
            node.t_q30 = static_cast<std::int32_t>(((std::int64_t{v} - m.height / 2) * (std::int64_t{1} << 30)) / m.f_px);
            node.w_q36 = static_cast<std::int32_t>(w);
        }
    }
    table.checksum = triangulation::table_checksum(table);
}

// Both tables, and settings for the model's image size and depth range. Large (about 50 KB):
// make it static or put it on the heap.
struct LinearSheetGeometry {
    explicit LinearSheetGeometry(const LinearSheetModel& model = {}) : model_(model) {
        build_linear_table(model_, 0, tables_[0]);
        build_linear_table(model_, 1, tables_[1]);
    }
    [[nodiscard]] stripe::SheetGeometry geometry() const { return stripe::SheetGeometry{{&tables_[0], &tables_[1]}}; }
    // `base` with the model's image size and depth range.
    [[nodiscard]] stripe::ExtractionSettings settings(stripe::ExtractionSettings base = {}) const {
        base.image_width = model_.width;
        base.image_height = model_.height;
        base.min_depth_mm = model_.min_depth_mm;
        base.max_depth_mm = model_.max_depth_mm;
        return base;
    }
    [[nodiscard]] const LinearSheetModel& model() const { return model_; }
    [[nodiscard]] const triangulation::CompactSheetTable& table(int laser) const { return tables_[laser]; }

private:
    LinearSheetModel model_;
    triangulation::CompactSheetTable tables_[2];
};

}  // namespace slv::test
