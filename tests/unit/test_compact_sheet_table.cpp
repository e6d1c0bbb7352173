// The device's compact triangulation table: stored tables of the default calibration (written by
// slv_make_golden_vectors from the exact model) load, and their lookups match the host's bit for
// bit; damage to a stored table is detected. Same source on the host and the Cortex-M7.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "golden_io.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

using namespace slv;

namespace {

bool read_bytes(const std::string& path, std::vector<std::uint8_t>& bytes) {
    std::string text;
    if (!test::golden::read_text(path, text)) return false;
    bytes.assign(text.begin(), text.end());
    return true;
}

using triangulation::CompactTableProblem;

// Offsets of the stored header's fields (compact_sheet_table.hpp).
constexpr std::size_t kVersionAt = 4, kLaserAt = 6, kStepUAt = 7, kStepVAt = 8, kStBitsAt = 9, kWBitsAt = 10, kReserved8At = 11,
                      kNodesUAt = 12, kNodesVAt = 14, kFirstRowAt = 16, kWidthAt = 18, kHeightAt = 20, kReservedAt = 22, kChecksumAt = 24;

void put16(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value) {
    bytes[at] = static_cast<std::uint8_t>(value);
    bytes[at + 1] = static_cast<std::uint8_t>(value >> 8);
}

// Writes the checksum the bytes' header and nodes call for, so that only the field a test changed is wrong.
void reseal(std::vector<std::uint8_t>& bytes) {
    checksum::Crc32 crc;
    crc.update(std::span(bytes.data(), kChecksumAt));
    crc.update(std::span(bytes.data() + triangulation::kCompactTableHeaderBytes, bytes.size() - triangulation::kCompactTableHeaderBytes));
    const std::uint32_t value = crc.value();
    put16(bytes, kChecksumAt, value & 0xFFFFu);
    put16(bytes, kChecksumAt + 2, value >> 16);
}

CompactTableProblem load(const std::vector<std::uint8_t>& bytes, triangulation::CompactSheetTable& table) {
    return triangulation::load_table(bytes.data(), bytes.size(), table);
}

std::vector<std::uint8_t> golden_table(const char* stem) {
    std::vector<std::uint8_t> bytes;
    REQUIRE(read_bytes(std::string(SLV_GOLDEN_DIR) + "/" + stem + ".table", bytes));
    return bytes;
}

// A pixel of laser 1's default-calibration table that has a point (checked where it is used).
constexpr std::int32_t kPixelU = 640 * 256, kPixelV = 500 * 256;

bool refused_and_cleared(const triangulation::CompactSheetTable& table) {
    features::Point3Q16 p{0, 0, 0};
    triangulation::SheetCoordinates c{0, 0};
    return !triangulation::has_cells(table) && table.magic == 0 && triangulation::check_table(table) != CompactTableProblem::None &&
           triangulation::lookup_point(table, kPixelU, kPixelV, p) == triangulation::CompactLookupStatus::OutsideTable &&
           triangulation::lookup_sheet(table, kPixelU, kPixelV, c) == triangulation::CompactLookupStatus::OutsideTable;
}

}  // namespace

