#pragma once
// The device's triangulation: a coarse grid per laser, built on the host from the exact model
// (sdk/triangulation/compact_table_builder.hpp), that gives eq. 5 its 3D inputs in fixed point.
//
// Each node holds not the point but three quantities that are nearly affine in the pixel
// coordinates (exactly so without a port, for a planar sheet), so that bilinear interpolation over
// a coarse grid stays accurate:
//   s = x / z   Q1.30  (int32, 1 LSB = 2^-30)
//   t = y / z   Q1.30
//   w = 1 / z   Q-5.36 (int32: 1 LSB = 2^-36 per mm; w < 2^-5, i.e. z > 32 mm); 0 marks a hole
// and the point is z = 1 / w, x = s z, y = t z, in mm Q15.16 (features::Point3Q16).
//
// Pixel coordinates are Q23.8 (as the extraction's centres). Grid nodes sit every 2^step_u_log2
// columns and 2^step_v_log2 rows from (0, first_row) (finer in v: depth changes along v); a
// lookup interpolates inside one cell of four valid nodes.
//
// Overflow: the bilinear sum is s * (Su - fu) * (Sv - fv) with |s| < 2^31 and Su, Sv =
// 2^(step + 8) <= 2^14, so |sum| < 2^31 * 2^28 = 2^59 fits int64. z = 2^52 / w needs w >= 2^52 / 2^31 = 2^21
// (z < 32768 mm) and features' |c| < 8192 mm is checked by the caller (kMaxAbsCoordinateQ16);
// x = s z: |s| * z < 2^31 * 2^31 = 2^62 fits int64.
#include <cstddef>
#include <cstdint>

#include "slv/features/pipe_pose.hpp"

