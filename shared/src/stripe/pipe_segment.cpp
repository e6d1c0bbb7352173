#include "slv/stripe/pipe_segment.hpp"

namespace slv::stripe {
namespace {

std::int32_t abs32(std::int32_t a) { return a < 0 ? -a : a; }
std::int64_t abs64(std::int64_t a) { return a < 0 ? -a : a; }

// The band in w' that a depth difference of `mm` makes at w' (dw = dz w^2): w' < 2^19, so
// w'^2 mm < 2^38 * 2^8 = 2^46.
std::int64_t w_band(std::int64_t w, std::int32_t mm) { return w <= 0 ? 0 : (w * w * mm) >> 24; }

// Least-squares slope (Q16) of w' over s' from the sums; 0 if s' does not vary. The numerator and
// denominator are below 2^57 (see StripePiece); both are shifted until the numerator, shifted by
// 16, fits int64.
std::int64_t fit_slope(std::int64_t n, std::int64_t ss, std::int64_t sw, std::int64_t sum_s, std::int64_t sum_w) {
    std::int64_t num = n * sw - sum_s * sum_w;
    std::int64_t den = n * ss - sum_s * sum_s;
    while (abs64(num) >= (std::int64_t{1} << 46) || den >= (std::int64_t{1} << 46)) {
        num /= 2;
        den /= 2;
    }
    if (den <= 0) return 0;
    return (num * 65536) / den;
}

struct Sums {
    std::int64_t n = 0, s = 0, w = 0, ss = 0, sw = 0;
    void add(const StripePiece& p) {
        n += p.columns;
        s += p.sum_s;
        w += p.sum_w;
        ss += p.sum_ss;
        sw += p.sum_sw;
    }
    void add(std::int64_t cs, std::int64_t cw) {  // one column's centre
        ++n;
        s += cs;
        w += cw;
        ss += cs * cs;
        sw += cs * cw;
    }
};

SeabedLine line_of(const Sums& sums) {
    SeabedLine line;
    if (sums.n <= 0) return line;
    line.found = true;
    line.s0 = static_cast<std::int32_t>(sums.s / sums.n);
    line.w0 = static_cast<std::int32_t>(sums.w / sums.n);
    line.slope_q16 = sums.n >= 4 ? fit_slope(sums.n, sums.ss, sums.sw, sums.s, sums.w) : 0;
    // The line passes through the exact mean, not the truncated one.
    line.w0 = static_cast<std::int32_t>(line.w0 - ((sums.s - std::int64_t{line.s0} * sums.n) * line.slope_q16) / (65536 * sums.n));
    return line;
}

SeabedLine piece_line(const StripePiece& p) {
    Sums sums;
    sums.add(p);
    return line_of(sums);
}

enum class Fit : std::uint8_t { On, InFront, Behind, Neither };

// Where a piece lies relative to a line: its own fitted line, compared at both ends.
Fit fit_of(const StripePiece& p, const SeabedLine& own, const SeabedLine& line, std::int32_t tolerance_mm) {
    const std::int64_t band = w_band(line.at((p.s_first + p.s_last) / 2), tolerance_mm);
    const std::int64_t e1 = own.at(p.s_first) - line.at(p.s_first);
    const std::int64_t e2 = own.at(p.s_last) - line.at(p.s_last);
    if (abs64(e1) <= band && abs64(e2) <= band) return Fit::On;
    if (e1 < -band && e2 < -band) return Fit::Behind;
    if (e1 > band && e2 > band) return Fit::InFront;
    return Fit::Neither;
}

// Height (Q4 mm) of a piece's mean centre above a line.
std::int32_t mean_height(const StripePiece& p, const SeabedLine& line) {
    const auto mean_s = static_cast<std::int32_t>(p.sum_s / p.columns);
    return height_q4(p.sum_w / p.columns, line.at(mean_s));
}

// A piece behind the line at both ends and by more than twice the tolerance on average: not this
// line's seabed (another laser's light, a reflection, or the line is not the seabed).
bool behind_line(const StripePiece& p, const SeabedLine& own, const SeabedLine& line, std::int32_t tolerance_mm) {
    return fit_of(p, own, line, tolerance_mm) == Fit::Behind && mean_height(p, line) < -16 * 2 * tolerance_mm;
}

// Columns on the line minus twice the columns behind it (a seabed has nothing behind it).
std::int32_t score_line(const PipeSearch& search, const SeabedLine* own, const SeabedLine& line, std::int32_t tolerance_mm) {
    std::int32_t score = 0;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const Fit f = fit_of(search.pieces[i], own[i], line, tolerance_mm);
        score += f == Fit::On ? search.pieces[i].columns : (f == Fit::Behind ? -2 * search.pieces[i].columns : 0);
    }
    return score;
}

// One on-sheet column's centre (s', w') added to a piece's count and fit sums.
inline void add_column(StripePiece& piece, std::int64_t s, std::int64_t w) {
    ++piece.columns;
    piece.sum_s += s;
    piece.sum_w += w;
    piece.sum_ss += s * s;
    piece.sum_sw += s * w;
}

// Splits the on-sheet centres into pieces. Returns false if there are more pieces than the table holds.
bool split_into_pieces(const ColumnCentres& centres, std::uint16_t width, const PieceSettings& settings, PipeSearch& search) {
    search.piece_count = 0;
    const std::int32_t jump_q8 = std::int32_t{settings.piece_jump} << 8;
    int last_valid = -1;
    for (std::uint16_t u = 0; u < width; ++u) {
        if (!search.on_sheet[u]) continue;
        const bool continues = last_valid >= 0 && u - last_valid - 1 <= settings.max_column_gap &&
                               abs32(centres.v_q8[u] - centres.v_q8[static_cast<std::size_t>(last_valid)]) <= jump_q8;
        if (!continues) {
            if (search.piece_count == kMaxPieces) return false;
            StripePiece& fresh = search.pieces[search.piece_count++];
            fresh = StripePiece{};
            fresh.first = u;
            fresh.s_first = search.s[u];
        }
        StripePiece& piece = search.pieces[search.piece_count - 1];
        piece.last = u;
        piece.s_last = search.s[u];
        add_column(piece, search.s[u], search.w[u]);
        last_valid = u;
    }
    return true;
}

// The piece of on-sheet columns [first, last] (first and last on the sheet), with its sums.
StripePiece piece_over(const PipeSearch& search, std::uint16_t first, std::uint16_t last) {
    StripePiece piece;
    piece.first = first;
    piece.last = last;
    piece.s_first = search.s[first];
    piece.s_last = search.s[last];
    for (std::uint16_t u = first; u <= last; ++u) {
        if (search.on_sheet[u]) add_column(piece, search.s[u], search.w[u]);
    }
    return piece;
}

// Seabeds open (PieceSettings::seabed_laser_open): near the sheets' crossing a resting pipe's
// silhouette end, at its mid-height, can land on the other laser's seabed row, and the stripe runs
// from that seabed stripe into the pipe's arc without a jump: one piece. A piece whose first (or
// last) columns lie in the seabed peak's rows and whose others do not is split where it leaves
// them: the seabed stripe and the arc become pieces of their own. A piece that only crosses the
// rows on the way (a flank running on towards a seabed behind them) is left whole. Returns false
// if the pieces no longer fit the table. Not inlined: inside find_pipe_segment it changed the code
// of the per-column loops there, and every frame paid 5,100 more M7 instructions.
[[gnu::noinline]] bool split_off_seabed_row_ends(const ColumnCentres& centres, RowRange rows, PipeSearch& search) {
    const auto in_rows = [&](std::uint16_t u) {
        const std::int32_t row = centres.v_q8[u] >> 8;
        return row >= rows.top && row <= rows.bottom;
    };
    for (int i = static_cast<int>(search.piece_count) - 1; i >= 0; --i) {
        const StripePiece piece = search.pieces[static_cast<std::size_t>(i)];
        // The first and last on-sheet columns out of the rows: the piece's core.
        int core_first = -1, core_last = -1;
        for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
            if (!search.on_sheet[u] || in_rows(u)) continue;
            if (core_first < 0) core_first = u;
            core_last = u;
        }
        if (core_first < 0) continue;  // all of it in the rows: a seabed stripe already
        // The on-sheet columns just outside the core, if any (the ends in the rows).
        int before = core_first - 1, after = core_last + 1;
        while (before >= piece.first && !search.on_sheet[static_cast<std::size_t>(before)]) --before;
        while (after <= piece.last && !search.on_sheet[static_cast<std::size_t>(after)]) ++after;
        const bool head = before >= piece.first, tail = after <= piece.last;
        if (!head && !tail) continue;
        const int extra = (head ? 1 : 0) + (tail ? 1 : 0);
        if (search.piece_count + extra > kMaxPieces) return false;
        for (int k = static_cast<int>(search.piece_count) - 1; k > i; --k) {
            search.pieces[static_cast<std::size_t>(k + extra)] = search.pieces[static_cast<std::size_t>(k)];
        }
        int at = i;
        if (head) search.pieces[static_cast<std::size_t>(at++)] = piece_over(search, piece.first, static_cast<std::uint16_t>(before));
        search.pieces[static_cast<std::size_t>(at++)] =
            piece_over(search, static_cast<std::uint16_t>(core_first), static_cast<std::uint16_t>(core_last));
        if (tail) search.pieces[static_cast<std::size_t>(at)] = piece_over(search, static_cast<std::uint16_t>(after), piece.last);
        search.piece_count = static_cast<std::uint8_t>(search.piece_count + extra);
    }
    return true;
}

