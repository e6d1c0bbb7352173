// Stripe pieces, which of them lie on the pipe, and the pipe segment.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "linear_sheet.hpp"
#include "slv/stripe/pipe_segment.hpp"

using namespace slv::stripe;

namespace {

struct Case {
    ColumnCentres centres;
    PipeSearch search;
    std::array<ColumnClass, slv::image::kMaxWidth> classes{};

    void line(std::uint16_t u0, std::uint16_t u1, std::int32_t v_q8, ColumnState state = ColumnState::Valid) {
        for (std::uint16_t u = u0; u <= u1; ++u) {
            centres.state[u] = state;
            centres.v_q8[u] = v_q8;
        }
    }
};

// Laser 1 of the test geometry: row 870 - 100000 / z. Row 670 is the seabed at 500 mm; the rows
// 630 and 632 are 83 and 80 mm above it.
const slv::triangulation::CompactSheetTable& sheet() {
    static const slv::test::LinearSheetGeometry g;
    return g.table(0);
}

// The row (Q8) of laser 1's light on a point at depth z.
std::int32_t row_q8_at_depth(double z) { return static_cast<std::int32_t>((870.0 - 100000.0 / z) * 256.0 + 0.5); }

PieceSettings settings_for(std::int32_t seabed_row) {
    PieceSettings s;
    s.min_depth_mm = 300;
    s.max_depth_mm = 1200;
    s.seabed_depth_mm = 100000 / (870 - seabed_row);
    return s;
}

// The height over the seabed of a pipe of radius `radius` whose axis lies `depth` under the seabed,
// at `x` mm across from its axis (0 off the pipe).
double buried_height(double radius, double depth, double x) {
    return std::max(0.0, std::sqrt(std::max(0.0, radius * radius - x * x)) - depth);
}

// The stripe over such a pipe centred on column `centre` (4 columns a mm), the seabed at 500 mm
// (row 670), in every column but [shadow_first, shadow_last].
void buried_pipe(Case& c, double radius, double depth, double centre = 640.0, int shadow_first = 1, int shadow_last = 0) {
    for (std::uint16_t u = 0; u < 1280; ++u) {
        if (u >= shadow_first && u <= shadow_last) continue;
        c.line(u, u, row_q8_at_depth(500.0 - buried_height(radius, depth, (u - centre) / 4.0)));
    }
}

// The stripe over a pipe of radius 60 mm whose axis lies 10 mm under the seabed, centred on
// column `centre`, with no centre in columns 380-420 (a shadow).
void shadowed_buried_pipe(Case& c, double centre) { buried_pipe(c, 60.0, 10.0, centre, 380, 420); }

}  // namespace

