#pragma once
// Splits a stripe's centre profile into continuous pieces, tells which pieces lie on the pipe, and
// finds the pipe segment whose two ends are eq. 5's boundary feature points.
#include <array>
#include <cstdint>

#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/settings.hpp"

namespace slv::stripe {

struct StripePiece {
    std::uint16_t first = 0;  // columns, inclusive
    std::uint16_t last = 0;
    std::uint16_t columns = 0;     // valid columns in the piece
    bool on_pipe = false;
};

struct PieceSettings {
    std::uint8_t piece_jump = 3;       // px
    std::uint8_t max_column_gap = 8;   // columns
    std::uint8_t min_pipe_offset = 6;  // px
    std::uint16_t min_pipe_columns = 16;
    PipeSide pipe_side = PipeSide::Above;
    std::int32_t seabed_row_q8 = 0;    // where the stripe lies off the pipe (Q23.8)
    bool pipe_expected = false;        // eq. 4 found a pipe region for this stripe
};

inline constexpr std::uint8_t kMaxPieces = 64;

struct PipeSearch {
    StripeStatus status = StripeStatus::NotFound;
    PipeSegment segment{};
    std::uint8_t piece_count = 0;
    std::array<StripePiece, kMaxPieces> pieces{};
};

// Pieces break where neighbouring valid columns differ by more than piece_jump or are separated by
// more than max_column_gap columns without a centre. The seabed is a line fitted to the columns
// near the seabed row (so a rolled, tilted stripe is still one seabed). A piece is on the pipe if
// it lies on average at least min_pipe_offset towards the pipe side of that line. The pipe segment spans the
// widest run of consecutive pipe pieces with no seabed piece between them. Writes each valid
// column's class into `classes`.
void find_pipe_segment(const ColumnCentres& centres, std::uint16_t width, const PieceSettings& settings,
                       PipeSearch& search, std::array<ColumnClass, image::kMaxWidth>& classes);

}  // namespace slv::stripe
