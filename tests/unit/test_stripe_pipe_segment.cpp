// Stripe pieces, which of them lie on the pipe, and the pipe segment.
#include <catch2/catch.hpp>

#include <memory>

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

PieceSettings settings_above(std::int32_t seabed_row) {
    PieceSettings s;
    s.seabed_row_q8 = seabed_row * 256;
    s.pipe_side = PipeSide::Above;
    s.pipe_expected = true;
    return s;
}

}  // namespace

TEST_CASE("a raised segment between two seabed pieces is the pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(410, 700, 260 * 256);  // 40 px above, after a 10-column shadow
    c->line(711, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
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
    c->line(0, 299, 300 * 256);
    c->line(320, 400, 262 * 256);
    c->line(420, 500, 256 * 256);  // a dropout of 19 columns inside the pipe: a new piece
    c->line(520, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    REQUIRE(c->search.segment.first_column == 320);
    REQUIRE(c->search.segment.last_column == 500);

    c = std::make_unique<Case>();
    c->line(0, 299, 300 * 256);
    c->line(320, 340, 262 * 256);  // a narrow raised piece
    c->line(360, 380, 300 * 256);  // seabed between
    c->line(400, 600, 262 * 256);  // the wider one wins
    c->line(620, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.segment.first_column == 400);
    REQUIRE(c->search.segment.last_column == 600);
}

TEST_CASE("a pipe below the seabed segment with a converging mounting", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(410, 700, 330 * 256);
    c->line(711, 1279, 300 * 256);
    PieceSettings s = settings_above(300);
    find_pipe_segment(c->centres, 1280, s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);  // wrong side: not the pipe
    s.pipe_side = PipeSide::Below;
    find_pipe_segment(c->centres, 1280, s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeFound);
    REQUIRE(c->search.segment.first_column == 410);
}

TEST_CASE("a pipe running into the image border is reported, not taken as its end", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 200, 262 * 256);
    c->line(211, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeAtImageEdge);
    c = std::make_unique<Case>();
    c->line(0, 1000, 300 * 256);
    c->line(1010, 1275, 262 * 256);  // 4 empty columns before the border: still the edge
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeAtImageEdge);
}

TEST_CASE("a pipe segment leaving its region is reported", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(400, 405, 0, ColumnState::Clipped);
    c->line(406, 700, 262 * 256);
    c->line(711, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::PipeBeyondRegion);
}

TEST_CASE("no pipe region, a narrow bump or a small offset give no pipe", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(410, 700, 262 * 256);
    c->line(711, 1279, 300 * 256);
    PieceSettings s = settings_above(300);
    s.pipe_expected = false;
    find_pipe_segment(c->centres, 1280, s, c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);
    REQUIRE(c->classes[500] == ColumnClass::Seabed);

    c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(410, 420, 262 * 256);  // 11 columns < min_pipe_columns
    c->line(431, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);

    c = std::make_unique<Case>();
    c->line(0, 399, 300 * 256);
    c->line(400, 700, 296 * 256);  // only 4 px: a seabed undulation, not the pipe
    c->line(701, 1279, 300 * 256);
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NoPipe);
}

TEST_CASE("more pieces than the table holds is TooFragmented", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    for (std::uint16_t u = 0; u < 1280; u = static_cast<std::uint16_t>(u + 10)) {
        c->line(u, u, (u / 10 % 2 == 0 ? 300 : 280) * 256);  // alternating rows: a piece per column
    }
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::TooFragmented);
}

TEST_CASE("an empty profile has no pieces", "[stripe][pipe]") {
    auto c = std::make_unique<Case>();
    find_pipe_segment(c->centres, 1280, settings_above(300), c->search, c->classes);
    REQUIRE(c->search.status == StripeStatus::NotFound);
    REQUIRE(c->search.piece_count == 0);
}