TEST_CASE("a raised segment between two seabed pieces is the pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 670 * 256);
    c->line(410, 700, 630 * 256);  // 40 px above, after a 10-column shadow
    c->line(711, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    REQUIRE(c->search.segment.first_column == 410);
    REQUIRE(c->search.segment.last_column == 700);
    REQUIRE(c->search.piece_count == 3);
    REQUIRE(c->classes[405] == ColumnClass::None);
    REQUIRE(c->classes[410] == ColumnClass::Pipe);
    REQUIRE(c->classes[711] == ColumnClass::Seabed);
}

TEST_CASE("pipe pieces broken by a gap form one segment; a seabed piece between ends it", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 299, 670 * 256);
    c->line(320, 400, 632 * 256);
    c->line(420, 500, 628 * 256);  // a dropout of 19 columns inside the pipe: a new piece
    c->line(520, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    REQUIRE(c->search.segment.first_column == 320);
    REQUIRE(c->search.segment.last_column == 500);

    c = std::make_unique<Case>();
    c->line(0, 299, 670 * 256);
    c->line(320, 340, 632 * 256);  // a narrow raised piece
    c->line(360, 380, 670 * 256);  // seabed between
    c->line(400, 600, 632 * 256);  // the wider one wins
    c->line(620, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.segment.first_column == 400);
    REQUIRE(c->search.segment.last_column == 600);
}

TEST_CASE("a pipe filling most of the image is the pipe, not the seabed", "[stripe][pipe]") {
    // Seabed at 500 mm (row 670) only in the outer 100 columns on each side; the pipe's top 130 mm
    // nearer (row 600) over 1,061 columns. Scored by columns alone, the top's line wins (1,061 on
    // it, 200 behind it); but it lies more than max_seabed_step_mm in front of the seabed peak.
    auto c = std::make_unique<Case>();
    c->line(0, 99, 670 * 256);
    c->line(110, 1170, 600 * 256);
    c->line(1180, 1279, 670 * 256);
    PieceSettings s = settings_for(670);
    s.max_seabed_step_mm = 120;
    find_pipe_segment(c->centres, 1280, sheet(), s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.segment.first_column == 110);
    CHECK(c->search.segment.last_column == 1170);
    CHECK(c->search.pieces_behind_seabed == 0);
    // Without the seabed peak's depth the top's line wins by columns, with the outer pieces behind
    // it; a seabed has nothing behind it, so the line is fitted again over everything flat and the
    // outer pieces are the seabed on both sides of a raised pipe.
    s.seabed_depth_mm = -1;
    find_pipe_segment(c->centres, 1280, sheet(), s, c->search, c->classes);
    CHECK(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.segment.first_column == 110);
    CHECK(c->search.segment.last_column == 1170);
    CHECK(c->search.pieces_behind_seabed == 0);
    CHECK(c->classes[50] == ColumnClass::Seabed);
}

TEST_CASE("a piece behind the seabed is dropped and counted, never the pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 670 * 256);
    c->line(410, 700, 700 * 256);  // 88 mm behind the seabed: another laser's light or a reflection
    c->line(711, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);
    CHECK(c->search.pieces_behind_seabed == 1);
    CHECK(c->classes[500] == ColumnClass::None);
    CHECK(c->classes[800] == ColumnClass::Seabed);
}

TEST_CASE("centres this sheet cannot image within the depth range are dropped and counted", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 1279, 670 * 256);
    c->line(100, 149, 900 * 256);  // below laser 1's image of any depth
    c->line(200, 219, 520 * 256);  // laser 1 at 286 mm: nearer than the range
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    CHECK(c->search.columns_off_sheet == 70);
    CHECK(c->classes[120] == ColumnClass::None);
    CHECK(c->classes[210] == ColumnClass::None);
    CHECK(c->classes[300] == ColumnClass::Seabed);
    CHECK(c->search.status == StripeStatus::NoPipe);
}

TEST_CASE("a rolled seabed seen mostly on one side of an off-centre pipe is still the seabed", "[stripe][pipe]") {
    // Seabed z = 500 / (1 - 0.35 s) (about 20 deg of roll), s = (u - 640) / 2500; a pipe 60 mm above it
    // on columns 200-500; only 30 seabed columns left of it.
    auto c = std::make_unique<Case>();
    const auto seabed = [](int u) { return 500.0 / (1.0 - 0.35 * (u - 640) / 2500.0); };
    for (int u = 150; u < 1280; ++u) {
        if (u > 180 && u < 200) continue;  // shadow
        if (u > 500 && u < 512) continue;
        const double z = u >= 200 && u <= 500 ? seabed(u) - 60.0 : seabed(u);
        c->centres.state[static_cast<std::size_t>(u)] = ColumnState::Valid;
        c->centres.v_q8[static_cast<std::size_t>(u)] = row_q8_at_depth(z);
    }
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.segment.first_column == 200);
    CHECK(c->search.segment.last_column == 500);
    CHECK(c->classes[160] == ColumnClass::Seabed);
    CHECK(c->classes[1270] == ColumnClass::Seabed);
}

TEST_CASE("a pipe running into the image border is reported, not taken as its end", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 200, 632 * 256);
    c->line(211, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeAtImageEdge);
    c = std::make_unique<Case>();
    c->line(0, 1000, 670 * 256);
    c->line(1010, 1275, 632 * 256);  // 4 empty columns before the border: still the edge
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeAtImageEdge);
}

TEST_CASE("a pipe segment leaving its region is reported", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 670 * 256);
    c->line(400, 405, 0, ColumnState::Clipped);
    c->line(406, 700, 632 * 256);
    c->line(711, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeBeyondRegion);
}

TEST_CASE("a narrow bump or a small offset give no pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 670 * 256);
    c->line(410, 420, 632 * 256);  // 11 columns < min_pipe_columns
    c->line(431, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);

    c = std::make_unique<Case>();
    c->line(0, 399, 670 * 256);
    c->line(400, 700, 667 * 256);  // only 4 px: a seabed undulation, not the pipe
    c->line(701, 1279, 670 * 256);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);
}