TEST_CASE("compact tables: stored lookups reproduced bit for bit", "[golden][triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    for (const char* stem : {"triangulation_laser1", "triangulation_laser2"}) {
        std::vector<std::uint8_t> bytes;
        REQUIRE(read_bytes(std::string(SLV_GOLDEN_DIR) + "/" + stem + ".table", bytes));
        REQUIRE(triangulation::load_table(bytes.data(), static_cast<unsigned>(bytes.size()), *table) ==
                triangulation::CompactTableProblem::None);
        std::string expected;
        REQUIRE(test::golden::read_text(std::string(SLV_GOLDEN_DIR) + "/" + stem + ".expected", expected));
        int lines = 0, ok = 0, mismatches = 0;
        std::size_t start = 0;
        while (start < expected.size()) {
            const std::size_t end = expected.find('\n', start);
            long u = 0, v = 0, status = 0, x = 0, y = 0, z = 0;
            REQUIRE(std::sscanf(expected.c_str() + start, "%ld %ld %ld %ld %ld %ld", &u, &v, &status, &x, &y, &z) == 6);
            features::Point3Q16 p{0, 0, 0};
            const auto got = triangulation::lookup_point(*table, static_cast<std::int32_t>(u), static_cast<std::int32_t>(v), p);
            if (static_cast<long>(got) != status || p.x != x || p.y != y || p.z != z) ++mismatches;
            if (got == triangulation::CompactLookupStatus::Ok) ++ok;
            ++lines;
            start = end + 1;
        }
        CAPTURE(stem, lines, ok);
        CHECK(lines > 500);
        CHECK(ok > 100);       // the lattice meets the sheet
        CHECK(ok < lines);     // and also misses it (outside the rows, beyond the image)
        CHECK(mismatches == 0);

        // Damage: one flipped bit in a node, a cut-off end, another magic.
        std::vector<std::uint8_t> damaged = bytes;
        damaged[damaged.size() - 7] ^= 0x04;
        CHECK(triangulation::load_table(damaged.data(), static_cast<unsigned>(damaged.size()), *table) ==
              triangulation::CompactTableProblem::BadChecksum);
        CHECK(triangulation::load_table(bytes.data(), static_cast<unsigned>(bytes.size() - 12), *table) ==
              triangulation::CompactTableProblem::BadSize);
        damaged = bytes;
        damaged[0] ^= 0xFF;
        CHECK(triangulation::load_table(damaged.data(), static_cast<unsigned>(damaged.size()), *table) ==
              triangulation::CompactTableProblem::BadMagic);
        // Stored again, the bytes are the same.
        std::vector<std::uint8_t> again(bytes.size() + 4);
        REQUIRE(triangulation::load_table(bytes.data(), static_cast<unsigned>(bytes.size()), *table) ==
                triangulation::CompactTableProblem::None);
        CHECK(triangulation::store_table(*table, again.data(), static_cast<unsigned>(again.size())) == bytes.size());
        again.resize(bytes.size());
        CHECK(again == bytes);
    }
}

TEST_CASE("compact tables: node counts whose product overflows 32 bits are refused, nothing copied", "[triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    const std::vector<std::uint8_t> bytes = golden_table("triangulation_laser1");
    REQUIRE(load(bytes, *table) == CompactTableProblem::None);
    features::Point3Q16 p{0, 0, 0};
    REQUIRE(triangulation::lookup_point(*table, kPixelU, kPixelV, p) == triangulation::CompactLookupStatus::Ok);
    // 33025 x 65026 = 2^31 + 2: negative as an int32, and header + 12 bytes a node wraps to 52 bytes
    // in 32 bits, so a 52-byte file passed the old checks and had 2^31 nodes copied from it.
    struct Shape {
        std::uint32_t nodes_u, nodes_v;
    };
    for (const Shape shape : {Shape{33025, 65026}, Shape{65026, 33025}, Shape{65535, 65535}, Shape{46341, 46341}, Shape{65535, 32769},
                              Shape{41, 65535}, Shape{65535, 2}}) {
        CAPTURE(shape.nodes_u, shape.nodes_v);
        for (const std::size_t size : {std::size_t{52}, bytes.size()}) {
            std::vector<std::uint8_t> crafted(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size));
            put16(crafted, kNodesUAt, shape.nodes_u);
            put16(crafted, kNodesVAt, shape.nodes_v);
            reseal(crafted);
            CHECK(load(crafted, *table) == CompactTableProblem::BadNodeCount);
            CHECK(refused_and_cleared(*table));
        }
        // The same shape in memory: refused, no checksum, nothing stored.
        REQUIRE(load(bytes, *table) == CompactTableProblem::None);
        table->nodes_u = static_cast<std::uint16_t>(shape.nodes_u);
        table->nodes_v = static_cast<std::uint16_t>(shape.nodes_v);
        CHECK(triangulation::check_table(*table) == CompactTableProblem::BadNodeCount);
        CHECK(triangulation::table_checksum(*table) == 0);
        std::vector<std::uint8_t> out(bytes.size());
        CHECK(triangulation::store_table(*table, out.data(), out.size()) == 0);
    }
}