// True if a column just beyond the segment end (within the gap tolerance) left the region.
bool runs_out_of_region(const ColumnCentres& centres, std::uint16_t width, const PipeSegment& segment, std::uint8_t gap) {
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

// The seabed line: the best of the seabed peak's level line, every long piece's own line and the
// lines through two long pieces, then refitted twice to all the pieces on it.
SeabedLine find_seabed(PipeSearch& search, const SeabedLine* own, const PieceSettings& settings) {
    if (settings.seabed_level_only) {
        SeabedLine level;
        level.found = settings.seabed_depth_mm > 0;
        if (level.found) level.w0 = static_cast<std::int32_t>((std::int64_t{1} << 24) / settings.seabed_depth_mm);
        return level;
    }
    constexpr int kCandidatePieces = 8;
    std::uint8_t longest[kCandidatePieces];
    int count = 0;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        if (search.pieces[i].columns < 8) continue;
        // Insertion into the list of the longest pieces.
        int at = count < kCandidatePieces ? count++ : kCandidatePieces;
        while (at > 0 && search.pieces[longest[at - 1]].columns < search.pieces[i].columns) {
            if (at < kCandidatePieces) longest[at] = longest[at - 1];
            --at;
        }
        if (at < kCandidatePieces) longest[at] = i;
    }
    const std::int32_t tol = settings.seabed_tolerance_mm;
    SeabedLine best;
    std::int32_t best_score = 0;
    // w' (Q24 per mm) of the nearest depth a seabed line may have at its own centre: < 2^24 / 32.
    const std::int64_t w_nearest =
        settings.seabed_depth_mm > settings.max_seabed_step_mm
            ? (std::int64_t{1} << 24) / (settings.seabed_depth_mm - settings.max_seabed_step_mm)
            : 0;
    const auto consider = [&](const SeabedLine& line) {
        if (!line.found) return;
        if (w_nearest > 0 && line.w0 > w_nearest) return;
        const std::int32_t score = score_line(search, own, line, tol);
        if (!best.found || score > best_score) {
            best = line;
            best_score = score;
        }
    };
    SeabedLine level;
    if (settings.seabed_depth_mm > 0) {
        level.found = true;
        level.w0 = static_cast<std::int32_t>((std::int64_t{1} << 24) / settings.seabed_depth_mm);
        consider(level);
    }
    for (int a = 0; a < count; ++a) {
        consider(own[longest[a]]);
        for (int b = a + 1; b < count; ++b) {
            const SeabedLine& la = own[longest[a]];
            const SeabedLine& lb = own[longest[b]];
            const std::int64_t ds = std::int64_t{lb.s0} - la.s0;
            if (abs64(ds) < 64) continue;  // s' 64 = 0.001: the means are too close for a slope
            SeabedLine through;
            through.found = true;
            through.s0 = la.s0;
            through.w0 = la.w0;
            through.slope_q16 = ((std::int64_t{lb.w0} - la.w0) * 65536) / ds;  // |dw| < 2^19: < 2^35
            consider(through);
        }
    }
    if (!best.found || best_score <= 0) {
        if (!settings.seabed_laser_open || !level.found) return SeabedLine{};
        for (std::uint8_t i = 0; i < search.piece_count; ++i) {
            if (fit_of(search.pieces[i], own[i], level, tol) == Fit::Behind) return SeabedLine{};
        }
        return level;  // PieceSettings::seabed_laser_open: not refitted (no piece is on it)
    }
    for (int pass = 0; pass < 2; ++pass) {
        Sums sums;
        for (std::uint8_t i = 0; i < search.piece_count; ++i) {
            if (fit_of(search.pieces[i], own[i], best, tol) == Fit::On) sums.add(search.pieces[i]);
        }
        if (sums.n < 8) break;
        best = line_of(sums);
    }
    return best;
}