TEST_CASE("more pieces than the table holds is TooFragmented", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    for (std::uint16_t u = 0; u < 1280; u = static_cast<std::uint16_t>(u + 10)) {
        c->line(u, u, (u / 10 % 2 == 0 ? 670 : 650) * 256);  // alternating rows: a piece per column
    }
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::TooFragmented);
}

TEST_CASE("an empty profile has no pieces", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NotFound);
    REQUIRE(c->search.piece_count == 0);
}

TEST_CASE("a pipe is nearest in its middle; a segment nearest at its ends is another laser's stripe", "[stripe][pipe]") {
    // Over columns 400-700 the stripe follows an arc: rows 630 in the middle, 650 at the ends (a
    // pipe's top, 83 mm above the seabed at 500 mm, falling to 45 mm at the silhouette), or the
    // same arc upside down (a trough: what a converging sensor's pipe looks like on the other sheet).
    for (const bool trough : {false, true}) {
        auto c = std::make_unique<Case>();
        c->line(0, 389, 670 * 256);
        for (std::uint16_t u = 400; u <= 700; ++u) {
            const double x = (u - 550) / 150.0;  // -1..1
            const double row = trough ? 630.0 + 20.0 * (1.0 - x * x) : 650.0 - 20.0 * (1.0 - x * x);
            c->line(u, u, static_cast<std::int32_t>(row * 256.0));
        }
        c->line(711, 1279, 670 * 256);
        find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
        INFO((trough ? "trough" : "arc"));
        REQUIRE(c->search.status == StripeStatus::PipeFound);
        CHECK(segment_nearest_at_ends(c->search, c->classes, 10) == trough);
        // The margin: averaged over the fifths, the ends stand about 25 mm off the middle, not 40.
        CHECK_FALSE(segment_nearest_at_ends(c->search, c->classes, 40));
    }
}

TEST_CASE("a partly buried pipe rises out of the seabed without a jump: its ends are where it meets the seabed", "[stripe][pipe]") {
    // Seabed at 500 mm (row 670); a pipe of radius 60 mm with its axis 30 mm below the seabed under
    // columns 640 +- 208 (4 columns a mm): the stripe climbs smoothly to 30 mm and back, one piece.
    auto c = std::make_unique<Case>();
    buried_pipe(*c, 60.0, 30.0);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.piece_count == 1);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    // The flank meets the seabed 52 mm (208 columns) from the axis; the raised columns (10 mm up)
    // start 44.7 mm out, 29 columns inside: the ends are walked and extrapolated down to the seabed.
    CHECK(std::abs(int{c->search.segment.first_column} - 432) <= 1);
    CHECK(std::abs(int{c->search.segment.last_column} - 848) <= 1);
    CHECK(c->classes[640] == ColumnClass::Pipe);
    CHECK(c->classes[300] == ColumnClass::Seabed);
    // The seabed line is refitted without the bump: the seabed beside it lies on the line.
    CHECK(std::abs(height_q4(c->search.w[200], c->search.seabed.at(c->search.s[200]))) <= 8);  // 0.5 mm
}

TEST_CASE("a buried pipe's ends lie within a column of where its flank meets the seabed, at any burial", "[stripe][pipe]") {
    // A pipe of radius 60 mm whose axis lies `depth` mm below the seabed (500 mm, row 670): the
    // deeper it lies, the flatter its flank meets the seabed (at acos(depth / 60): 80 deg to 41 deg).
    // The flank is steepest at the contact, so an extrapolation that starts high up the flank ends
    // beyond it.
    const double depth = GENERATE(10.0, 20.0, 30.0, 40.0, 45.0);
    CAPTURE(depth);
    auto c = std::make_unique<Case>();
    buried_pipe(*c, 60.0, depth);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    // The first and last columns on the pipe, as the envelope's truth counts them.
    const double half_width = 4.0 * std::sqrt(3600.0 - depth * depth);
    CHECK(std::abs(c->search.segment.first_column - std::ceil(640.0 - half_width)) <= 1.0);
    CHECK(std::abs(c->search.segment.last_column - std::floor(640.0 + half_width)) <= 1.0);
}