namespace slv::triangulation {

inline constexpr std::uint32_t kCompactTableMagic = 0x544C5653u;  // "SVLT" little-endian
// 2: the header states the fixed-point formats and the CRC covers the header too (1: nodes only).
inline constexpr std::uint16_t kCompactTableVersion = 2;
inline constexpr int kMaxCompactNodes = 2665;  // per laser (41 x 65: 32 x 16 px cells over all 1024 rows)
inline constexpr std::uint8_t kCompactStFractionBits = 30;  // s, t: Q1.30
inline constexpr std::uint8_t kCompactWFractionBits = 36;   // w

struct CompactNode {
    std::int32_t s_q30;
    std::int32_t t_q30;
    std::int32_t w_q36;  // 0: hole
};

struct CompactSheetTable {
    std::uint32_t magic = kCompactTableMagic;
    std::uint16_t version = kCompactTableVersion;
    std::uint8_t laser = 0;          // 0: laser 1, 1: laser 2
    std::uint8_t step_u_log2 = 5;    // node spacing along u: 2^step_u_log2 px
    std::uint8_t step_v_log2 = 4;    // node spacing along v
    std::uint8_t st_fraction_bits = kCompactStFractionBits;  // stated, so that another format is refused
    std::uint8_t w_fraction_bits = kCompactWFractionBits;
    std::uint8_t reserved8 = 0;
    std::uint16_t nodes_u = 0;
    std::uint16_t nodes_v = 0;
    std::uint16_t first_row = 0;   // image row of the first node row
    std::uint16_t image_width = 0;
    std::uint16_t image_height = 0;
    std::uint16_t reserved = 0;
    std::uint32_t checksum = 0;                // CRC-32 (IEEE) of the stored header before it, then of the nodes in use
    CompactNode nodes[kMaxCompactNodes] = {};  // row major: nodes[j * nodes_u + i]
};

enum class CompactLookupStatus : std::uint8_t {
    Ok,
    OutsideTable,  // the pixel lies outside the tabulated rows or the image (or the table has no cells)
    Hole,          // a corner node of its cell has no point (sheet not seen there, or out of range)
    OutOfRange,    // the point is beyond what Point3Q16 holds for eq. 5 (|c| >= 8192 mm)
};

// Why a table is refused, in the order they are checked; describe() names the field.
enum class CompactTableProblem : std::uint8_t {
    None,
    HeaderTruncated,  // fewer bytes than the header
    BadMagic,
    BadVersion,     // another format version than kCompactTableVersion
    BadReserved,    // a reserved header field is not 0
    BadLaser,       // laser not 0 or 1
    BadFixedPoint,  // st_fraction_bits / w_fraction_bits not 30 / 36
    BadImageSize,   // image_width or image_height 0 or beyond image::kMaxWidth x kMaxHeight
    BadStep,        // step_u_log2 or step_v_log2 out of 1..6
    BadNodeCount,   // nodes_u or nodes_v below 2, or nodes_u * nodes_v > kMaxCompactNodes
    BadColumns,     // nodes_u is not the node columns 0, step, ... to the first at or past the last image column
    BadRows,        // first_row off the row step or past the image, or node rows a step or more past its last row
    BadSize,        // the stored bytes are not header + nodes_u * nodes_v nodes (truncated? padded?)
    BadChecksum,    // the header or the nodes were damaged in storage or in transit
};

// The stored form: a 28-byte little-endian header (magic u32, version u16, laser u8,
// step_u_log2 u8, step_v_log2 u8, st_fraction_bits u8, w_fraction_bits u8, reserved u8,
// nodes_u u16, nodes_v u16, first_row u16, image_width u16, image_height u16, reserved u16,
// checksum u32), then nodes_u * nodes_v nodes of (s_q30, t_q30, w_q36) as little-endian int32.
// The checksum is the CRC-32 of the header's first 24 bytes followed by the nodes' bytes.
inline constexpr unsigned kCompactTableHeaderBytes = 28;
inline constexpr unsigned kCompactNodeBytes = 12;

// Reads a stored table from any bytes (`size` of them at `bytes`) into `out`, checking the header's
// every field, the size and the checksum before a node is copied. On a refusal `out` is cleared
// (no cells: every lookup is OutsideTable, has_cells() is false), never left half loaded.
[[nodiscard]] CompactTableProblem load_table(const std::uint8_t* bytes, std::size_t size, CompactSheetTable& out);
// Writes the stored form into `bytes` (capacity `capacity`); returns the size, 0 if the header is
// refused or the table does not fit.
[[nodiscard]] std::size_t store_table(const CompactSheetTable& table, std::uint8_t* bytes, std::size_t capacity);

// Checks a table in memory before it is used: header and checksum, as load_table.
[[nodiscard]] CompactTableProblem check_table(const CompactSheetTable& table);
// The header's checks alone (no checksum).
[[nodiscard]] CompactTableProblem check_header(const CompactSheetTable& table);
// The checksum the table's header and nodes should carry; 0 if its header is refused.
[[nodiscard]] std::uint32_t table_checksum(const CompactSheetTable& table);
// Whether the table has any cell: false for a table never loaded (all zero) or cleared by a
// refused load_table. No checksum, so cheap enough for every frame.
[[nodiscard]] bool has_cells(const CompactSheetTable& table);
[[nodiscard]] const char* describe(CompactTableProblem problem);
[[nodiscard]] const char* describe(CompactLookupStatus status);

// The sheet coordinates of pixel (u_q8, v_q8) without the division to a point: s = x / z (Q1.30)
// and w = 1 / z, interpolated as lookup_point does. The extraction classifies stripe
// centres with these (a seabed is a straight line in (s, w) on each sheet); `out` is written only
// when the status is Ok (OutOfRange is never returned: every w > 0 of the table is kept).
struct SheetCoordinates {
    std::int32_t s_q30;
    std::int32_t w_q36;
};
[[nodiscard]] CompactLookupStatus lookup_sheet(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                               SheetCoordinates& out);

// The last cell a lookup_sheet with a cursor found. A stripe's consecutive columns mostly stay in
// one cell (2^step_u_log2 x 2^step_v_log2 px): there the range checks, the node addresses and the
// hole test are skipped (about a third of a lookup on the M7). The results are those of
// lookup_sheet without it, bit for bit. A cursor starts empty and belongs to one table: reset()
// it (or make a new one) when the table is loaded again.
struct SheetCursor {
    std::int32_t u_first = 1, u_last = 0;  // pixels (Q8, inclusive) in the cell, fu = u - u_first; empty at first
    std::int32_t v_first = 1, v_last = 0;
    std::int32_t u_origin = 0, v_origin = 0;  // the cell's top-left node, Q8
    const CompactNode* a = nullptr;  // its four nodes: a b / c d
    const CompactNode* b = nullptr;
    const CompactNode* c = nullptr;
    const CompactNode* d = nullptr;
    void reset() { *this = SheetCursor{}; }
};
[[nodiscard]] CompactLookupStatus lookup_sheet(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                               SheetCoordinates& out, SheetCursor& cursor);

// The camera-frame point of pixel (u_q8, v_q8); `out` is written only when the status is Ok.
[[nodiscard]] CompactLookupStatus lookup_point(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                               features::Point3Q16& out);

}  // namespace slv::triangulation