// True if nine in ten of the piece's columns on the sheet lie within twice the tolerance of the
// line (a stripe along it, not an arc that only meets it, whose own fitted line may lie on it).
bool lies_on(const PipeSearch& search, const StripePiece& piece, const SeabedLine& line, std::int32_t tolerance_mm) {
    const std::int32_t band = 32 * tolerance_mm;  // Q4 mm
    std::int32_t on = 0, all = 0;                 // <= 1280
    for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
        if (!search.on_sheet[u]) continue;
        const std::int32_t h = height_q4(search.w[u], line.at(search.s[u]));
        ++all;
        on += h > -band && h < band ? 1 : 0;
    }
    return all > 0 && 10 * on >= 9 * all;
}

// True if nine in ten of the piece's columns on the sheet have their centre in `rows`.
bool lies_in_rows(const PipeSearch& search, const ColumnCentres& centres, const StripePiece& piece, RowRange rows) {
    if (rows.top > rows.bottom) return false;
    std::int32_t in = 0, all = 0;  // <= 1280
    for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
        if (!search.on_sheet[u]) continue;
        const std::int32_t row = centres.v_q8[u] >> 8;
        ++all;
        in += row >= rows.top && row <= rows.bottom ? 1 : 0;
    }
    return all > 0 && 10 * in >= 9 * all;
}

