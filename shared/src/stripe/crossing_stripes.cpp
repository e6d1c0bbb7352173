#include "slv/stripe/crossing_stripes.hpp"

#include "slv/stripe/pipe_cross_section.hpp"
#include "slv/stripe/stripe_course.hpp"

namespace slv::stripe {
namespace {

std::int32_t abs32(std::int32_t a) { return a < 0 ? -a : a; }

// Each stripe's course: its last 6 rows, extrapolated through the columns where the two stripes
// are one cross-section (at most max_short_merge + max_gap < 2^9 columns without a new row).
using Course = StripeCourse<6>;

struct Peak {
    std::int32_t row = 0;
    std::int32_t excess = 0;  // 3-row sum less 3 x the window's darkest pixel, <= 765
};

constexpr int kMaxWindow = 256;  // rows a column search covers at most

// The two strongest local maxima of the 3-row sum in rows [lo, hi] of column u (clamped to the
// band, whose rows +-1 lie in the image) that stand min_excess over the window's darkest pixel.
// Returns how many (0..2), the stronger first.
int column_peaks(const image::ImageView& image, int u, int lo, int hi, const CrossingSettings& s, Peak out[2]) {
    lo = lo < s.band.top + 1 ? s.band.top + 1 : lo;
    hi = hi > s.band.bottom - 1 ? s.band.bottom - 1 : hi;
    if (hi - lo + 3 > kMaxWindow) hi = lo + kMaxWindow - 3;
    if (lo > hi) return 0;
    // The column read once, by pointer (down a column every read was a multiply, and each pixel
    // was read four times): e[0 .. n + 1] are rows first - 1 .. last + 1, where a row outside the
    // band repeats its neighbour inside (the 3-row sum's edge rule); darkest over first .. last.
    const int first = lo - 1, last = hi + 1;  // the rows of sum3, inside the band
    const int n = last - first + 1;
    std::uint8_t e[kMaxWindow + 2];
    const std::uint8_t* column = image.pixels + static_cast<std::uint32_t>(first) * image.stride + u;
    std::int32_t darkest = 255;
    for (int i = 1; i <= n; ++i, column += image.stride) {
        e[i] = *column;
        darkest = e[i] < darkest ? e[i] : darkest;
    }
    e[0] = first > s.band.top ? image.row(static_cast<std::uint16_t>(first - 1))[u] : e[1];
    e[n + 1] = last < s.band.bottom ? image.row(static_cast<std::uint16_t>(last + 1))[u] : e[n];
    std::int32_t sum3[kMaxWindow];  // rows lo - 1 .. hi + 1; each <= 765
    std::int32_t window = std::int32_t{e[0]} + e[1] + e[2];
    for (int i = 0;; ++i) {
        sum3[i] = window;
        if (i + 1 == n) break;
        window += std::int32_t{e[i + 3]} - e[i];
    }
    int found = 0;
    for (int i = 1; i + 1 < n; ++i) {
        if (sum3[i] <= sum3[i - 1] || sum3[i] < sum3[i + 1]) continue;  // strictly above the upper neighbour
        const Peak p{lo - 1 + i, sum3[i] - 3 * darkest};
        if (p.excess < 3 * std::int32_t{s.min_excess}) continue;
        if (found < 2) {
            out[found++] = p;
        } else if (p.excess > out[1].excess) {
            out[1] = p;
        }
        if (found == 2 && out[1].excess > out[0].excess) {
            const Peak t = out[0];
            out[0] = out[1];
            out[1] = t;
        }
    }
    return found;
}

// The gray-gravity centre (Q8) of rows [row - c, row + c] of column u with the darkest of them
// subtracted, and its brightest value; false if nothing stands above that.
bool centre_of(const image::ImageView& image, int u, int row, const CrossingSettings& s, std::int32_t& v_q8, std::uint8_t& peak) {
    const int c = s.centre_rows > 8 ? 8 : s.centre_rows;
    const int lo = row - c < s.band.top ? s.band.top : row - c;
    const int hi = row + c > s.band.bottom ? s.band.bottom : row + c;
    const std::uint8_t* const column = image.pixels + u;
    std::int32_t darkest = 255, brightest = 0;
    for (int v = lo; v <= hi; ++v) {
        const std::int32_t g = column[static_cast<std::uint32_t>(v) * image.stride];
        darkest = g < darkest ? g : darkest;
        brightest = g > brightest ? g : brightest;
    }
    std::int32_t sum_w = 0, sum_dw = 0;  // <= 2 centre_rows + 1 (< 2^9) rows x 255 < 2^17; offsets < 2^9: < 2^26
    for (int v = lo; v <= hi; ++v) {
        const std::int32_t g = column[static_cast<std::uint32_t>(v) * image.stride] - darkest;
        sum_w += g;
        sum_dw += (v - lo) * g;
    }
    if (sum_w == 0) return false;
    v_q8 = (lo << 8) + (sum_dw * 256 + sum_w / 2) / sum_w;  // centre_rows <= 8 (the caller's): sum_dw * 256 < 2^24
    peak = static_cast<std::uint8_t>(brightest);
    return true;
}

struct Follow {
    Course course[2];
    bool alive[2] = {true, true};
    int gap[2] = {0, 0};
    int since[2] = {0, 0};  // columns since each was last seen: its extrapolation's uncertainty grows
    int merged_run = 0;
    int entry_upper = 0;  // the track that was higher in the image when the merge began
    int apart_run = 0;    // while merged: consecutive columns with two cross-sections apart
};

// Columns two cross-sections must lie apart in before a merge ends: speckle splits the one
// cross-section for a few columns, and each false parting would be one more merge to decide (at 3
// the noisy envelope frame altitude #39 had three, two ways of parting them fitting).
constexpr int kPartedColumns = 6;

// Rows a stripe may lie off its extrapolated row: search_rows, and a row more for every third
// column it was not seen (a flank's curve bends away from the straight line over a merge).
int tolerance(const CrossingSettings& s, int since) {
    const int grown = since / 3;
    return int{s.search_rows} + (grown < 8 ? grown : 8);
}

// Gives track k column u's cross-section at `row`; `other_row` is the other stripe's row there (or
// far away): nearer than 2 centre_rows + 2 the two mix, and the column gets no centre.
void take(const image::ImageView& image, const CrossingSettings& s, CrossingTrack& track, Course& course, int u, int row, int other_row) {
    std::int32_t v_q8 = row << 8;
    std::uint8_t peak = 0;
    const bool apart = abs32(row - other_row) >= 2 * std::int32_t{s.centre_rows} + 2;
    if (apart && centre_of(image, u, row, s, v_q8, peak)) {
        track.v_q8[static_cast<std::size_t>(u)] = v_q8;
        track.peak[static_cast<std::size_t>(u)] = peak > 0 ? peak : 1;
        ++track.centres;  // <= 1280
    } else {
        v_q8 = row << 8;
    }
    course.push(u, v_q8);
    if (!track.found) {
        track.found = true;
        track.first = track.last = static_cast<std::uint16_t>(u);
    }
    track.first = static_cast<std::uint16_t>(u < track.first ? u : track.first);
    track.last = static_cast<std::uint16_t>(u > track.last ? u : track.last);
}

// Follows both stripes from the start column in direction dir; false if they stay one
// cross-section too long.
bool follow(const image::ImageView& image, const CrossingSettings& s, Follow f, int dir, CrossingStripes& out) {
    const int far = 0x7FFF;
    for (int u = out.start_column + dir; u >= 0 && u < image.width && (f.alive[0] || f.alive[1]); u += dir) {
        int row[2] = {far, far};
        for (int k = 0; k < 2; ++k) {
            if (f.alive[k]) row[k] = (f.course[k].predict(u) + 128) >> 8;
        }
        const int tol[2] = {tolerance(s, f.since[0]), tolerance(s, f.since[1])};
        bool got[2] = {false, false};
        int seen[2] = {far, far};
        bool merged = false;
        int merged_row = 0;
        const bool both = f.alive[0] && f.alive[1];
        const bool merging = f.merged_run > 0;
        if (both && (merging || abs32(row[0] - row[1]) <= tol[0] + tol[1] + s.merge_rows)) {
            const int top = row[0] <= row[1] ? 0 : 1;  // the track predicted higher in the image
            // While merged, wide enough to see the other stripe part from the one cross-section.
            const int reach = merging ? int{s.search_rows} + s.merge_rows + 2 : 0;
            Peak p[2];
            const int n = column_peaks(image, u, row[top] - tol[top] - reach, row[1 - top] + tol[1 - top] + reach, s, p);
            const bool two_apart = n == 2 && abs32(p[0].row - p[1].row) >= s.merge_rows;
            f.apart_run = merging && two_apart ? f.apart_run + 1 : 0;
            if (two_apart && merging && f.apart_run < kPartedColumns) {
                merged = true;  // not yet parted for good
                merged_row = p[0].row;
            } else if (two_apart) {
                // Two apart. After a merge they are taken in the order they met, and the merge is
                // noted: whether they crossed over in it is for their shapes to tell
                // (flip_after_merges).
                const int upper = merging ? f.entry_upper : top;
                const int lower = 1 - upper;
                if (merging) {
                    if (out.merges == kMaxMerges) return false;
                    out.merge_column[out.merges] = static_cast<std::uint16_t>(u);
                    out.merge_dir[out.merges] = static_cast<std::int8_t>(dir);
                    ++out.merges;
                }
                const int hi = p[0].row < p[1].row ? 0 : 1;
                const int slack = merging ? reach : 1;
                if (abs32(p[hi].row - row[upper]) <= tol[upper] + slack) {
                    got[upper] = true;
                    seen[upper] = p[hi].row;
                }
                if (abs32(p[1 - hi].row - row[lower]) <= tol[lower] + slack) {
                    got[lower] = true;
                    seen[lower] = p[1 - hi].row;
                }
            } else if (n >= 1 && (merging || (abs32(row[0] - row[1]) <= s.merge_rows && abs32(p[0].row - row[0]) <= tol[0] &&
                                              abs32(p[0].row - row[1]) <= tol[1]))) {
                merged = true;  // one cross-section where both are: neither gets it
                merged_row = p[0].row;
            } else if (n >= 1) {
                const int k = abs32(p[0].row - row[0]) <= abs32(p[0].row - row[1]) ? 0 : 1;
                if (abs32(p[0].row - row[k]) <= tol[k]) {
                    got[k] = true;
                    seen[k] = p[0].row;
                }
            }
        } else {
            for (int k = 0; k < 2; ++k) {
                if (!f.alive[k]) continue;
                Peak p[2];
                if (column_peaks(image, u, row[k] - tol[k], row[k] + tol[k], s, p) > 0) {
                    got[k] = true;
                    seen[k] = p[0].row;
                }
            }
        }
        if (merged) {
            ++out.merged_columns;  // <= 1280
            if (f.merged_run == 0) {
                f.entry_upper = f.course[0].v_q8[f.course[0].count - 1] <= f.course[1].v_q8[f.course[1].count - 1] ? 0 : 1;
            }
            if (++f.merged_run > s.max_merged) return false;
            if (f.merged_run > s.max_short_merge) {
                // A long merge: both ride on the one cross-section.
                f.course[0].push(u, merged_row << 8);
                f.course[1].push(u, merged_row << 8);
                f.since[0] = f.since[1] = 0;
            } else {
                ++f.since[0];
                ++f.since[1];
            }
            continue;
        }
        if (merging && !got[0] && !got[1]) {
            // The one cross-section faded: both stripes end there.
            f.alive[0] = f.alive[1] = false;
            break;
        }
        f.merged_run = 0;
        for (int k = 0; k < 2; ++k) {
            if (!f.alive[k]) continue;
            if (got[k]) {
                f.gap[k] = 0;
                f.since[k] = 0;
                take(image, s, out.tracks[static_cast<std::size_t>(k)], f.course[k], u, seen[k], got[1 - k] ? seen[1 - k] : row[1 - k]);
            } else if (++f.gap[k] > s.max_gap) {
                f.alive[k] = false;
            } else {
                ++f.since[k];
            }
        }
    }
    return true;
}

}  // namespace

bool follow_crossing_stripes(const image::ImageView& image, const CrossingSettings& settings, CrossingStripes& out) {
    out = CrossingStripes{};
    if (!image.is_valid() || settings.band.top + 2 > settings.band.bottom || settings.band.bottom + 1 >= image.height ||
        settings.band.top == 0) {
        return false;
    }
    // The start: the column nearest the footprints, on either side, where two cross-sections lie
    // apart (the flanks, before the stripes meet).
    const int apart = 2 * settings.centre_rows + 2;
    int start = -1;
    Peak first[2];
    for (int k = 1; k <= settings.start_search && start < 0; ++k) {
        for (const int u : {int{settings.first_column} - k, int{settings.last_column} + k}) {
            if (u < 0 || u >= image.width || start >= 0) continue;
            if (column_peaks(image, u, settings.band.top, settings.band.bottom, settings, first) == 2 &&
                abs32(first[0].row - first[1].row) >= apart) {
                start = u;
            }
        }
    }
    if (start < 0) return false;
    out.start_column = static_cast<std::uint16_t>(start);
    const int hi = first[0].row < first[1].row ? 0 : 1;
    Follow f;
    take(image, settings, out.tracks[0], f.course[0], start, first[hi].row, first[1 - hi].row);
    take(image, settings, out.tracks[1], f.course[1], start, first[1 - hi].row, first[hi].row);
    return follow(image, settings, f, -1, out) && follow(image, settings, f, +1, out);
}

void flip_after_merges(CrossingStripes& stripes, unsigned mask) {
    for (std::uint8_t m = 0; m < stripes.merges; ++m) {
        if (((mask >> m) & 1U) == 0) continue;
        const int dir = stripes.merge_dir[m];
        CrossingTrack& a = stripes.tracks[0];
        CrossingTrack& b = stripes.tracks[1];
        for (int u = stripes.merge_column[m]; u >= 0 && u < static_cast<int>(image::kMaxWidth); u += dir) {
            const auto c = static_cast<std::size_t>(u);
            const std::int32_t v = a.v_q8[c];
            const std::uint8_t p = a.peak[c];
            a.v_q8[c] = b.v_q8[c];
            a.peak[c] = b.peak[c];
            b.v_q8[c] = v;
            b.peak[c] = p;
        }
    }
    // Both scan the columns either was followed in.
    CrossingTrack& a = stripes.tracks[0];
    CrossingTrack& b = stripes.tracks[1];
    const std::uint16_t first = a.first < b.first ? a.first : b.first;
    const std::uint16_t last = a.last > b.last ? a.last : b.last;
    a.first = b.first = first;
    a.last = b.last = last;
}

bool track_is_pipe(const CrossingTrack& track, const triangulation::CompactSheetTable& sheet, std::int32_t min_bulge_q8,
                   std::int32_t tolerance_mm) {
    if (!track.found || track.centres == 0 || tolerance_mm < 0 || tolerance_mm > 255) return false;
    // Depth along the track as w = 2^36 / z (nearer: larger), every 8th centre column; the
    // tolerance as a w difference: w^2 tolerance / 2^36 (w < 2^31 for z > 32 mm; w^2 < 2^62).
    constexpr int kMaxSamples = image::kMaxWidth / 8 + 1;
    std::int32_t w[kMaxSamples];
    int n = 0;
    StripeArc arc;
    arc.found = true;
    for (std::uint32_t u = track.first; u <= track.last; ++u) {
        if (track.peak[u] == 0) continue;
        const ArcPixel px{static_cast<std::uint16_t>(u), static_cast<std::uint16_t>((track.v_q8[u] + 128) >> 8)};
        if (arc.samples == 0) arc.end[0] = arc.extreme[0] = arc.extreme[1] = px;
        arc.end[1] = px;
        if (px.v < arc.extreme[0].v) arc.extreme[0] = px;
        if (px.v > arc.extreme[1].v) arc.extreme[1] = px;
        ++arc.samples;
        if (((u - track.first) & 7U) != 0 || n == kMaxSamples) continue;
        triangulation::SheetCoordinates c{};
        if (triangulation::lookup_sheet(sheet, static_cast<std::int32_t>(u) << 8, track.v_q8[u], c) !=
            triangulation::CompactLookupStatus::Ok) {
            return false;  // this sheet is not imaged there: not this laser's stripe
        }
        w[n++] = c.w_q36;
    }
    if (n < 3 || arc_bulge_q8(arc, sheet) < min_bulge_q8) return false;
    int nearest = 0;
    for (int i = 1; i < n; ++i) nearest = w[i] > w[nearest] ? i : nearest;
    if (nearest == 0 || nearest == n - 1) return false;
    // (w / 2^8)^2 < 2^46, times tolerance_mm < 2^8: < 2^54.
    const auto slack = [&](std::int32_t at) {
        const std::int64_t a = at >> 8;
        return static_cast<std::int32_t>((a * a * tolerance_mm) >> 20);
    };
    // From each end towards the nearest point the surface comes nearer: w never falls back below
    // the largest w so far by more than the tolerance.
    std::int32_t best = w[0];
    for (int i = 1; i <= nearest; ++i) {
        if (w[i] < best - slack(best)) return false;
        best = w[i] > best ? w[i] : best;
    }
    best = w[n - 1];
    for (int i = n - 2; i >= nearest; --i) {
        if (w[i] < best - slack(best)) return false;
        best = w[i] > best ? w[i] : best;
    }
    return true;
}

}  // namespace slv::stripe
