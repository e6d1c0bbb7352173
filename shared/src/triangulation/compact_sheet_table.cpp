#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::triangulation {
namespace {

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), bitwise: the table is checked once at
// start-up, so no lookup table is spent on it.
std::uint32_t crc32_update(std::uint32_t crc, std::uint8_t byte) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    return crc;
}

std::uint32_t crc32_word(std::uint32_t crc, std::int32_t value) {
    const auto u = static_cast<std::uint32_t>(value);
    for (int k = 0; k < 4; ++k) crc = crc32_update(crc, static_cast<std::uint8_t>(u >> (8 * k)));
    return crc;
}

bool shape_ok(const CompactSheetTable& table) {
    const int count = int{table.nodes_u} * int{table.nodes_v};
    return table.step_u_log2 >= 1 && table.step_u_log2 <= 6 && table.step_v_log2 >= 1 && table.step_v_log2 <= 6 &&
           table.nodes_u >= 2 && table.nodes_v >= 2 &&
           count <= kMaxCompactNodes && table.laser <= 1;
}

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

}  // namespace

CompactTableProblem load_table(const std::uint8_t* bytes, unsigned size, CompactSheetTable& out) {
    if (size < kCompactTableHeaderBytes) return CompactTableProblem::BadSize;
    out.magic = get32(bytes);
    out.version = static_cast<std::uint16_t>(get16(bytes + 4));
    if (out.magic != kCompactTableMagic) return CompactTableProblem::BadMagic;
    if (out.version != kCompactTableVersion) return CompactTableProblem::BadVersion;
    out.laser = bytes[6];
    out.step_u_log2 = bytes[7];
    out.step_v_log2 = bytes[8];
    out.reserved8 = bytes[9];
    out.nodes_u = static_cast<std::uint16_t>(get16(bytes + 10));
    out.nodes_v = static_cast<std::uint16_t>(get16(bytes + 12));
    out.first_row = static_cast<std::uint16_t>(get16(bytes + 14));
    out.image_width = static_cast<std::uint16_t>(get16(bytes + 16));
    out.image_height = static_cast<std::uint16_t>(get16(bytes + 18));
    out.reserved = static_cast<std::uint16_t>(get16(bytes + 20));
    out.checksum = get32(bytes + 22);
    if (!shape_ok(out)) return CompactTableProblem::BadShape;
    const unsigned count = unsigned{out.nodes_u} * unsigned{out.nodes_v};
    if (size != kCompactTableHeaderBytes + count * kCompactNodeBytes) return CompactTableProblem::BadSize;
    for (unsigned k = 0; k < count; ++k) {
        const std::uint8_t* node = bytes + kCompactTableHeaderBytes + k * kCompactNodeBytes;
        out.nodes[k].s_q30 = static_cast<std::int32_t>(get32(node));
        out.nodes[k].t_q30 = static_cast<std::int32_t>(get32(node + 4));
        out.nodes[k].w_q36 = static_cast<std::int32_t>(get32(node + 8));
    }
    return check_table(out);
}

unsigned store_table(const CompactSheetTable& table, std::uint8_t* bytes, unsigned capacity) {
    if (!shape_ok(table)) return 0;
    const unsigned count = unsigned{table.nodes_u} * unsigned{table.nodes_v};
    const unsigned size = kCompactTableHeaderBytes + count * kCompactNodeBytes;
    if (size > capacity) return 0;
    put32(bytes, table.magic);
    put16(bytes + 4, table.version);
    bytes[6] = table.laser;
    bytes[7] = table.step_u_log2;
    bytes[8] = table.step_v_log2;
    bytes[9] = table.reserved8;
    put16(bytes + 10, table.nodes_u);
    put16(bytes + 12, table.nodes_v);
    put16(bytes + 14, table.first_row);
    put16(bytes + 16, table.image_width);
    put16(bytes + 18, table.image_height);
    put16(bytes + 20, table.reserved);
    put32(bytes + 22, table.checksum);
    for (unsigned k = 0; k < count; ++k) {
        std::uint8_t* node = bytes + kCompactTableHeaderBytes + k * kCompactNodeBytes;
        put32(node, static_cast<std::uint32_t>(table.nodes[k].s_q30));
        put32(node + 4, static_cast<std::uint32_t>(table.nodes[k].t_q30));
        put32(node + 8, static_cast<std::uint32_t>(table.nodes[k].w_q36));
    }
    return size;
}

std::uint32_t table_checksum(const CompactSheetTable& table) {
    if (!shape_ok(table)) return 0;
    std::uint32_t crc = 0xFFFFFFFFu;
    const int count = int{table.nodes_u} * int{table.nodes_v};
    for (int k = 0; k < count; ++k) {
        crc = crc32_word(crc, table.nodes[k].s_q30);
        crc = crc32_word(crc, table.nodes[k].t_q30);
        crc = crc32_word(crc, table.nodes[k].w_q36);
    }
    return crc ^ 0xFFFFFFFFu;
}

CompactTableProblem check_table(const CompactSheetTable& table) {
    if (table.magic != kCompactTableMagic) return CompactTableProblem::BadMagic;
    if (table.version != kCompactTableVersion) return CompactTableProblem::BadVersion;
    if (!shape_ok(table)) return CompactTableProblem::BadShape;
    if (table_checksum(table) != table.checksum) return CompactTableProblem::BadChecksum;
    return CompactTableProblem::None;
}

const char* describe(CompactTableProblem problem) {
    switch (problem) {
        case CompactTableProblem::None: return "table is valid";
        case CompactTableProblem::BadMagic: return "not a compact sheet table (magic)";
        case CompactTableProblem::BadVersion: return "compact sheet table of another version";
        case CompactTableProblem::BadShape: return "compact sheet table with an impossible grid";
        case CompactTableProblem::BadChecksum: return "compact sheet table damaged (checksum)";
        case CompactTableProblem::BadSize: return "compact sheet table of the wrong size (truncated?)";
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
    std::int64_t wa, wb, wc, wd;
    int shift;
};

CompactLookupStatus find_cell(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8, CellWeights& cell) {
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
    const std::int64_t size_u = std::int64_t{1} << su, size_v = std::int64_t{1} << sv;
    const std::int64_t fu = u_q8 - (i << su), fv = v_rel - (j << sv);  // 0..size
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

std::int64_t interpolate(const CellWeights& k, std::int32_t CompactNode::*field) {
    return shift_round(k.wa * (k.a->*field) + k.wb * (k.b->*field) + k.wc * (k.c->*field) + k.wd * (k.d->*field), k.shift);
}

}  // namespace

CompactLookupStatus lookup_sheet(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8, SheetCoordinates& out) {
    CellWeights cell{};
    const CompactLookupStatus status = find_cell(table, u_q8, v_q8, cell);
    if (status != CompactLookupStatus::Ok) return status;
    // Interpolated values stay within the range of the four nodes: int32.
    out.s_q30 = static_cast<std::int32_t>(interpolate(cell, &CompactNode::s_q30));
    out.w_q36 = static_cast<std::int32_t>(interpolate(cell, &CompactNode::w_q36));
    return CompactLookupStatus::Ok;
}

CompactLookupStatus lookup_point(const CompactSheetTable& table, std::int32_t u_q8, std::int32_t v_q8,
                                 features::Point3Q16& out) {
    CellWeights cell{};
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