// A piece not raised: on the seabed line, a little in front of it, or behind it (the line may be
// the one a buried pipe's crown pulled up).
bool flat(const StripePiece& piece) { return piece.piece_class != PieceClass::Raised; }

// The widest run of columns at least min_pipe_height_mm above a line inside one flat piece (gaps up
// to max_column_gap columns bridged), and on the way the heights (Q4 mm) of the on-sheet columns of
// the flat pieces above it (0 in the other pieces' columns), which the flank walks read after it.
// One pass: the buried-pipe search takes up to three of them a laser, 1280 columns each; as two
// passes (heights, then runs) they cost 0.5 M M7 instructions on a pipe at the image border.
// Returns the run's width (0: none).
std::uint16_t heights_and_widest_run(const PipeSearch& search, const SeabedLine& line, const PieceSettings& settings, std::int32_t* height,
                                     PipeSegment& run) {
    const HeightOverLine height_over(line);
    const std::int32_t raised = 16 * std::int32_t{settings.min_pipe_height_mm};
    const int gap = settings.max_column_gap;
    std::uint16_t best = 0;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        if (!flat(piece)) {
            for (std::uint16_t u = piece.first; u <= piece.last; ++u) height[u] = 0;
            continue;
        }
        int first = -1, last = -1;
        const auto close_run = [&] {
            const auto width = static_cast<std::uint16_t>(last - first + 1);
            if (width > best) {
                best = width;
                run = PipeSegment{static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(last)};
            }
            first = -1;
        };
        for (int u = piece.first; u <= piece.last; ++u) {
            const auto cu = static_cast<std::size_t>(u);
            const bool on = search.on_sheet[cu];
            const std::int32_t h = on ? height_over(search.s[cu], search.w[cu]) : 0;
            height[cu] = h;
            if (on && h >= raised) {
                if (first < 0) first = u;
                last = u;
            } else if (first >= 0 && u - last > gap) {
                close_run();
            }
        }
        if (first >= 0) close_run();  // the piece ends the run
    }
    return best;
}

// On-sheet columns of flat pieces in [from, to] less than min_pipe_height_mm off the line.
std::uint16_t level_columns(const PipeSearch& search, const std::int32_t* height, int from, int to, std::int32_t raised) {
    std::uint16_t n = 0;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        if (!flat(piece)) continue;
        const int first = piece.first > from ? piece.first : from;
        const int last = piece.last < to ? piece.last : to;
        for (int u = first; u <= last; ++u) {
            const auto cu = static_cast<std::size_t>(u);
            n = static_cast<std::uint16_t>(n + (search.on_sheet[cu] && abs32(height[cu]) < raised ? 1 : 0));
        }
    }
    return n;
}

// Mean height (Q4 mm) of the on-sheet columns u-2..u+2; -1 if fewer than 3 of them are on the sheet.
std::int32_t smoothed_height(const PipeSearch& search, const std::int32_t* height, int u) {
    std::int32_t sum = 0, n = 0;
    for (int k = u - 2; k <= u + 2; ++k) {
        if (k < 0 || k >= static_cast<int>(image::kMaxWidth) || !search.on_sheet[static_cast<std::size_t>(k)]) continue;
        sum += height[k];
        ++n;
    }
    return n >= 3 ? sum / n : -1;
}

// The last column beyond a run end (step -1: leftwards) whose smoothed height is still above the
// line (at most 256 columns on).
std::uint16_t flank_foot(const PipeSearch& search, const std::int32_t* height, std::uint16_t end, int step) {
    int u = end;
    for (int k = 0; k < 256; ++k) {
        const int next = u + step;
        if (next < 0 || next >= static_cast<int>(image::kMaxWidth) || !search.on_sheet[static_cast<std::size_t>(next)]) break;
        if (smoothed_height(search, height, next) <= 0) break;
        u = next;
    }
    return static_cast<std::uint16_t>(u);
}