TEST_CASE("a buried pipe with a jump on one side only is not taken for a pipe running to the border", "[stripe][pipe]") {
    // A pipe of radius 60 mm with its axis 10 mm below the seabed (500 mm, row 670) under columns
    // 640 +- 237; its shadow hides columns 380-420. The stripe beyond the shadow climbs the pipe and
    // comes down to the seabed on the right without a jump: one piece from 421 to the border, raised
    // on average. Read as a buried pipe, it ends where it meets the seabed on the right.
    auto c = std::make_unique<Case>();
    shadowed_buried_pipe(*c, 640.0);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.piece_count == 2);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.segment.first_column >= 403);
    CHECK(c->search.segment.first_column <= 425);
    CHECK(std::abs(int{c->search.segment.last_column} - 877) <= 3);
    CHECK(c->classes[1000] == ColumnClass::Seabed);
    CHECK(c->classes[640] == ColumnClass::Pipe);
    // A pipe that really runs into the border (no seabed beyond it) stays at the edge.
    c = std::make_unique<Case>();
    shadowed_buried_pipe(*c, 1100.0);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    CHECK(c->search.status != StripeStatus::PipeFound);
}

TEST_CASE("a low, wide buried crown is found though the line through all the seabed leans on it", "[stripe][pipe]") {
    // A 400 mm pipe buried to 12 mm below its crown, under columns 640 +- 273 (4 columns a mm):
    // the bump fills 43 % of the stripe, and the least-squares line through the one flat piece
    // stands about 3.5 mm above the seabed beside it, less than 10 mm below the crown.
    auto c = std::make_unique<Case>();
    buried_pipe(*c, 200.0, 188.0);
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    REQUIRE(c->search.piece_count == 1);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    const double half_width = 4.0 * std::sqrt(40000.0 - 188.0 * 188.0);
    CHECK(std::abs(c->search.segment.first_column - std::ceil(640.0 - half_width)) <= 1.0);
    CHECK(std::abs(c->search.segment.last_column - std::floor(640.0 + half_width)) <= 1.0);
    CHECK(std::abs(height_q4(c->search.w[100], c->search.seabed.at(c->search.s[100]))) <= 8);  // 0.5 mm
}

TEST_CASE("a bump lower than min_pipe_height_mm is no buried pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    buried_pipe(*c, 60.0, 52.0);  // an 8 mm crown
    find_pipe_segment(c->centres, 1280, sheet(), settings_for(670), c->search, c->classes);
    CHECK(c->search.status == StripeStatus::NoPipe);
}

TEST_CASE("height_q4: a point's height above the seabed line, to 1/16 mm over the depth range", "[stripe][pipe]") {
    // Both depths within the widest table range (114-1200 mm): |dw| < 2^24 / 114 < 2^18, unclamped.
    for (double z_line = 114.0; z_line <= 1200.0; z_line += 37.0) {
        for (double h = -50.0; h <= 320.0 && z_line - h >= 114.0; h += 7.3) {
            if (z_line - h > 1200.0) continue;
            const auto w = static_cast<std::int64_t>(16777216.0 / (z_line - h));
            const auto w_line = static_cast<std::int64_t>(16777216.0 / z_line);
            const double exact = 16.0 * (16777216.0 / static_cast<double>(w_line) - 16777216.0 / static_cast<double>(w));
            INFO("z_line " << z_line << " h " << h);
            CHECK(std::abs(height_q4(w, w_line) - exact) <= 1.5);
        }
    }
    CHECK(height_q4(0, 1000) == 0);
    CHECK(height_q4(1000, -1) == 0);
}

TEST_CASE("HeightOverLine gives height_q4(w, line.at(s)) bit for bit, narrow and wide slopes alike", "[stripe][pipe]") {
    // Every s' = s_q30 >> 14 and w' = w_q36 >> 12 the pipe search can hold, lines through them with
    // slopes inside and outside 32 bits, and lines whose w_line leaves 32 bits.
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    const auto next = [&state] {  // splitmix64
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    const auto in = [&](std::int64_t lo, std::int64_t hi) {
        return static_cast<std::int64_t>(lo + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo + 1)));
    };
    int narrow = 0, wide = 0, differ = 0;
    for (int line_index = 0; line_index < 400; ++line_index) {
        SeabedLine line;
        line.found = true;
        line.s0 = static_cast<std::int32_t>(in(-(1 << 17), (1 << 17) - 1));
        line.w0 = static_cast<std::int32_t>(in(-(1 << 10), 1 << 20));
        const int kind = line_index % 4;
        line.slope_q16 = kind == 0   ? in(-(1 << 20), 1 << 20)                                    // a seabed's
                         : kind == 1 ? in(-(std::int64_t{1} << 31), (std::int64_t{1} << 31) - 1)  // the narrow limits
                         : kind == 2 ? in(std::int64_t{1} << 31, std::int64_t{1} << 40)           // wide
                                     : -in(std::int64_t{1} << 31, std::int64_t{1} << 40);
        (line.slope_q16 >= -(std::int64_t{1} << 31) && line.slope_q16 < (std::int64_t{1} << 31) ? narrow : wide) += 1;
        const HeightOverLine height_over(line);
        for (int k = 0; k < 200; ++k) {
            const auto s = static_cast<std::int32_t>(in(-(1 << 17), (1 << 17) - 1));
            const auto w = static_cast<std::int32_t>(in(-16, 1 << 19));
            if (height_over(s, w) != height_q4(w, line.at(s))) ++differ;
        }
    }
    CHECK(narrow >= 100);
    CHECK(wide >= 100);
    CHECK(differ == 0);
}

