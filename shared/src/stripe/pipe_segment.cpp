#include "slv/stripe/pipe_segment.hpp"

namespace slv::stripe {
namespace {

std::int32_t abs_difference(std::int32_t a, std::int32_t b) { return a > b ? a - b : b - a; }

// Splits the valid columns into pieces. Returns false if there are more pieces than the table holds.
bool split_into_pieces(const ColumnCentres& centres, std::uint16_t width, const PieceSettings& settings,
                       PipeSearch& search) {
    search.piece_count = 0;
    const std::int32_t jump_q8 = std::int32_t{settings.piece_jump} << 8;
    int last_valid = -1;  // column of the previous valid centre
    for (std::uint16_t u = 0; u < width; ++u) {
        if (centres.state[u] != ColumnState::Valid) {
            continue;
        }
        const bool continues = last_valid >= 0 && u - last_valid - 1 <= settings.max_column_gap &&
                               abs_difference(centres.v_q8[u], centres.v_q8[static_cast<std::size_t>(last_valid)]) <= jump_q8;
        if (!continues) {
            if (search.piece_count == kMaxPieces) {
                return false;
            }
            search.pieces[search.piece_count++] = StripePiece{u, u, 0, 0, false};
        }
        StripePiece& piece = search.pieces[search.piece_count - 1];
        piece.last = u;
        ++piece.columns;
        piece.sum_v_q8 += centres.v_q8[u];
        last_valid = u;
    }
    return true;
}

// True if a column just beyond the segment end (within the gap tolerance) left the region.
bool runs_out_of_region(const ColumnCentres& centres, std::uint16_t width, const PipeSegment& segment,
                        std::uint8_t gap) {
    for (int k = 1; k <= gap + 1; ++k) {
        const int left = segment.first_column - k;
        const int right = segment.last_column + k;
        if ((left >= 0 && centres.state[static_cast<std::size_t>(left)] == ColumnState::Clipped) ||
            (right < width && centres.state[static_cast<std::size_t>(right)] == ColumnState::Clipped)) {
            return true;
        }
    }
    return false;
}

}  // namespace

void find_pipe_segment(const ColumnCentres& centres, std::uint16_t width, const PieceSettings& settings,
                       PipeSearch& search, std::array<ColumnClass, image::kMaxWidth>& classes) {
    search.status = StripeStatus::NotFound;
    search.segment = PipeSegment{};
    for (std::uint16_t u = 0; u < width; ++u) {
        classes[u] = centres.state[u] == ColumnState::Valid ? ColumnClass::Seabed : ColumnClass::None;
    }
    if (!split_into_pieces(centres, width, settings, search)) {
        search.status = StripeStatus::TooFragmented;
        return;
    }
    if (search.piece_count == 0) {
        return;
    }
    const std::int32_t min_offset_q8 = std::int32_t{settings.min_pipe_offset} << 8;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        StripePiece& piece = search.pieces[i];
        const std::int32_t mean_q8 = piece.sum_v_q8 / piece.columns;
        const std::int32_t towards_pipe = settings.pipe_side == PipeSide::Above ? settings.seabed_row_q8 - mean_q8
                                                                                : mean_q8 - settings.seabed_row_q8;
        // Without an eq. 4 pipe region a displaced piece is not trusted as the pipe.
        piece.on_pipe = settings.pipe_expected && towards_pipe >= min_offset_q8;
        if (piece.on_pipe) {
            for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
                if (centres.state[u] == ColumnState::Valid) {
                    classes[u] = ColumnClass::Pipe;
                }
            }
        }
    }
    search.status = StripeStatus::NoPipe;
    // Widest run of consecutive pipe pieces.
    bool found = false;
    std::uint16_t best_span = 0;
    for (std::uint8_t i = 0; i < search.piece_count;) {
        if (!search.pieces[i].on_pipe) {
            ++i;
            continue;
        }
        std::uint8_t j = i;
        while (j + 1 < search.piece_count && search.pieces[j + 1].on_pipe) {
            ++j;
        }
        const auto span = static_cast<std::uint16_t>(search.pieces[j].last - search.pieces[i].first + 1);
        if (span > best_span) {
            best_span = span;
            search.segment = PipeSegment{search.pieces[i].first, search.pieces[j].last};
            found = true;
        }
        i = static_cast<std::uint8_t>(j + 1);
    }
    if (!found || best_span < settings.min_pipe_columns) {
        return;
    }
    const PipeSegment& segment = search.segment;
    if (segment.first_column <= settings.max_column_gap || segment.last_column + settings.max_column_gap >= width - 1) {
        search.status = StripeStatus::PipeAtImageEdge;
    } else if (runs_out_of_region(centres, width, segment, settings.max_column_gap)) {
        search.status = StripeStatus::PipeBeyondRegion;
    } else {
        search.status = StripeStatus::PipeFound;
    }
}

}  // namespace slv::stripe