// Where a buried pipe's surface meets the seabed beyond a run end (step -1: leftwards): the walk
// follows the falling flank while its smoothed height stays at least 1 mm, then extrapolates the
// fall from 4 mm to 1 mm on to 0 mm (at most 16 columns). The raised run starts min_pipe_height_mm
// up the flank, which on a pipe half buried lies tens of columns inside the silhouette. The flank
// is steepest at the contact (a circle cut by the seabed plane), so the extrapolation overshoots
// by more the higher up it starts: at 6 mm to 2 mm it put the ends 2 columns outside.
std::uint16_t contact_column(const PipeSearch& search, const std::int32_t* height, std::uint16_t end, int step) {
    constexpr std::int32_t kHigh = 4 * 16, kLow = 1 * 16;  // Q4 mm
    constexpr int kMaxWalk = 320, kMaxExtrapolation = 16;  // a shallow contact is walked far
    int u = end, at_high = end, at_low = end;
    for (int k = 0; k < kMaxWalk; ++k) {
        const int next = u + step;
        if (next < 0 || next >= static_cast<int>(image::kMaxWidth) || !search.on_sheet[static_cast<std::size_t>(next)]) break;
        const std::int32_t h = smoothed_height(search, height, next);
        if (h < kLow) break;
        u = next;
        if (h >= kHigh) at_high = u;
        at_low = u;
    }
    const int fall = (at_low - at_high) * step;  // columns from 4 mm down to 1 mm, >= 0
    int extra = fall / 3;                        // 1 mm more at the same rate
    extra = extra > kMaxExtrapolation ? kMaxExtrapolation : extra;
    int contact = at_low + step * extra;
    // Only onto columns with a centre on the sheet: the boundary point keeps that column's row.
    while (contact != at_low && !search.on_sheet[static_cast<std::size_t>(contact)]) contact -= step;
    return static_cast<std::uint16_t>(contact);
}

// Gives piece i its class and its on-sheet columns the class that goes with it (a raised piece is
// the pipe's, one behind the seabed is dropped, any other is the seabed's).
void set_piece_class(PipeSearch& search, std::uint8_t i, PieceClass piece_class, std::array<ColumnClass, image::kMaxWidth>& classes) {
    StripePiece& piece = search.pieces[i];
    piece.piece_class = piece_class;
    const ColumnClass cls = piece_class == PieceClass::Raised         ? ColumnClass::Pipe
                            : piece_class == PieceClass::BehindSeabed ? ColumnClass::None
                                                                      : ColumnClass::Seabed;
    for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
        if (search.on_sheet[u]) classes[u] = cls;
    }
}

// A quick look over `line` in the flat pieces, every 4th column, so that a frame without a pipe
// pays a quarter of the heights: is there a run raised at least `raised` (Q4 mm; a run of
// min_pipe_columns has min_pipe_columns / 4 of them raised), or half as high, and how far behind
// the line lies the farthest column (Q4 mm, <= 0; 0 if none lies behind it)?
struct QuickLook {
    bool raised_run = false;
    bool half_raised_run = false;
    std::int32_t deepest = 0;
};
QuickLook quick_look(const PipeSearch& search, const SeabedLine& line, const PieceSettings& settings, std::int32_t raised) {
    const int needed = settings.min_pipe_columns / 4 > 1 ? settings.min_pipe_columns / 4 : 1;
    QuickLook look;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        if (!flat(piece)) continue;
        int in_a_row = 0, half_in_a_row = 0;
        for (int u = piece.first; u <= piece.last; u += 4) {
            const auto cu = static_cast<std::size_t>(u);
            if (!search.on_sheet[cu]) {
                in_a_row = half_in_a_row = 0;
                continue;
            }
            const std::int32_t h = height_q4(search.w[cu], line.at(search.s[cu]));
            look.deepest = h < look.deepest ? h : look.deepest;
            half_in_a_row = 2 * h >= raised ? half_in_a_row + 1 : 0;
            look.half_raised_run = look.half_raised_run || half_in_a_row >= needed;
            in_a_row = h >= raised ? in_a_row + 1 : 0;
            if (in_a_row >= needed) {
                look.raised_run = true;
                return look;
            }
        }
    }
    return look;
}