TEST_CASE("where the seabed's laser is open, a seabed stripe that fits no line still lets the pipe stand out",
          "[stripe][pipe]") {
    // Seabed pieces that on this sheet slope towards the pipe on both sides (another laser's seabed
    // read on this sheet, Attribution::SeabedAmbiguous): each one's line puts the other behind it,
    // the line through both fits neither, so no seabed line is found. A pipe 83 mm high between.
    auto c = std::make_unique<Case>();
    for (std::uint16_t u = 0; u <= 399; ++u) c->line(u, u, (675 * 256) - (15 * 256 * u) / 399);
    c->line(410, 700, 630 * 256);
    for (std::uint16_t u = 711; u <= 1279; ++u) c->line(u, u, (660 * 256) + (15 * 256 * (u - 711)) / 568);
    PieceSettings s = settings_for(670);
    find_pipe_segment(c->centres, 1280, sheet(), s, c->search, c->classes);
    CHECK_FALSE(c->search.seabed.found);
    CHECK(c->search.status == StripeStatus::NoPipe);
    // With the seabed's laser open, the level line at the seabed peak's depth (500 mm): nothing
    // lies behind it, and the pipe is raised on it.
    s.seabed_laser_open = true;
    auto open = std::make_unique<Case>(*c);
    open->search = PipeSearch{};
    open->classes = {};
    find_pipe_segment(open->centres, 1280, sheet(), s, open->search, open->classes);
    REQUIRE(open->search.status == StripeStatus::PipeFound);
    CHECK(open->search.segment.first_column == 410);
    CHECK(open->search.segment.last_column == 700);
    CHECK(open->classes[500] == ColumnClass::Pipe);
    // A piece behind that level line: still no line (a seabed has nothing behind it).
    auto behind = std::make_unique<Case>(*c);
    behind->search = PipeSearch{};
    behind->classes = {};
    behind->line(1270, 1275, 700 * 256);  // 588 mm, too short to be a line of its own
    find_pipe_segment(behind->centres, 1280, sheet(), s, behind->search, behind->classes);
    CHECK_FALSE(behind->search.seabed.found);
}

TEST_CASE("searched in front of the other seabed peak, the other laser's seabed stripe stays seabed, the pipe's arc is raised",
          "[stripe][pipe]") {
    // The seabeds' lasers are open and the seabed taken first was the other laser's stripe, read on
    // this sheet at row 630 (417 mm) on both sides of a pipe; the other seabed peak is at 500 mm
    // (row 670). The pipe's arc: its top at row 600, its ends down at row 640, behind that stripe.
    auto c = std::make_unique<Case>();
    c->line(0, 399, 630 * 256);
    c->line(711, 1279, 630 * 256);
    for (std::uint16_t u = 410; u <= 700; ++u) {
        const std::int32_t x = u - 555;  // -145..145
        c->line(u, u, 600 * 256 + (40 * 256 * x * x) / (145 * 145));
    }
    PieceSettings s = settings_for(670);
    s.seabed_laser_open = true;
    s.seabed_level_only = true;
    // Told the first line (the other stripe), its pieces are seabed and the arc is the pipe, though
    // its own fitted line and its mean lie near that line; the seabed is the level line at 500 mm.
    SeabedLine other;
    other.found = true;
    other.w0 = static_cast<std::int32_t>((std::int64_t{1} << 24) * (870 - 630) / 100000);
    s.other_stripe = other;
    auto told = std::make_unique<Case>(*c);
    told->search = PipeSearch{};
    told->classes = {};
    find_pipe_segment(told->centres, 1280, sheet(), s, told->search, told->classes);
    REQUIRE(told->search.status == StripeStatus::PipeFound);
    CHECK(told->search.segment.first_column == 410);
    CHECK(told->search.segment.last_column == 700);
    CHECK(told->classes[100] == ColumnClass::Seabed);
    CHECK(told->classes[1000] == ColumnClass::Seabed);
    CHECK(told->classes[420] == ColumnClass::Pipe);  // row 635, behind the other stripe
    CHECK(told->search.seabed.w0 == (1 << 24) / 500);  // not refitted
}

