#include "slv/triangulation/compact_sheet_table.hpp"

#include <span>

#include "slv/checksum/crc32.hpp"
#include "slv/image/image_view.hpp"

namespace slv::triangulation {
namespace {

// Bytes 0..23 of the stored header: everything but the checksum, which covers them.
constexpr unsigned kCheckedHeaderBytes = kCompactTableHeaderBytes - 4;

// Rounded division of a signed 64-bit value by 2^shift (ties away from zero).
std::int64_t shift_round(std::int64_t value, int shift) {
    const std::int64_t half = std::int64_t{1} << (shift - 1);
    return value >= 0 ? (value + half) >> shift : -((-value + half) >> shift);
}

std::uint32_t get16(const std::uint8_t* b) { return std::uint32_t{b[0]} | (std::uint32_t{b[1]} << 8); }
std::uint32_t get32(const std::uint8_t* b) { return get16(b) | (get16(b + 2) << 16); }
void put16(std::uint8_t* b, std::uint32_t v) {
    b[0] = static_cast<std::uint8_t>(v);
    b[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* b, std::uint32_t v) {
    put16(b, v & 0xFFFFu);
    put16(b + 2, v >> 16);
}

// 32 bits: at most 65535 * 65535 < 2^32, so the product of any two stored counts is exact.
std::uint32_t node_count(const CompactSheetTable& table) { return std::uint32_t{table.nodes_u} * std::uint32_t{table.nodes_v}; }

// 64 bits: header plus up to 2^32 nodes of 12 bytes.
std::uint64_t stored_size(const CompactSheetTable& table) {
    return kCompactTableHeaderBytes + std::uint64_t{node_count(table)} * kCompactNodeBytes;
}

void write_header(const CompactSheetTable& table, std::uint8_t* bytes) {
    put32(bytes, table.magic);
    put16(bytes + 4, table.version);
    bytes[6] = table.laser;
    bytes[7] = table.step_u_log2;
    bytes[8] = table.step_v_log2;
    bytes[9] = table.st_fraction_bits;
    bytes[10] = table.w_fraction_bits;
    bytes[11] = table.reserved8;
    put16(bytes + 12, table.nodes_u);
    put16(bytes + 14, table.nodes_v);
    put16(bytes + 16, table.first_row);
    put16(bytes + 18, table.image_width);
    put16(bytes + 20, table.image_height);
    put16(bytes + 22, table.reserved);
    put32(bytes + 24, table.checksum);
}

void read_header(const std::uint8_t* bytes, CompactSheetTable& table) {
    table.magic = get32(bytes);
    table.version = static_cast<std::uint16_t>(get16(bytes + 4));
    table.laser = bytes[6];
    table.step_u_log2 = bytes[7];
    table.step_v_log2 = bytes[8];
    table.st_fraction_bits = bytes[9];
    table.w_fraction_bits = bytes[10];
    table.reserved8 = bytes[11];
    table.nodes_u = static_cast<std::uint16_t>(get16(bytes + 12));
    table.nodes_v = static_cast<std::uint16_t>(get16(bytes + 14));
    table.first_row = static_cast<std::uint16_t>(get16(bytes + 16));
    table.image_width = static_cast<std::uint16_t>(get16(bytes + 18));
    table.image_height = static_cast<std::uint16_t>(get16(bytes + 20));
    table.reserved = static_cast<std::uint16_t>(get16(bytes + 22));
    table.checksum = get32(bytes + 24);
}

// A refused table: no cells, no magic, so neither a lookup nor check_table can take it for one.
void clear_header(CompactSheetTable& table) {
    table.magic = 0;
    table.version = 0;
    table.laser = 0;
    table.step_u_log2 = 0;
    table.step_v_log2 = 0;
    table.st_fraction_bits = 0;
    table.w_fraction_bits = 0;
    table.reserved8 = 0;
    table.nodes_u = 0;
    table.nodes_v = 0;
    table.first_row = 0;
    table.image_width = 0;
    table.image_height = 0;
    table.reserved = 0;
    table.checksum = 0;
}

void write_node(const CompactNode& node, std::uint8_t* bytes) {
    put32(bytes, static_cast<std::uint32_t>(node.s_q30));
    put32(bytes + 4, static_cast<std::uint32_t>(node.t_q30));
    put32(bytes + 8, static_cast<std::uint32_t>(node.w_q36));
}

CompactTableProblem refuse(CompactTableProblem problem, CompactSheetTable& out) {
    clear_header(out);
    return problem;
}

}  // namespace

CompactTableProblem check_header(const CompactSheetTable& table) {
    if (table.magic != kCompactTableMagic) return CompactTableProblem::BadMagic;
    if (table.version != kCompactTableVersion) return CompactTableProblem::BadVersion;
    if (table.reserved8 != 0 || table.reserved != 0) return CompactTableProblem::BadReserved;
    if (table.laser > 1) return CompactTableProblem::BadLaser;
    if (table.st_fraction_bits != kCompactStFractionBits || table.w_fraction_bits != kCompactWFractionBits) {
        return CompactTableProblem::BadFixedPoint;
    }
    if (table.image_width == 0 || table.image_width > image::kMaxWidth || table.image_height == 0 ||
        table.image_height > image::kMaxHeight) {
        return CompactTableProblem::BadImageSize;
    }
    if (table.step_u_log2 < 1 || table.step_u_log2 > 6 || table.step_v_log2 < 1 || table.step_v_log2 > 6) {
        return CompactTableProblem::BadStep;
    }
    if (table.nodes_u < 2 || table.nodes_v < 2 || node_count(table) > kMaxCompactNodes) return CompactTableProblem::BadNodeCount;
    // From here every value is small (image <= 1280 x 1024, steps <= 64, nodes <= 2665): no overflow.
    const std::uint32_t step_u = 1u << table.step_u_log2, step_v = 1u << table.step_v_log2;
    if (table.nodes_u != (std::uint32_t{table.image_width} - 1u + step_u - 1u) / step_u + 1u) return CompactTableProblem::BadColumns;
    const std::uint32_t last_row = std::uint32_t{table.first_row} + (std::uint32_t{table.nodes_v} - 1u) * step_v;
    if (table.first_row % step_v != 0 || table.first_row >= table.image_height ||
        last_row >= std::uint32_t{table.image_height} - 1u + step_v) {
        return CompactTableProblem::BadRows;
    }
    return CompactTableProblem::None;
}

CompactTableProblem load_table(const std::uint8_t* bytes, std::size_t size, CompactSheetTable& out) {
    if (bytes == nullptr || size < kCompactTableHeaderBytes) return refuse(CompactTableProblem::HeaderTruncated, out);
    read_header(bytes, out);
    const CompactTableProblem header = check_header(out);
    if (header != CompactTableProblem::None) return refuse(header, out);
    if (std::uint64_t{size} != stored_size(out)) return refuse(CompactTableProblem::BadSize, out);
    // The checksum is checked on the stored bytes, before a node is copied.
    checksum::Crc32 crc;
    crc.update(std::span(bytes, kCheckedHeaderBytes));
    crc.update(std::span(bytes + kCompactTableHeaderBytes, size - kCompactTableHeaderBytes));
    if (crc.value() != out.checksum) return refuse(CompactTableProblem::BadChecksum, out);
    const std::uint32_t count = node_count(out);
    for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint8_t* node = bytes + kCompactTableHeaderBytes + k * kCompactNodeBytes;
        out.nodes[k].s_q30 = static_cast<std::int32_t>(get32(node));
        out.nodes[k].t_q30 = static_cast<std::int32_t>(get32(node + 4));
        out.nodes[k].w_q36 = static_cast<std::int32_t>(get32(node + 8));
    }
    return CompactTableProblem::None;
}

std::size_t store_table(const CompactSheetTable& table, std::uint8_t* bytes, std::size_t capacity) {
    if (check_header(table) != CompactTableProblem::None) return 0;
    const std::uint64_t size = stored_size(table);
    if (bytes == nullptr || size > capacity) return 0;
    write_header(table, bytes);
    const std::uint32_t count = node_count(table);
    for (std::uint32_t k = 0; k < count; ++k) write_node(table.nodes[k], bytes + kCompactTableHeaderBytes + k * kCompactNodeBytes);
    return static_cast<std::size_t>(size);
}

std::uint32_t table_checksum(const CompactSheetTable& table) {
    if (check_header(table) != CompactTableProblem::None) return 0;
    std::uint8_t header[kCompactTableHeaderBytes];
    write_header(table, header);
    checksum::Crc32 crc;
    crc.update(std::span(header, kCheckedHeaderBytes));
    const std::uint32_t count = node_count(table);
    for (std::uint32_t k = 0; k < count; ++k) {
        std::uint8_t node[kCompactNodeBytes];
        write_node(table.nodes[k], node);
        crc.update(node);
    }
    return crc.value();
}

CompactTableProblem check_table(const CompactSheetTable& table) {
    const CompactTableProblem header = check_header(table);
    if (header != CompactTableProblem::None) return header;
    if (table_checksum(table) != table.checksum) return CompactTableProblem::BadChecksum;
    return CompactTableProblem::None;
}

bool has_cells(const CompactSheetTable& table) { return table.nodes_u >= 2 && table.nodes_v >= 2; }

const char* describe(CompactTableProblem problem) {
    switch (problem) {
        case CompactTableProblem::None: return "table is valid";
        case CompactTableProblem::HeaderTruncated:
            return "compact sheet table shorter than its 28-byte header (truncated?): store or upload it again";
        case CompactTableProblem::BadMagic: return "not a compact sheet table (magic is not \"SVLT\")";
        case CompactTableProblem::BadVersion:
            return "compact sheet table of another format version (this build reads version 2): rebuild it from the calibration";
        case CompactTableProblem::BadReserved: return "compact sheet table with a reserved header field not 0: damaged or another format";
        case CompactTableProblem::BadLaser: return "compact sheet table's laser is not 0 (laser 1) or 1 (laser 2)";
        case CompactTableProblem::BadFixedPoint:
            return "compact sheet table's st_fraction_bits / w_fraction_bits are not 30 / 36 (s, t Q1.30, w Q-5.36)";
        case CompactTableProblem::BadImageSize: return "compact sheet table's image_width or image_height is 0 or beyond 1280 x 1024";
        case CompactTableProblem::BadStep: return "compact sheet table's step_u_log2 or step_v_log2 is outside 1..6";
        case CompactTableProblem::BadNodeCount:
            return "compact sheet table's nodes_u or nodes_v is below 2, or nodes_u x nodes_v exceeds the device's 2665";
        case CompactTableProblem::BadColumns: return "compact sheet table's nodes_u does not span image_width at its column step";
        case CompactTableProblem::BadRows:
            return "compact sheet table's first_row is not on its row step or not in the image, or its node rows run past the image";
        case CompactTableProblem::BadSize:
            return "compact sheet table of the wrong size: not its header plus nodes_u x nodes_v nodes of 12 bytes (truncated?)";
        case CompactTableProblem::BadChecksum:
            return "compact sheet table damaged: its checksum (CRC-32 of header and nodes) does not match";
    }
    return "unknown table problem";
}

const char* describe(CompactLookupStatus status) {
    switch (status) {
        case CompactLookupStatus::Ok: return "ok";
        case CompactLookupStatus::OutsideTable: return "pixel outside the table";
        case CompactLookupStatus::Hole: return "no point there (hole in the table)";
        case CompactLookupStatus::OutOfRange: return "point beyond 8192 mm";
    }
    return "unknown lookup status";
}

namespace {

// The cell of pixel (u_q8, v_q8) and the bilinear weights of its four nodes.
struct CellWeights {
    const CompactNode* a;
    const CompactNode* b;
    const CompactNode* c;
    const CompactNode* d;
    // Bilinear weights (size_u - fu) (size_v - fv) etc. <= 2^(su + sv) <= 2^28: int32, so that each
    // product with a node's int32 is one 32 x 32 -> 64 multiply-accumulate (SMLAL on the M7; the
    // int64 x int64 products cost about 250 instructions a lookup there).
    std::int32_t wa, wb, wc, wd;
    int shift;
};

// Inlined into both lookups: called once a column with a centre, a call and the weights in memory
// cost the M7 about a third of a lookup.
[[gnu::always_inline]] inline CompactLookupStatus find_cell(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                                        CellWeights& cell) {
    // A table never loaded, or refused and cleared (clear_header), has image_width and image_height
    // 0: every pixel is outside it below, so no per-lookup has_cells() test is needed (it cost about
    // 10,000 M7 instructions a frame). A table with fewer than 2 node rows or columns never passes
    // load_table or check_table, and the extractor tests has_cells() once a frame.
    const int su = table.step_u_log2 + 8, sv = table.step_v_log2 + 8;  // cell size, Q8 log2
    const std::int32_t v_rel = v_q8 - (std::int32_t{table.first_row} << 8);
    if (u_q8 < 0 || v_rel < 0 || u_q8 > (std::int32_t{table.image_width} - 1) * 256 ||
        v_q8 > (std::int32_t{table.image_height} - 1) * 256) {
        return CompactLookupStatus::OutsideTable;
    }
    std::int32_t i = u_q8 >> su, j = v_rel >> sv;
    // The last node column and row close the cells before them.
    if (i >= table.nodes_u - 1) {
        if (i > table.nodes_u - 1 || (u_q8 & ((1 << su) - 1)) != 0) return CompactLookupStatus::OutsideTable;
        i = table.nodes_u - 2;
    }
    if (j >= table.nodes_v - 1) {
        if (j > table.nodes_v - 1 || (v_rel & ((1 << sv) - 1)) != 0) return CompactLookupStatus::OutsideTable;
        j = table.nodes_v - 2;
    }
    const std::int32_t size_u = std::int32_t{1} << su, size_v = std::int32_t{1} << sv;
    const std::int32_t fu = u_q8 - (i << su), fv = v_rel - (j << sv);  // 0..size
    cell.a = &table.nodes[j * table.nodes_u + i];
    cell.b = &table.nodes[j * table.nodes_u + i + 1];
    cell.c = &table.nodes[(j + 1) * table.nodes_u + i];
    cell.d = &table.nodes[(j + 1) * table.nodes_u + i + 1];
    if (cell.a->w_q36 <= 0 || cell.b->w_q36 <= 0 || cell.c->w_q36 <= 0 || cell.d->w_q36 <= 0) return CompactLookupStatus::Hole;
    cell.wa = (size_u - fu) * (size_v - fv);
    cell.wb = fu * (size_v - fv);
    cell.wc = (size_u - fu) * fv;
    cell.wd = fu * fv;
    cell.shift = su + sv;
    return CompactLookupStatus::Ok;
}

[[gnu::always_inline]] inline std::int64_t interpolate(const CellWeights& k, std::int32_t CompactNode::*field) {
    // Each |product| < 2^31 * 2^28; the weights add up to 2^shift, so |sum| < 2^59.
    return shift_round(std::int64_t{k.wa} * (k.a->*field) + std::int64_t{k.wb} * (k.b->*field) +
                           std::int64_t{k.wc} * (k.c->*field) + std::int64_t{k.wd} * (k.d->*field),
                       k.shift);
}

}  // namespace

CompactLookupStatus lookup_sheet(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8, SheetCoordinates& out) {
    CellWeights cell;  // written by find_cell when it returns Ok (no zeroing: it called memset per lookup)
    const CompactLookupStatus status = find_cell(table, u_q8, v_q8, cell);
    if (status != CompactLookupStatus::Ok) return status;
    // Interpolated values stay within the range of the four nodes: int32.
    out.s_q30 = static_cast<std::int32_t>(interpolate(cell, &CompactNode::s_q30));
    out.w_q36 = static_cast<std::int32_t>(interpolate(cell, &CompactNode::w_q36));
    return CompactLookupStatus::Ok;
}

CompactLookupStatus lookup_sheet(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8, SheetCoordinates& out,
                                 SheetCursor& cursor) {
    const int su = table.step_u_log2 + 8, sv = table.step_v_log2 + 8;
    if (u_q8 < cursor.u_first || u_q8 > cursor.u_last || v_q8 < cursor.v_first || v_q8 > cursor.v_last) {
        CellWeights cell;
        const CompactLookupStatus status = find_cell(table, u_q8, v_q8, cell);
        if (status != CompactLookupStatus::Ok) return status;
        // The pixels find_cell puts in this cell at the same offsets: from its top-left node up to
        // (not including) the next node column and row, within the image. The closing node column
        // and row (offset = cell size) are left to find_cell.
        const std::int32_t i = static_cast<std::int32_t>(cell.a - table.nodes) % table.nodes_u;
        const std::int32_t j = static_cast<std::int32_t>(cell.a - table.nodes) / table.nodes_u;
        cursor.u_origin = i << su;
        cursor.v_origin = (std::int32_t{table.first_row} << 8) + (j << sv);
        cursor.u_first = cursor.u_origin;
        cursor.v_first = cursor.v_origin;
        const std::int32_t u_end = cursor.u_origin + (1 << su) - 1, u_max = (std::int32_t{table.image_width} - 1) * 256;
        const std::int32_t v_end = cursor.v_origin + (1 << sv) - 1, v_max = (std::int32_t{table.image_height} - 1) * 256;
        cursor.u_last = u_end < u_max ? u_end : u_max;
        cursor.v_last = v_end < v_max ? v_end : v_max;
        cursor.a = cell.a;
        cursor.b = cell.b;
        cursor.c = cell.c;
        cursor.d = cell.d;
    }
    const std::int32_t size_u = std::int32_t{1} << su, size_v = std::int32_t{1} << sv;
    const std::int32_t fu = u_q8 - cursor.u_origin, fv = v_q8 - cursor.v_origin;
    const CellWeights k{cursor.a,    cursor.b, cursor.c, cursor.d, (size_u - fu) * (size_v - fv), fu * (size_v - fv),
                        (size_u - fu) * fv, fu * fv,  su + sv};
    out.s_q30 = static_cast<std::int32_t>(interpolate(k, &CompactNode::s_q30));
    out.w_q36 = static_cast<std::int32_t>(interpolate(k, &CompactNode::w_q36));
    return CompactLookupStatus::Ok;
}

CompactLookupStatus lookup_point(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                 features::Point3Q16& out) {
    CellWeights cell;  // written by find_cell when it returns Ok (no zeroing: it called memset per lookup)
    const CompactLookupStatus status = find_cell(table, u_q8, v_q8, cell);
    if (status != CompactLookupStatus::Ok) return status;
    const std::int64_t s = interpolate(cell, &CompactNode::s_q30);
    const std::int64_t t = interpolate(cell, &CompactNode::t_q30);
    const std::int64_t w = interpolate(cell, &CompactNode::w_q36);
    // z (Q16) = 2^52 / w, rounded; |c| < 8192 mm in Q16 needs z_q16 <= 2^29 - 1, i.e. w > 2^23.
    if (w <= (std::int64_t{1} << 23)) return CompactLookupStatus::OutOfRange;
    const std::int64_t z = ((std::int64_t{1} << 52) + w / 2) / w;
    const std::int64_t x = shift_round(s * z, 30);
    const std::int64_t y = shift_round(t * z, 30);
    if (z > features::kMaxAbsCoordinateQ16 || x > features::kMaxAbsCoordinateQ16 || x < -features::kMaxAbsCoordinateQ16 ||
        y > features::kMaxAbsCoordinateQ16 || y < -features::kMaxAbsCoordinateQ16) {
        return CompactLookupStatus::OutOfRange;
    }
    out.x = static_cast<std::int32_t>(x);
    out.y = static_cast<std::int32_t>(y);
    out.z = static_cast<std::int32_t>(z);
    return CompactLookupStatus::Ok;
}

}  // namespace slv::triangulation