TEST_CASE("compact tables: every single-bit flip of the header, and sampled flips of the nodes, are refused", "[triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    for (const char* stem : {"triangulation_laser1", "triangulation_laser2"}) {
        CAPTURE(stem);
        const std::vector<std::uint8_t> bytes = golden_table(stem);
        int accepted = 0, not_cleared = 0, first_accepted_bit = -1;
        for (int bit = 0; bit < static_cast<int>(triangulation::kCompactTableHeaderBytes) * 8; ++bit) {
            std::vector<std::uint8_t> flipped = bytes;
            flipped[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
            if (load(flipped, *table) == CompactTableProblem::None) {
                ++accepted;
                if (first_accepted_bit < 0) first_accepted_bit = bit;
            } else if (triangulation::has_cells(*table) || table->magic != 0) {
                ++not_cleared;
            }
        }
        CAPTURE(first_accepted_bit);
        CHECK(accepted == 0);
        CHECK(not_cleared == 0);
        // Nodes: one bit in every 53rd byte (a different bit each), the last byte's top bit.
        int node_flips = 0, node_flips_refused = 0;
        for (std::size_t at = triangulation::kCompactTableHeaderBytes; at < bytes.size(); at += 53) {
            std::vector<std::uint8_t> flipped = bytes;
            flipped[at] ^= static_cast<std::uint8_t>(1u << (at % 8));
            ++node_flips;
            if (load(flipped, *table) == CompactTableProblem::BadChecksum && refused_and_cleared(*table)) ++node_flips_refused;
        }
        std::vector<std::uint8_t> flipped = bytes;
        flipped.back() ^= 0x80;
        CHECK(load(flipped, *table) == CompactTableProblem::BadChecksum);
        CHECK(node_flips > 300);
        CHECK(node_flips_refused == node_flips);
        // Undamaged, it still loads.
        CHECK(load(bytes, *table) == CompactTableProblem::None);
    }
}

TEST_CASE("compact tables: a table of another format version is refused as such", "[triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    const std::vector<std::uint8_t> bytes = golden_table("triangulation_laser1");
    for (const std::uint32_t version : {0u, 1u, 3u, 0xFFFFu}) {
        CAPTURE(version);
        std::vector<std::uint8_t> other = bytes;
        put16(other, kVersionAt, version);
        reseal(other);
        CHECK(load(other, *table) == CompactTableProblem::BadVersion);
        CHECK(refused_and_cleared(*table));
    }
    // Version 1's layout: a 26-byte header without the fixed-point formats (and a nodes-only CRC).
    std::vector<std::uint8_t> version1 = bytes;
    put16(version1, kVersionAt, 1);
    version1.erase(version1.begin() + kStBitsAt, version1.begin() + kReserved8At);
    CHECK(load(version1, *table) == CompactTableProblem::BadVersion);
    CHECK(std::string(triangulation::describe(CompactTableProblem::BadVersion)).find("version 2") != std::string::npos);
}

