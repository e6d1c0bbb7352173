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
            search.pieces[search.piece_count++] = StripePiece{u, u, 0, false};
        }
        StripePiece& piece = search.pieces[search.piece_count - 1];
        piece.last = u;
        ++piece.columns;
        last_valid = u;
    }
    return true;
}

// The seabed under a stripe as a line v = mean_v + slope (u - mean_u): a rolled vehicle tilts the
// stripe, so one row cannot tell a pipe piece from the seabed across the whole image.
struct SeabedLine {
    std::int32_t reference_q8 = 0;  // row the fit is relative to (Q23.8)
    std::int32_t mean_u = 0;        // Q0, centred columns (u - 640)
    std::int32_t mean_dv_q8 = 0;    // mean row offset from the reference, Q23.8
    std::int64_t slope_q24 = 0;     // Q8 rows per column, with 16 more fractional bits

    [[nodiscard]] std::int32_t at(std::uint16_t u) const {
        const std::int64_t du = std::int64_t{u} - 640 - mean_u;
        return reference_q8 + mean_dv_q8 + static_cast<std::int32_t>((du * slope_q24) / 65536);
    }
};

// Least-squares line through the valid columns within `band_q8` of `line`. Offsets are kept below
// 255 px (65280 in Q8) and columns centred (|u - 640| <= 640), so with n <= 1280:
// n * sum(du * dv) < 1280 * 1280 * 640 * 65280 < 2^46, shifted by 16 < 2^62: fits int64.
SeabedLine fit_seabed_line(const ColumnCentres& centres, std::uint16_t width, const SeabedLine& line,
                           std::int32_t band_q8) {
    std::int64_t n = 0;
    std::int64_t su = 0;
    std::int64_t sv = 0;
    std::int64_t suu = 0;
    std::int64_t suv = 0;
    for (std::uint16_t u = 0; u < width; ++u) {
        if (centres.state[u] != ColumnState::Valid) {
            continue;
        }
        const std::int32_t offset = centres.v_q8[u] - line.at(u);
        const std::int32_t dv = centres.v_q8[u] - line.reference_q8;
        if (abs_difference(offset, 0) > band_q8 || abs_difference(dv, 0) >= 65280) {
            continue;
        }
        const std::int64_t du = std::int64_t{u} - 640;
        ++n;
        su += du;
        sv += dv;
        suu += du * du;
        suv += du * dv;
    }
    const std::int64_t denominator = n * suu - su * su;  // < 1280 * 1280 * 640^2 < 2^40
    if (n < 16 || denominator <= 0) {
        return line;  // too few seabed columns to fit: keep the previous line
    }
    SeabedLine fitted;
    fitted.reference_q8 = line.reference_q8;
    fitted.mean_u = static_cast<std::int32_t>(su / n);
    fitted.mean_dv_q8 = static_cast<std::int32_t>(sv / n);
    // A stripe steeper than one row per column is no seabed (the vehicle does not roll 45 deg).
    constexpr std::int64_t kMaxSlopeQ24 = std::int64_t{256} << 16;
    const std::int64_t slope = ((n * suv - su * sv) * 65536) / denominator;
    fitted.slope_q24 = slope > kMaxSlopeQ24 ? kMaxSlopeQ24 : (slope < -kMaxSlopeQ24 ? -kMaxSlopeQ24 : slope);
    // The line must pass through (mean_u, mean_dv) exactly as computed with the integer mean.
    const std::int64_t du_mean_error = su - std::int64_t{fitted.mean_u} * n;  // |.| < n
    fitted.mean_dv_q8 -= static_cast<std::int32_t>((du_mean_error * fitted.slope_q24) / (65536 * n));
    return fitted;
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
    // The seabed line, refined from the seabed row of eq. 4: each pass fits the columns within half
    // the pipe offset of the previous line.
    SeabedLine seabed;
    seabed.reference_q8 = settings.seabed_row_q8;
    seabed.mean_u = 0;
    for (int pass = 0; pass < 3; ++pass) {
        seabed = fit_seabed_line(centres, width, seabed, min_offset_q8 / 2);
    }
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        StripePiece& piece = search.pieces[i];
        // Mean offset of the piece from the seabed line (each |offset| < 2^18, sum < 2^29).
        std::int32_t sum_offset = 0;
        for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
            if (centres.state[u] == ColumnState::Valid) {
                sum_offset += centres.v_q8[u] - seabed.at(u);
            }
        }
        const std::int32_t mean_offset = sum_offset / piece.columns;
        const std::int32_t towards_pipe = settings.pipe_side == PipeSide::Above ? -mean_offset : mean_offset;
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