TEST_CASE("where the seabed's laser is open, a raised piece in the seabed peak's rows at a segment's end is a seabed stripe",
          "[stripe][pipe]") {
    // Two seabed stripes a few rows apart (either laser's, near the sheets' crossing): beside the
    // pipe a column's centre takes the upper one, 6 rows (15 mm) above the seabed line: raised, and
    // it joins the pipe's segment across the flank's shadow.
    auto c = std::make_unique<Case>();
    c->line(0, 380, 670 * 256);
    c->line(381, 395, 664 * 256);
    c->line(410, 700, 630 * 256);
    c->line(711, 1279, 670 * 256);
    PieceSettings s = settings_for(670);
    s.seabed_peak_rows = RowRange{658, 682};
    auto known = std::make_unique<Case>(*c);
    find_pipe_segment(known->centres, 1280, sheet(), s, known->search, known->classes);
    REQUIRE(known->search.status == StripeStatus::PipeFound);
    CHECK(known->search.segment.first_column == 381);  // the seabed's laser known: the rows say nothing
    // Seabeds open: the piece in the seabed peak's rows is trimmed off the segment's end.
    s.seabed_laser_open = true;
    find_pipe_segment(c->centres, 1280, sheet(), s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.segment.first_column == 410);
    CHECK(c->search.segment.last_column == 700);
    CHECK(c->classes[390] == ColumnClass::Seabed);
    CHECK(c->classes[410] == ColumnClass::Pipe);
}

TEST_CASE("where the seabed's laser is open, a pipe's arc that runs into a seabed stripe without a jump is a piece of its own",
          "[stripe][pipe]") {
    // Near the sheets' crossing a resting pipe's silhouette end, at its mid-height, can land on the
    // other laser's seabed row: the stripe then runs from that seabed stripe into the pipe's arc
    // with no jump, one piece across the image. The seabed stripe (the other laser's, read on this
    // sheet) slopes towards the pipe on both sides and fits no line. The arc: row 660 at columns
    // 400 and 710, its top at row 600.
    auto c = std::make_unique<Case>();
    for (std::uint16_t u = 0; u <= 399; ++u) c->line(u, u, (675 * 256) - (15 * 256 * u) / 399);
    for (std::uint16_t u = 400; u <= 710; ++u) {
        const std::int32_t x = u - 555;  // -155..155
        c->line(u, u, 600 * 256 + (60 * 256 * x * x) / (155 * 155));
    }
    for (std::uint16_t u = 711; u <= 1279; ++u) c->line(u, u, (660 * 256) + (15 * 256 * (u - 711)) / 568);
    PieceSettings s = settings_for(670);
    s.seabed_laser_open = true;
    // Without the seabed peak's rows the stripe is one piece, and the pipe is not told from the
    // seabed stripe: read as a buried pipe, its segment runs far out onto it.
    auto whole = std::make_unique<Case>(*c);
    find_pipe_segment(whole->centres, 1280, sheet(), s, whole->search, whole->classes);
    CHECK(whole->search.piece_count == 1);
    CHECK(whole->search.segment.first_column < 300);
    CHECK(whole->search.segment.last_column > 1000);
    // With them, the piece ends where the arc leaves the rows (row 652: 8 rows up the arc).
    s.seabed_peak_rows = RowRange{652, 684};
    find_pipe_segment(c->centres, 1280, sheet(), s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    CHECK(c->search.piece_count == 3);
    // Row 652 on the arc: x^2 = (652 - 600) / 60 * 155^2, |x| = 144.3 columns from 555.
    CHECK(c->search.segment.first_column >= 410);
    CHECK(c->search.segment.first_column <= 412);
    CHECK(c->search.segment.last_column >= 698);
    CHECK(c->search.segment.last_column <= 700);
    CHECK(c->classes[405] == ColumnClass::Seabed);
    CHECK(c->classes[555] == ColumnClass::Pipe);
    CHECK(c->classes[705] == ColumnClass::Seabed);
}