TEST_CASE("compact tables: each header field out of range and each wrong size has its own refusal", "[triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    const std::vector<std::uint8_t> bytes = golden_table("triangulation_laser1");
    REQUIRE(load(bytes, *table) == CompactTableProblem::None);
    REQUIRE(table->nodes_u == 41);
    REQUIRE(table->first_row == 208);  // 36 node rows: 208 .. 768
    struct Field {
        std::size_t at;
        int bytes;
        std::uint32_t value;
        CompactTableProblem expected;
    };
    const Field fields[] = {
        {0, 1, 0x54, CompactTableProblem::BadMagic},
        {kReserved8At, 1, 1, CompactTableProblem::BadReserved},
        {kReservedAt, 2, 0x8000, CompactTableProblem::BadReserved},
        {kLaserAt, 1, 2, CompactTableProblem::BadLaser},
        {kStBitsAt, 1, 31, CompactTableProblem::BadFixedPoint},
        {kWBitsAt, 1, 32, CompactTableProblem::BadFixedPoint},
        {kWidthAt, 2, 0, CompactTableProblem::BadImageSize},
        {kWidthAt, 2, 1281, CompactTableProblem::BadImageSize},
        {kHeightAt, 2, 0, CompactTableProblem::BadImageSize},
        {kHeightAt, 2, 1025, CompactTableProblem::BadImageSize},
        {kStepUAt, 1, 0, CompactTableProblem::BadStep},
        {kStepUAt, 1, 7, CompactTableProblem::BadStep},
        {kStepVAt, 1, 0, CompactTableProblem::BadStep},
        {kStepVAt, 1, 255, CompactTableProblem::BadStep},
        {kNodesUAt, 2, 1, CompactTableProblem::BadNodeCount},
        {kNodesVAt, 2, 0, CompactTableProblem::BadNodeCount},
        {kNodesVAt, 2, 66, CompactTableProblem::BadNodeCount},  // 41 x 66 > 2665
        {kNodesUAt, 2, 40, CompactTableProblem::BadColumns},    // 1280 columns at 32 px need 41
        {kNodesUAt, 2, 42, CompactTableProblem::BadColumns},
        {kStepUAt, 1, 4, CompactTableProblem::BadColumns},     // 16 px columns: 81 nodes
        {kFirstRowAt, 2, 209, CompactTableProblem::BadRows},   // off the 16-row step
        {kFirstRowAt, 2, 1024, CompactTableProblem::BadRows},  // not in the image
        {kFirstRowAt, 2, 480, CompactTableProblem::BadRows},   // rows 480 .. 1040: past row 1023 by a step
        {kNodesVAt, 2, 65, CompactTableProblem::BadRows},      // rows 208 .. 1232
        {kStepVAt, 1, 5, CompactTableProblem::BadRows},        // 32-row step: 208 is off it
    };
    for (const Field& field : fields) {
        CAPTURE(field.at, field.value);
        std::vector<std::uint8_t> crafted = bytes;
        if (field.bytes == 1) {
            crafted[field.at] = static_cast<std::uint8_t>(field.value);
        } else {
            put16(crafted, field.at, field.value);
        }
        reseal(crafted);
        CHECK(load(crafted, *table) == field.expected);
        CHECK(!triangulation::has_cells(*table));
    }
    // Sizes: nothing, less than a header, a byte short, a node too many; then a bad checksum.
    CHECK(triangulation::load_table(nullptr, 0, *table) == CompactTableProblem::HeaderTruncated);
    CHECK(triangulation::load_table(bytes.data(), triangulation::kCompactTableHeaderBytes - 1, *table) ==
          CompactTableProblem::HeaderTruncated);
    CHECK(triangulation::load_table(bytes.data(), bytes.size() - 1, *table) == CompactTableProblem::BadSize);
    std::vector<std::uint8_t> longer = bytes;
    longer.resize(bytes.size() + triangulation::kCompactNodeBytes, 0);
    reseal(longer);
    CHECK(load(longer, *table) == CompactTableProblem::BadSize);
    std::vector<std::uint8_t> bad_checksum = bytes;
    bad_checksum[kChecksumAt] ^= 0x01;
    CHECK(load(bad_checksum, *table) == CompactTableProblem::BadChecksum);
    CHECK(refused_and_cleared(*table));

    // Every refusal has a text of its own.
    std::vector<std::string> texts;
    for (int k = 0; k <= static_cast<int>(CompactTableProblem::BadChecksum); ++k) {
        const std::string text = triangulation::describe(static_cast<CompactTableProblem>(k));
        CAPTURE(k, text);
        CHECK(text != "unknown table problem");
        for (const std::string& other : texts) CHECK(text != other);
        texts.push_back(text);
    }
}