// A partly buried pipe rises out of the seabed without a jump: its stripe stays one piece with the
// seabed around it, and no piece is raised. Within the flat pieces, the widest run of raised
// columns is the pipe, measured from the seabed line refitted without it; with that line no flat
// piece may lie behind the seabed. Returns true if found (else `search` keeps its seabed line).
bool find_buried_segment(PipeSearch& search, const SeabedLine* own, const PieceSettings& settings,
                         std::array<ColumnClass, image::kMaxWidth>& classes) {
    if (!search.seabed.found) return false;
    const SeabedLine found_line = search.seabed;
    // Where pieces lie behind the line found, it may run over a buried pipe's crown: start from
    // the least-squares line through all the flat pieces instead (the pieces keep their sums).
    SeabedLine line = search.seabed;
    if (search.pieces_behind_seabed > 0) {
        Sums all;
        for (std::uint8_t i = 0; i < search.piece_count; ++i) {
            if (flat(search.pieces[i])) all.add(search.pieces[i]);
        }
        line = line_of(all);
    }
    const std::int32_t raised = 16 * std::int32_t{settings.min_pipe_height_mm};
    QuickLook look = quick_look(search, line, settings, raised);
    // A pipe buried nearly to its crown is a low bump that may fill half the image: the line
    // through all the flat pieces leans on it, lifted over the seabed beside it and tilted, and the
    // crown no longer stands min_pipe_height_mm above it. Nothing lies behind the seabed, so the
    // columns on or behind the line are the seabed's: refit to those (every 4th), at most twice;
    // only where a run stands half min_pipe_height_mm above the line or the seabed lies that far
    // behind it somewhere (a seabed alone fits its line and pays nothing more). The refit's sums
    // are a pass of their own: gathered in quick_look, every frame without a pipe paid them
    // (+14 k M7 instructions a frame).
    const bool leaning = look.half_raised_run || 2 * look.deepest <= -raised;
    for (int pass = 0; pass < 2 && leaning && !look.raised_run; ++pass) {
        Sums behind;
        for (std::uint8_t i = 0; i < search.piece_count; ++i) {
            const StripePiece& piece = search.pieces[i];
            if (!flat(piece)) continue;
            for (int u = piece.first; u <= piece.last; u += 4) {
                const auto cu = static_cast<std::size_t>(u);
                if (search.on_sheet[cu] && height_q4(search.w[cu], line.at(search.s[cu])) <= 0) behind.add(search.s[cu], search.w[cu]);
            }
        }
        if (behind.n < std::int64_t{settings.min_pipe_columns}) return false;  // too little seabed to refit to
        line = line_of(behind);
        look = quick_look(search, line, settings, raised);
    }
    if (!look.raised_run) return false;
    std::int32_t* const height = search.height.data();
    PipeSegment run{};
    if (heights_and_widest_run(search, line, settings, height, run) < settings.min_pipe_columns) return false;
    // The line was fitted with the bump in it: refit it to the flat pieces' columns beside the
    // bump, out to where the flanks come down to the line, twice (the first refit still leans on
    // the flanks' foot).
    for (int pass = 0; pass < 2; ++pass) {
        const std::uint16_t left = flank_foot(search, height, run.first_column, -1);
        const std::uint16_t right = flank_foot(search, height, run.last_column, +1);
        Sums sums;
        for (std::uint8_t i = 0; i < search.piece_count; ++i) {
            const StripePiece& piece = search.pieces[i];
            if (!flat(piece)) continue;
            for (std::uint16_t u = piece.first; u <= piece.last; ++u) {
                if (!search.on_sheet[u] || (u >= left && u <= right)) continue;
                sums.add(search.s[u], search.w[u]);
            }
        }
        if (sums.n < 2 * std::int64_t{settings.min_pipe_columns}) return false;  // too little seabed beside it to trust a line
        line = line_of(sums);
        if (heights_and_widest_run(search, line, settings, height, run) < settings.min_pipe_columns) return false;
    }
    // The seabed shows on both sides of a buried pipe (a bump at the image border is not seen
    // whole anyway), and nothing flat lies behind it (the main search's rule).
    if (level_columns(search, height, 0, run.first_column - 1, raised) < settings.min_pipe_columns ||
        level_columns(search, height, run.last_column + 1, static_cast<int>(image::kMaxWidth) - 1, raised) < settings.min_pipe_columns) {
        search.seabed = found_line;
        return false;
    }
    std::uint8_t pieces_behind = 0;
    std::uint16_t columns_behind = 0;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        if (!flat(piece) || !behind_line(piece, own[i], line, settings.seabed_tolerance_mm)) continue;
        ++pieces_behind;
        columns_behind = static_cast<std::uint16_t>(columns_behind + piece.columns);
    }
    if (columns_behind >= settings.min_pipe_columns) {
        search.seabed = found_line;
        return false;
    }
    search.seabed = line;
    // Pieces the first line put behind the seabed are the seabed now.
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        if (search.pieces[i].piece_class == PieceClass::BehindSeabed) set_piece_class(search, i, PieceClass::Seabed, classes);
    }
    search.pieces_behind_seabed = pieces_behind;
    search.columns_behind_seabed = columns_behind;
    run.first_column = contact_column(search, height, run.first_column, -1);
    run.last_column = contact_column(search, height, run.last_column, +1);
    for (std::uint16_t u = run.first_column; u <= run.last_column; ++u) {
        if (search.on_sheet[u] && classes[u] == ColumnClass::Seabed) classes[u] = ColumnClass::Pipe;
    }
    search.segment = run;
    return true;
}

bool at_image_edge(const PipeSegment& segment, std::uint16_t width, std::uint8_t gap) {
    return segment.first_column <= gap || segment.last_column + gap >= width - 1;
}

