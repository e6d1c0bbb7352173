#include "slv/stripe/pipe_ends.hpp"

#include "slv/stripe/stripe_course.hpp"

namespace slv::stripe {
namespace {

std::int32_t abs32(std::int32_t a) { return a < 0 ? -a : a; }

// The walk's course: its last 5 centres (the newest within 8 + gap columns of the next one).
using History = StripeCourse<5>;

struct Candidate {
    std::int32_t v_q8 = 0;
    std::uint8_t peak = 0;
    bool faint = false;  // below min_centre_excess: the end moves, the profile gets no centre
};

// The stripe cross-section in column u within search_rows of row `row`: the local maximum of the
// 3-row sum, standing min_excess above the local background, and its gray-gravity centre with
// the background subtracted. The caller keeps every row used inside the image.
bool cross_section(const image::ImageView& image, std::int32_t u, std::int32_t row, const EndSettings& settings,
                   Candidate& out) {
    const std::uint8_t* const column = image.pixels + u;
    const std::uint32_t stride = image.stride;
    const auto at = [&](std::int32_t v) -> std::int32_t { return column[static_cast<std::uint32_t>(v) * stride]; };
    const auto sum3 = [&](std::int32_t v) { return at(v - 1) + at(v) + at(v + 1); };  // <= 765
    const std::int32_t r = settings.search_rows;
    std::int32_t best = row - r;
    std::int32_t best_sum = sum3(best);
    for (std::int32_t v = row - r + 1; v <= row + r; ++v) {
        const std::int32_t s = sum3(v);
        if (s > best_sum) {  // strictly: the upper row wins ties
            best = v;
            best_sum = s;
        }
    }
    // A maximum at the window's edge must be one of the column too, not the slope of something beyond.
    if ((best == row - r && sum3(best - 1) > best_sum) || (best == row + r && sum3(best + 1) > best_sum)) {
        return false;
    }
    const std::int32_t c = settings.centre_rows;
    const std::int32_t a = at(best - c - 3), b = at(best - c - 2), d = at(best + c + 2), e = at(best + c + 3);
    const std::int32_t background4 = a + b + d + e;  // <= 1020
    // The background's own spread (neighbouring pixels' differences, <= 510) raises the margin where
    // the image is noisy: 4 x (3-row sum - 3 x background mean) >= 4 x (min_excess + spread); all
    // terms < 2^12.
    const std::int32_t spread = abs32(a - b) + abs32(d - e);
    const std::int32_t excess = 4 * best_sum - 3 * background4;
    if (excess < 4 * (std::int32_t{settings.min_excess} + spread)) {
        return false;
    }
    out.faint = excess < 4 * (std::int32_t{settings.min_centre_excess} + spread);
    const std::int32_t background = (background4 + 2) / 4;
    const std::int32_t lo = best - c;
    std::int32_t sum_w = 0;   // <= 17 rows x 255 < 2^13
    std::int32_t sum_dw = 0;  // offsets from lo <= 16: < 2^17
    std::int32_t peak = 0;
    for (std::int32_t v = lo; v <= best + c; ++v) {
        const std::int32_t gray = at(v);
        peak = gray > peak ? gray : peak;
        if (gray > background) {
            sum_w += gray - background;
            sum_dw += (v - lo) * (gray - background);
        }
    }
    if (sum_w == 0) return false;
    // Rounded to 1/256 px from lo: sum_dw * 256 < 2^25.
    out.v_q8 = (lo << 8) + (sum_dw * 256 + sum_w / 2) / sum_w;
    out.peak = static_cast<std::uint8_t>(peak);
    return true;
}

// Seabeds open: the walk has taken more than max_row_columns level centres in a row in the seabed
// stripe's rows, up to `last`. Back from `last`, a seabed stripe's centres lie within a pixel of
// the mean of the next four towards `last` (a tilted or speckled stripe too); the first column
// off it is the flank's last, where the flank joined the stripe. Returns that column, or -1 if
// every column walked lies smoothly on the run (a shallow flank, as a wide pipe's crossing the
// seabed stripe's rows, as likely as a seabed stripe).
std::int32_t joined_seabed_stripe(const ColumnCentres& centres, int dir, std::int32_t walk_start, std::int32_t last) {
    constexpr std::int32_t kMeanColumns = 4;
    // The walk took more than max_row_columns (>= kMeanColumns) columns up to `last`.
    // A column the walk skipped (a gap) has no centre of its own: it neither counts nor is taken.
    const auto valid = [&](std::int32_t u) { return centres.state[static_cast<std::size_t>(u)] == ColumnState::Valid; };
    for (std::int32_t joined = last - dir * kMeanColumns; joined != walk_start; joined -= dir) {
        if (!valid(joined)) continue;
        std::int32_t sum = 0, n = 0;  // <= 4 rows x 2^18
        for (std::int32_t k = 1; k <= kMeanColumns; ++k) {
            if (!valid(joined + dir * k)) continue;
            sum += centres.v_q8[static_cast<std::size_t>(joined + dir * k)];
            ++n;
        }
        if (n > 0 && abs32(centres.v_q8[static_cast<std::size_t>(joined)] - sum / n) > 256) return joined;
    }
    return -1;
}

// The walk followed a seabed stripe from the column after `joined` to `last`: the end goes back to
// `joined` and those columns are given back to the seabed. If, beyond `joined`, the flank's curve
// as it was where the level run began (`course`) goes on in a cross-section that is not the seabed
// stripe's (more than 3 rows off it), the flank runs on past the seabed stripe and its end is not
// seen there (OffCurve); otherwise the pipe ends where it joined it (SeabedStripe).
PipeEndStop back_to_seabed_stripe(const image::ImageView& image, RowRange region, const EndSettings& settings, PipeSearch& search,
                                  ColumnCentres& centres, std::array<ColumnClass, image::kMaxWidth>& classes, int dir,
                                  std::int32_t walk_start, std::int32_t joined, std::int32_t last, const History& course,
                                  std::uint8_t& added) {
    for (std::int32_t c = joined + dir; c != last + dir; c += dir) {
        const auto cc = static_cast<std::size_t>(c);
        classes[cc] = centres.state[cc] == ColumnState::Valid && search.on_sheet[cc] ? ColumnClass::Seabed : ColumnClass::None;
    }
    if (dir < 0) {
        search.segment.first_column = static_cast<std::uint16_t>(joined);
    } else {
        search.segment.last_column = static_cast<std::uint16_t>(joined);
    }
    added = static_cast<std::uint8_t>((joined - walk_start) * dir);  // <= the columns walked
    constexpr std::int32_t kProbeColumns = 4;
    const std::int32_t reach = std::int32_t{settings.search_rows} + settings.centre_rows + 4;
    for (std::int32_t k = 1; k <= kProbeColumns; ++k) {
        const std::int32_t u = joined + dir * k;
        if (u < 0 || u >= image.width) break;
        const std::int32_t predicted = course.predict(u);
        const std::int32_t row = (predicted + 128) >> 8;
        if (row - reach < region.top || row + reach > region.bottom) break;
        Candidate found;
        if (!cross_section(image, u, row, settings, found) || abs32(found.v_q8 - predicted) > settings.max_offset_q8) continue;
        const auto cu = static_cast<std::size_t>(u);
        const bool seabed_stripe = centres.state[cu] == ColumnState::Valid && abs32(centres.v_q8[cu] - found.v_q8) <= 3 * 256;
        if (!seabed_stripe) return PipeEndStop::OffCurve;
    }
    return PipeEndStop::SeabedStripe;
}

// Walks from one end of the segment (dir -1: from first_column leftwards, +1: from last_column
// rightwards) and returns why it stopped; `added` is how many columns the end moved (columns taken
// and the gaps between them).
PipeEndStop walk(const image::ImageView& image, RowRange region, const triangulation::CompactSheetTable& sheet,
                 const EndSettings& settings, PipeSearch& search, ColumnCentres& centres,
                 std::array<ColumnClass, image::kMaxWidth>& classes, int dir, std::uint8_t& added) {
    added = 0;
    const std::int32_t end = dir < 0 ? search.segment.first_column : search.segment.last_column;
    // The newest centres: the end column and the pipe columns just inside it (within 8 columns).
    History history;
    for (std::int32_t k = 8; k >= 1; --k) {
        const std::int32_t u = end - dir * k;
        if (u >= 0 && u < image.width && classes[static_cast<std::size_t>(u)] == ColumnClass::Pipe) {
            history.push(u, centres.v_q8[static_cast<std::size_t>(u)]);
        }
    }
    history.push(end, centres.v_q8[static_cast<std::size_t>(end)]);

    const std::int64_t w_near = (std::int64_t{1} << 36) / settings.min_depth_mm;
    const std::int64_t w_far = (std::int64_t{1} << 36) / settings.max_depth_mm;
    // Rows a search touches on either side of the extrapolated row.
    const std::int32_t reach = std::int32_t{settings.search_rows} + settings.centre_rows + 4;
    // A column that fails is skipped if the next one (up to max_gap) continues the curve: speckle
    // can break a dim cross-section in one column. The first failure is the reason to stop.
    PipeEndStop failure = PipeEndStop::NotRun;
    int gap = 0;
    int on_line = 0;  // seabed_open: consecutive columns on the seabed line, skipped
    int foot = 0;     // columns taken below the seabed tolerance (the flank's foot)
    std::int32_t last_taken = end;
    // Seabeds open: the run of columns taken in a row in the seabed stripe's rows that stay level
    // (within 1.5 px of the run's first centre: a seabed stripe, not a flank), and the walk's
    // course before it.
    constexpr std::int32_t kLevelQ8 = 384;
    bool watch_rows = settings.seabed_open && settings.seabed_rows.top <= settings.seabed_rows.bottom;
    int level_run = 0;
    std::int32_t run_first_v_q8 = 0;
    History before_run = history;
    const std::int32_t max_columns = settings.seabed_open ? settings.max_open_columns : settings.max_columns;
    for (std::int32_t step = 1;; ++step) {
        const std::int32_t u = end + dir * step;
        if (u < 0 || u >= image.width) return failure != PipeEndStop::NotRun ? failure : PipeEndStop::ImageEdge;
        const auto cu = static_cast<std::size_t>(u);
        if (classes[cu] == ColumnClass::Pipe) return failure != PipeEndStop::NotRun ? failure : PipeEndStop::PipeColumn;
        const std::int32_t predicted = history.predict(u);
        const std::int32_t row = (predicted + 128) >> 8;
        if (row - reach < region.top || row + reach > region.bottom) {
            return failure != PipeEndStop::NotRun ? failure : PipeEndStop::RegionEdge;
        }
        // A centre the column already has (on the seabed's pieces: the pipe's lower flank, classed
        // with the seabed) is taken as it is if it lies on the curve; otherwise the column is searched.
        Candidate found;
        PipeEndStop stop = PipeEndStop::NotRun;
        const bool has_centre = centres.state[cu] == ColumnState::Valid && search.on_sheet[cu] &&
                                abs32(centres.v_q8[cu] - predicted) <= settings.max_offset_q8;
        if (has_centre) {
            found.v_q8 = centres.v_q8[cu];
            found.peak = centres.peak[cu];
        } else if (!cross_section(image, u, row, settings, found) ||
                   (found.faint && abs32(found.v_q8 - predicted) > settings.max_faint_offset_q8)) {
            stop = PipeEndStop::Faded;  // nothing, or a faint peak off the curve: noise
        } else if (abs32(found.v_q8 - predicted) > settings.max_offset_q8) {
            stop = PipeEndStop::OffCurve;
        }
        if (stop != PipeEndStop::NotRun) {
            if (failure == PipeEndStop::NotRun) failure = stop;
            if (++gap > settings.max_gap) return failure;
            continue;
        }
        triangulation::SheetCoordinates c{};
        if (triangulation::lookup_sheet(sheet, u << 8, found.v_q8, c) != triangulation::CompactLookupStatus::Ok ||
            c.w_q36 > w_near || c.w_q36 < w_far) {
            return failure != PipeEndStop::NotRun ? failure : PipeEndStop::OffSheet;
        }
        const std::int32_t s = c.s_q30 >> kSheetShiftS;
        const std::int32_t w = c.w_q36 >> kSheetShiftW;
        if (search.seabed.found) {
            // Q4 mm: |height| < 2^20 within the depth range.
            const std::int32_t height = height_q4(w, search.seabed.at(s));
            const std::int32_t tolerance = 16 * std::int32_t{settings.seabed_tolerance_mm};
            if (!settings.seabed_open && height < tolerance &&
                (height < std::int32_t{settings.foot_height_q4} || ++foot > settings.max_foot_columns)) {
                return failure != PipeEndStop::NotRun ? failure : PipeEndStop::Seabed;
            }
            if (settings.seabed_open && height < tolerance && height > -tolerance) {
                // On the line: the pipe meets this seabed, or its flank crosses the other laser's
                // seabed line on the way to its own seabed behind it.
                if (++on_line > settings.max_line_columns) return failure != PipeEndStop::NotRun ? failure : PipeEndStop::Seabed;
                continue;
            }
        }
        on_line = 0;
        if (step > max_columns) return PipeEndStop::Limit;
        const std::int32_t found_row = found.v_q8 >> 8;
        const bool in_rows = watch_rows && found_row >= settings.seabed_rows.top && found_row <= settings.seabed_rows.bottom;
        if (in_rows && (level_run == 0 || abs32(found.v_q8 - run_first_v_q8) > kLevelQ8)) {
            level_run = 0;
            run_first_v_q8 = found.v_q8;
            before_run = history;
        }
        // Taken: the column joins the pipe segment.
        if (centres.state[cu] == ColumnState::Valid && !search.on_sheet[cu] && search.columns_off_sheet > 0) {
            --search.columns_off_sheet;  // counted off the sheet before: now on it
        }
        centres.state[cu] = ColumnState::Valid;
        centres.v_q8[cu] = found.v_q8;
        centres.peak[cu] = found.peak;
        search.on_sheet[cu] = true;
        search.s[cu] = s;
        search.w[cu] = w;
        classes[cu] = found.faint ? ColumnClass::None : ColumnClass::Pipe;
        // The column just inside a faint one is the one the stripe left at min_centre_excess: as
        // the walk's last column there, it would have been dropped (mixed with what lies beyond).
        if (found.faint) classes[static_cast<std::size_t>(last_taken)] = ColumnClass::None;
        last_taken = u;
        if (dir < 0) {
            search.segment.first_column = static_cast<std::uint16_t>(u);
        } else {
            search.segment.last_column = static_cast<std::uint16_t>(u);
        }
        added = static_cast<std::uint8_t>(step);  // <= max_columns + max_gap: the end moved by `step`
        history.push(u, found.v_q8);
        failure = PipeEndStop::NotRun;
        gap = 0;
        level_run = in_rows ? level_run + 1 : 0;
        if (level_run > settings.max_row_columns) {
            const std::int32_t joined = joined_seabed_stripe(centres, dir, end, u);
            if (joined >= 0) {
                return back_to_seabed_stripe(image, region, settings, search, centres, classes, dir, end, joined, u, before_run, added);
            }
            watch_rows = false;  // a shallow flank: walked on as before
            level_run = 0;
        }
    }
}

}  // namespace

void extend_pipe_ends(const image::ImageView& image, RowRange region, const triangulation::CompactSheetTable& sheet,
                      const EndSettings& settings, PipeSearch& search, ColumnCentres& centres,
                      std::array<ColumnClass, image::kMaxWidth>& classes, PipeEnds& ends) {
    ends = PipeEnds{};
    ends.stop[0] = walk(image, region, sheet, settings, search, centres, classes, -1, ends.added[0]);
    ends.stop[1] = walk(image, region, sheet, settings, search, centres, classes, +1, ends.added[1]);
}

}  // namespace slv::stripe