TEST_CASE("compact tables: after a refused reload the extractor gives no 3D and extracts nothing", "[triangulation][stripe]") {
    // A golden case whose frame has features with its tables: the refusal must end them.
    const std::string golden_dir = SLV_GOLDEN_DIR;
    std::string expected;
    REQUIRE(test::golden::read_text(golden_dir + "/straight_pipe_noisy.expected", expected));
    stripe::ExtractionSettings settings;
    REQUIRE(test::golden::parse_settings(expected, settings));
    std::string name1, name2;
    REQUIRE(test::golden::parse_tables(expected, name1, name2));
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    std::vector<std::uint8_t> bytes1, bytes2;
    REQUIRE(read_bytes(golden_dir + "/" + name1, bytes1));
    REQUIRE(read_bytes(golden_dir + "/" + name2, bytes2));
    REQUIRE(load(bytes1, tables[0]) == CompactTableProblem::None);
    REQUIRE(load(bytes2, tables[1]) == CompactTableProblem::None);
    const stripe::SheetGeometry geometry{{&tables[0], &tables[1]}};
    test::golden::Frame frame;
    REQUIRE(test::golden::read_pgm(golden_dir + "/straight_pipe_noisy.pgm", frame));
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    REQUIRE(extractor->configure(settings, geometry).ok);
    REQUIRE(extractor->extract(frame.view()).status == stripe::FrameStatus::FeaturesFound);

    // Laser 1's table reloaded in place with its first row moved one node row: refused.
    std::vector<std::uint8_t> damaged = bytes1;
    damaged[kFirstRowAt] ^= 0x10;
    REQUIRE(load(damaged, tables[0]) != CompactTableProblem::None);
    CHECK(!triangulation::has_cells(tables[0]));
    features::Point3Q16 p{0, 0, 0};
    for (std::int32_t v = 0; v < 1024; v += 8) {
        CHECK(triangulation::lookup_point(tables[0], kPixelU, v * 256, p) == triangulation::CompactLookupStatus::OutsideTable);
    }
    // Before configure() is called again: nothing extracted, no boundary point, no centre.
    const auto check_absent = [&](const stripe::FrameResult& r) {
        CHECK(r.status == stripe::FrameStatus::NotConfigured);
        CHECK(r.boundary.p1l.u_q8 == 0);
        CHECK(r.boundary.p2r.v_q8 == 0);
        CHECK(r.centroid.u_q8 == 0);
        CHECK(r.centroid.v_q8 == 0);
        for (const auto& profile : r.stripes) {
            CHECK(profile.status == stripe::StripeStatus::NotFound);
            CHECK(profile.valid_columns == 0);
        }
    };
    check_absent(extractor->extract(frame.view()));
    // configure() again: refused naming the damaged table, and still nothing.
    const stripe::SettingsCheck check = extractor->configure(settings, geometry);
    CHECK_FALSE(check.ok);
    CHECK(std::string(check.reason) == stripe::describe(stripe::GeometryProblem::Damaged));
    check_absent(extractor->extract(frame.view()));
    // The good table reloaded and configured: features again.
    REQUIRE(load(bytes1, tables[0]) == CompactTableProblem::None);
    REQUIRE(extractor->configure(settings, geometry).ok);
    CHECK(extractor->extract(frame.view()).status == stripe::FrameStatus::FeaturesFound);
    // Damaged in memory (it still has cells): configure() refuses it and drops the geometry it had,
    // which is this very table.
    tables[0].nodes[200].w_q36 += 4096;
    CHECK_FALSE(extractor->configure(settings, geometry).ok);
    check_absent(extractor->extract(frame.view()));
}

TEST_CASE("compact tables: lookups through a cursor equal plain lookups bit for bit", "[triangulation]") {
    auto table = std::make_unique<triangulation::CompactSheetTable>();
    for (const char* stem : {"triangulation_laser1", "triangulation_laser2"}) {
        const std::vector<std::uint8_t> bytes = golden_table(stem);
        REQUIRE(triangulation::load_table(bytes.data(), static_cast<unsigned>(bytes.size()), *table) == CompactTableProblem::None);
        const std::int32_t width_q8 = std::int32_t{table->image_width} << 8, height_q8 = std::int32_t{table->image_height} << 8;
        // Stripe-like walks along u: v drifts and jumps (cell rows change, some points fall outside
        // the table or in holes), u steps by 1 px and sometimes lands on node columns exactly.
        int ok = 0, other = 0, mismatches = 0;
        std::uint32_t state = 12345U;
        const auto next = [&state] { return state = state * 1664525U + 1013904223U; };
        for (int walk = 0; walk < 60; ++walk) {
            triangulation::SheetCursor cursor;
            std::int32_t v = static_cast<std::int32_t>(next() % static_cast<std::uint32_t>(height_q8 + 512)) - 256;
            for (std::int32_t u = -512; u < width_q8 + 512; u += 256) {
                v += static_cast<std::int32_t>(next() % 97U) - 48;
                if (next() % 50U == 0) v += static_cast<std::int32_t>(next() % 8192U) - 4096;
                triangulation::SheetCoordinates plain{-1, -1};
                triangulation::SheetCoordinates cursored{-1, -1};
                const auto a = triangulation::lookup_sheet(*table, u, v, plain);
                const auto b = triangulation::lookup_sheet(*table, u, v, cursored, cursor);
                if (a != b || (a == triangulation::CompactLookupStatus::Ok &&
                               (plain.s_q30 != cursored.s_q30 || plain.w_q36 != cursored.w_q36))) {
                    ++mismatches;
                }
                (a == triangulation::CompactLookupStatus::Ok ? ok : other) += 1;
            }
        }
        CAPTURE(stem, ok, other);
        CHECK(ok > 10000);
        CHECK(other > 1000);
        CHECK(mismatches == 0);
    }
}