// A partly buried pipe that meets the seabed with a jump on one side and without one on the other:
// its raised piece runs on over the seabed beyond it, out to the image border. Read as flat, the
// pieces give the buried-pipe search its bump, with the seabed on both sides; if it finds none,
// the raised pieces and their columns are as they were.
void retry_as_buried(PipeSearch& search, const SeabedLine* own, const PieceSettings& settings,
                     std::array<ColumnClass, image::kMaxWidth>& classes) {
    bool was_raised[kMaxPieces] = {};
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        was_raised[i] = search.pieces[i].piece_class == PieceClass::Raised;
        if (was_raised[i]) set_piece_class(search, i, PieceClass::Seabed, classes);
    }
    const PipeSegment edge_segment = search.segment;
    if (find_buried_segment(search, own, settings, classes)) return;
    search.segment = edge_segment;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        if (was_raised[i]) set_piece_class(search, i, PieceClass::Raised, classes);
    }
}

// Seabeds open (PieceSettings::seabed_laser_open): either laser's seabed stripe in the seabed
// peak's rows may stand raised on this sheet (the two seabed stripes lie a few rows apart and a
// column's centre takes one or the other). Raised pieces at the ends of a run [first, last] that lie
// in those rows are such a stripe, not the pipe's flank: they are classed as seabed, and the run
// shrinks to the raised pieces inside them (if none is left, pieces[first] is not Raised).
void trim_open_seabed_ends(PipeSearch& search, const ColumnCentres& centres, const PieceSettings& settings,
                           std::array<ColumnClass, image::kMaxWidth>& classes, std::uint8_t& first, std::uint8_t& last) {
    if (!settings.seabed_laser_open) return;
    const auto stripe_in_rows = [&](std::uint8_t p) {
        return search.pieces[p].piece_class == PieceClass::Raised &&
               lies_in_rows(search, centres, search.pieces[p], settings.seabed_peak_rows);
    };
    while (first <= last && (search.pieces[first].piece_class != PieceClass::Raised || stripe_in_rows(first))) {
        if (stripe_in_rows(first)) set_piece_class(search, first, PieceClass::Seabed, classes);
        if (first == last) return;  // nothing raised left: pieces[first] is not Raised
        ++first;
    }
    while (last > first && (search.pieces[last].piece_class != PieceClass::Raised || stripe_in_rows(last))) {
        if (stripe_in_rows(last)) set_piece_class(search, last, PieceClass::Seabed, classes);
        --last;
    }
}

}  // namespace

void find_pipe_segment(const ColumnCentres& centres, std::uint16_t width, const triangulation::CompactSheetTable& sheet,
                       const PieceSettings& settings, PipeSearch& search, std::array<ColumnClass, image::kMaxWidth>& classes) {
    search.status = StripeStatus::NotFound;
    search.segment = PipeSegment{};
    search.seabed = SeabedLine{};
    search.columns_off_sheet = 0;
    search.pieces_behind_seabed = 0;
    search.columns_behind_seabed = 0;
    search.columns_behind_first_line = 0;
    search.piece_count = 0;
    // Each centre on the sheet: its (s', w'), if this laser's sheet images it within the depth range.
    const std::int64_t w_near = (std::int64_t{1} << 36) / settings.min_depth_mm;
    const std::int64_t w_far = (std::int64_t{1} << 36) / settings.max_depth_mm;
    std::uint16_t valid = 0;
    triangulation::SheetCursor cursor;  // neighbouring columns share a table cell
    for (std::uint16_t u = 0; u < width; ++u) {
        classes[u] = ColumnClass::None;
        search.on_sheet[u] = false;
        if (centres.state[u] != ColumnState::Valid) continue;
        triangulation::SheetCoordinates c{};
        if (triangulation::lookup_sheet(sheet, std::int32_t{u} << 8, centres.v_q8[u], c, cursor) !=
                triangulation::CompactLookupStatus::Ok ||
            c.w_q36 > w_near || c.w_q36 < w_far) {
            ++search.columns_off_sheet;
            continue;
        }
        search.on_sheet[u] = true;
        search.s[u] = c.s_q30 >> kSheetShiftS;
        search.w[u] = c.w_q36 >> kSheetShiftW;
        ++valid;
    }
    if (valid == 0) return;
    const bool split_at_rows = settings.seabed_laser_open && settings.seabed_peak_rows.top <= settings.seabed_peak_rows.bottom;
    if (!split_into_pieces(centres, width, settings, search) ||
        (split_at_rows && !split_off_seabed_row_ends(centres, settings.seabed_peak_rows, search))) {
        search.status = StripeStatus::TooFragmented;
        return;
    }
    SeabedLine own[kMaxPieces];
    for (std::uint8_t i = 0; i < search.piece_count; ++i) own[i] = piece_line(search.pieces[i]);
    search.seabed = find_seabed(search, own, settings);
    search.status = StripeStatus::NoPipe;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        PieceClass piece_class = PieceClass::Seabed;
        const bool other_stripe =
            settings.seabed_level_only &&
            ((settings.other_stripe.found && lies_on(search, piece, settings.other_stripe, settings.seabed_tolerance_mm)) ||
             (!settings.other_stripe.found && lies_in_rows(search, centres, piece, settings.seabed_peak_rows)));
        if (search.seabed.found && !other_stripe) {
            const std::int32_t height = mean_height(piece, search.seabed);
            if (behind_line(piece, own[i], search.seabed, settings.seabed_tolerance_mm)) {
                piece_class = PieceClass::BehindSeabed;
                ++search.pieces_behind_seabed;
                search.columns_behind_seabed = static_cast<std::uint16_t>(search.columns_behind_seabed + piece.columns);
            } else if (height >= 16 * std::int32_t{settings.min_pipe_height_mm}) {
                piece_class = PieceClass::Raised;
            } else if (height > 16 * std::int32_t{settings.seabed_tolerance_mm}) {
                piece_class = PieceClass::Between;
            }
        }
        set_piece_class(search, i, piece_class, classes);
    }
    search.columns_behind_first_line = search.columns_behind_seabed;
    // Widest run of consecutive raised pieces (a dropped piece between them does not break it).
    bool found = false;
    std::uint16_t best_span = 0;
    for (std::uint8_t i = 0; i < search.piece_count;) {
        if (search.pieces[i].piece_class != PieceClass::Raised) {
            ++i;
            continue;
        }
        std::uint8_t j = i, k = i;
        while (++k < search.piece_count) {
            const PieceClass next = search.pieces[k].piece_class;
            if (next == PieceClass::Raised) {
                j = k;
            } else if (next != PieceClass::BehindSeabed) {
                break;
            }
        }
        const std::uint8_t after = static_cast<std::uint8_t>(j + 1);
        trim_open_seabed_ends(search, centres, settings, classes, i, j);
        if (search.pieces[i].piece_class != PieceClass::Raised) {
            i = after;
            continue;
        }
        const auto span = static_cast<std::uint16_t>(search.pieces[j].last - search.pieces[i].first + 1);
        if (span > best_span) {
            best_span = span;
            search.segment = PipeSegment{search.pieces[i].first, search.pieces[j].last};
            found = true;
        }
        i = after;
    }
    if (!found || best_span < settings.min_pipe_columns) {
        if (!find_buried_segment(search, own, settings, classes)) return;
    } else if (at_image_edge(search.segment, width, settings.max_column_gap)) {
        retry_as_buried(search, own, settings, classes);
    }
    const PipeSegment& segment = search.segment;
    if (at_image_edge(segment, width, settings.max_column_gap)) {
        search.status = StripeStatus::PipeAtImageEdge;
    } else if (runs_out_of_region(centres, width, segment, settings.max_column_gap)) {
        search.status = StripeStatus::PipeBeyondRegion;
    } else {
        search.status = StripeStatus::PipeFound;
    }
}

bool segment_nearest_at_ends(const PipeSearch& search, const std::array<ColumnClass, image::kMaxWidth>& classes,
                             std::uint8_t min_height_mm) {
    if (!search.seabed.found) return false;
    const PipeSegment& segment = search.segment;
    std::uint16_t pipe_columns = 0;
    for (std::uint16_t u = segment.first_column; u <= segment.last_column; ++u) {
        pipe_columns = static_cast<std::uint16_t>(pipe_columns + (classes[u] == ColumnClass::Pipe && search.on_sheet[u] ? 1 : 0));
    }
    if (pipe_columns < 5) return false;
    // Heights Q4 mm (|h| < 2^16 for depths within the table's range), summed over <= 1280 columns: < 2^27.
    std::int32_t sum[3] = {0, 0, 0};
    std::int32_t n[3] = {0, 0, 0};
    std::uint16_t k = 0;
    for (std::uint16_t u = segment.first_column; u <= segment.last_column; ++u) {
        if (classes[u] != ColumnClass::Pipe || !search.on_sheet[u]) continue;
        const int fifth = 5 * k / pipe_columns;  // 0..4
        ++k;
        const int part = fifth == 0 ? 0 : (fifth == 2 ? 1 : (fifth == 4 ? 2 : -1));
        if (part < 0) continue;
        sum[part] += height_q4(search.w[u], search.seabed.at(search.s[u]));
        ++n[part];
    }
    if (n[0] == 0 || n[1] == 0 || n[2] == 0) return false;
    const std::int32_t margin = 16 * std::int32_t{min_height_mm};
    const std::int32_t middle = sum[1] / n[1];
    return sum[0] / n[0] >= middle + margin && sum[2] / n[2] >= middle + margin;
}

}  // namespace slv::stripe
