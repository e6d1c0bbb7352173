#include "slv/stripe/stripe_regions.hpp"

#include "slv/stripe/pipe_cross_section.hpp"

namespace slv::stripe {
namespace {

constexpr std::int8_t kNone = -1;
constexpr std::int8_t kBoth = 2;  // the seabed peak of both lasers (their sheets cross at its depth)

// Depth of every peak on each laser's sheet, -1 where that sheet cannot be imaged at the peak's
// row. A row peak sums a whole row; its depth is taken at the middle column, or at a quarter of
// the width where the sheet does not reach the middle.
struct PeakDepths {
    std::int32_t mm[2][kMaxRowPeaks];
};

PeakDepths peak_depths(const RowPeak* peaks, std::uint8_t count, const ExtractionSettings& s, const SheetGeometry& g) {
    PeakDepths d{};
    const std::int32_t columns[3] = {std::int32_t{s.image_width} / 2, std::int32_t{s.image_width} / 4,
                                     std::int32_t{s.image_width} * 3 / 4};
    for (int laser = 0; laser < 2; ++laser) {
        for (std::uint8_t p = 0; p < count; ++p) {
            d.mm[laser][p] = -1;
            for (const std::int32_t u : columns) {
                d.mm[laser][p] = sheet_depth_mm(g, s, laser, u << 8, std::int32_t{peaks[p].row} << 8);
                if (d.mm[laser][p] >= 0) break;
            }
        }
    }
    return d;
}

struct Hypothesis {
    std::int8_t seabed[2] = {kNone, kNone};  // peak index per laser
    std::array<std::int8_t, kMaxRowPeaks> laser_of_peak{};
    std::int64_t score = 0;  // summed depths of the explained peaks less those behind, |score| < 8 * 2^25
    std::uint8_t contested = 0;
    bool valid = false;
    // Both lasers have a seabed, or the one that has it is nearer than both stripes can be seen: an
    // incomplete hypothesis leaves out a stripe that should be in the image.
    bool complete = false;
    // Rows cannot separate the two lasers' stripes: both lasers' seabed is the same peak (a
    // converging sensor's seabed at the sheets' crossing), or their peaks interleave in rows (a
    // pipe in front of the crossing on a seabed behind it: the stripes cross in the image). Such a
    // reading is never used, only weighed against the others, so that the mirror reading beside it
    // cannot win unchallenged.
    bool inseparable = false;
    // Inseparable only because one peak is both lasers' seabed, and each laser's other peaks lie on
    // its own side of it: rows still part the raised peaks (attribute_peaks may take the reading
    // with the seabed left open).
    bool shared_seabed_only = false;
    // Inseparable only because ways of sharing out its contested peaks that interleave the lasers'
    // rows give one of them to the other laser near the crossing (crossing_ways, bit m: way m of
    // the open peaks; peak open[i] goes to laser bit i of m). The pipes' cross-sections may still
    // tell those ways from the one taken (attribute_peaks).
    std::uint16_t crossing_ways = 0;
    std::uint8_t open_count = 0;
    std::uint8_t open[4] = {};
    bool crossing_ways_only = false;
};

std::int32_t distance(std::int32_t a, std::int32_t b) { return a > b ? a - b : b - a; }

// Number of runs of consecutive peaks (in row order, skipping peaks of no laser) that each laser's
// peaks fall into: 1 each where the rows separate the lasers.
void row_runs(const std::array<std::int8_t, kMaxRowPeaks>& owner, std::uint8_t count, int runs[2]) {
    runs[0] = runs[1] = 0;
    std::int8_t previous = kNone;
    for (std::uint8_t p = 0; p < count; ++p) {
        const std::int8_t laser = owner[p];
        if (laser == kNone || laser == kBoth) continue;
        if (laser != previous) ++runs[laser];
        previous = laser;
    }
}

// True if each laser's peaks fall into at most max_runs runs: 1, the lasers' peaks occupy separate
// row intervals (peaks are sorted by row); kMaxRegionBands, each laser's region can be its bands.
bool runs_at_most(const std::array<std::int8_t, kMaxRowPeaks>& owner, std::uint8_t count, int max_runs) {
    int runs[2];
    row_runs(owner, count, runs);
    return runs[0] <= max_runs && runs[1] <= max_runs;
}

// True if no laser has two peaks on the same columns (its sheet meets the scene once a column).
bool footprints_distinct(const std::array<std::int8_t, kMaxRowPeaks>& owner, std::uint8_t count, const PeakFootprints& footprints) {
    for (std::uint8_t p = 0; p < count; ++p) {
        for (std::uint8_t q = 0; q < p; ++q) {
            if (owner[p] != kNone && owner[p] != kBoth && owner[q] == owner[p] && footprints_overlap(footprints, p, q)) return false;
        }
    }
    return true;
}

Hypothesis evaluate(std::int8_t a, std::int8_t b, const RowPeak* peaks, std::uint8_t count, const PeakDepths& d,
                    const PeakFootprints& footprints, const ExtractionSettings& s) {
    Hypothesis h;
    h.seabed[0] = a;
    h.seabed[1] = b;
    if (a == kNone && b == kNone) return h;
    if ((a != kNone && d.mm[0][a] < 0) || (b != kNone && d.mm[1][b] < 0)) return h;
    if (a != kNone && b != kNone && distance(d.mm[0][a], d.mm[1][b]) > s.max_seabed_step_mm) return h;
    // One peak is both seabeds only where both sheets put it at the same depth: their crossing.
    if (a == b && distance(d.mm[0][a], d.mm[1][b]) >= 2 * std::int32_t{s.min_pipe_height_mm}) return h;
    bool claims[kMaxRowPeaks][2] = {};
    for (std::uint8_t p = 0; p < count; ++p) {
        h.laser_of_peak[p] = kNone;
        if (p == a || p == b) {
            h.laser_of_peak[p] = a == b ? kBoth : (p == a ? 0 : 1);
            h.score += peaks[p].depth;
            continue;
        }
        // Laser l claims a peak that is raised above its seabed, or level with it (a sloping seabed
        // stripe crosses rows and makes several peaks), and whose columns are not its seabed's.
        bool behind_all = true;  // behind the seabed of every laser that could image it
        for (int laser = 0; laser < 2; ++laser) {
            const std::int8_t seabed = h.seabed[laser];
            if (d.mm[laser][p] < 0) continue;
            if (seabed == kNone) {
                behind_all = false;  // it could be this laser's seabed
                continue;
            }
            const std::int32_t height = d.mm[laser][seabed] - d.mm[laser][p];
            const bool raised = height >= s.min_pipe_height_mm && height <= s.max_pipe_height_mm;
            const bool level = distance(height, 0) < s.min_pipe_height_mm;
            const auto seabed_peak = static_cast<std::uint8_t>(seabed);
            // A raised surface lies between columns of its seabed, never around them (the mirror
            // reading of a converging sensor: seabed and pipe swapped).
            claims[p][laser] = ((raised && !footprint_encloses(footprints, p, seabed_peak)) || level) &&
                               !footprints_overlap(footprints, p, seabed_peak);
            behind_all = behind_all && height < -2 * std::int32_t{s.min_pipe_height_mm};
        }
        if (claims[p][0] != claims[p][1]) {
            h.laser_of_peak[p] = claims[p][0] ? 0 : 1;
            h.score += peaks[p].depth;
        } else if (!claims[p][0] && behind_all) {
            // A seabed has nothing behind it: a peak no laser explains and that lies behind the
            // seabeds counts against them (a pipe top taken for the seabed leaves the seabed behind).
            h.score -= peaks[p].depth;
        }
    }
    // A peak both lasers claim goes to the one whose other peaks leave its columns free.
    for (std::uint8_t p = 0; p < count; ++p) {
        if (!claims[p][0] || !claims[p][1]) continue;
        bool free[2] = {true, true};
        for (std::uint8_t q = 0; q < count; ++q) {
            const std::int8_t owner = h.laser_of_peak[q];
            if (q != p && owner != kNone && footprints_overlap(footprints, p, q)) {
                if (owner == kBoth) {
                    free[0] = free[1] = false;
                } else {
                    free[owner] = false;
                }
            }
        }
        if (free[0] != free[1]) {
            h.laser_of_peak[p] = free[0] ? 0 : 1;
            h.score += peaks[p].depth;
        }
    }
    // Peaks still claimed by both: of the ways to share them out, keep those where no laser has two
    // peaks on the same columns and the lasers' rows do not interleave; a peak every such way gives
    // to one laser is that laser's. A way whose rows interleave is as real (stripes that cross in
    // the image), only not separable by rows: if one gives a peak to the other laser, the reading
    // is inseparable. Up to kMaxJointPeaks are shared out jointly (16 ways).
    constexpr int kMaxJointPeaks = 4;
    std::uint8_t open[kMaxJointPeaks];
    int open_count = 0;
    for (std::uint8_t p = 0; p < count; ++p) {
        if (!claims[p][0] || !claims[p][1] || h.laser_of_peak[p] != kNone) continue;
        if (open_count == kMaxJointPeaks) {
            ++h.contested;
            continue;
        }
        open[open_count++] = p;
    }
    int agreed[kMaxJointPeaks];  // -1: no valid way yet; 0/1: every valid way so far agrees; 2: they differ
    for (int i = 0; i < open_count; ++i) agreed[i] = -1;
    std::uint32_t interleaved = 0;  // bit m: way m is valid but its rows interleave
    for (int mask = 0; mask < (1 << open_count); ++mask) {
        std::array<std::int8_t, kMaxRowPeaks> owner = h.laser_of_peak;
        for (int i = 0; i < open_count; ++i) owner[open[i]] = static_cast<std::int8_t>((mask >> i) & 1);
        if (!footprints_distinct(owner, count, footprints)) continue;
        if (!runs_at_most(owner, count, 1)) {
            interleaved |= 1U << mask;
            continue;
        }
        for (int i = 0; i < open_count; ++i) {
            const int laser = (mask >> i) & 1;
            agreed[i] = agreed[i] < 0 ? laser : (agreed[i] == laser ? laser : 2);
        }
    }
    // An interleaved way that gives an agreed peak to the other laser, where both sheets put that
    // peak at nearly one depth (either laser could light that surface: near the sheets' crossing).
    bool crossing_way = false;
    for (int mask = 0; mask < (1 << open_count); ++mask) {
        if (((interleaved >> mask) & 1U) == 0) continue;
        for (int i = 0; i < open_count; ++i) {
            const int laser = (mask >> i) & 1;
            const bool near_crossing = distance(d.mm[0][open[i]], d.mm[1][open[i]]) <= s.max_seabed_step_mm;
            if ((agreed[i] == 0 || agreed[i] == 1) && agreed[i] != laser && near_crossing) {
                crossing_way = true;
                h.crossing_ways = static_cast<std::uint16_t>(h.crossing_ways | (1U << mask));
            }
        }
    }
    h.open_count = static_cast<std::uint8_t>(open_count);
    for (int i = 0; i < open_count; ++i) h.open[i] = open[i];
    // Where every valid way interleaves (stripes crossing in the image, e.g. a support's top between
    // the seabeds), the reading explains those peaks all the same: it is credited for them, so that
    // it rivals a separable reading that explains less, and it is inseparable.
    const bool only_interleaved = interleaved != 0 && open_count > 0 && agreed[0] < 0;
    for (int i = 0; i < open_count; ++i) {
        if (agreed[i] == 0 || agreed[i] == 1) {
            h.laser_of_peak[open[i]] = static_cast<std::int8_t>(agreed[i]);
            h.score += peaks[open[i]].depth;
        } else {
            h.score += only_interleaved ? peaks[open[i]].depth : 0;
            ++h.contested;
        }
    }
    h.valid = true;
    // A peak left to neither laser where both sheets put it at the same depth: both lasers' stripes
    // meet in its rows (a surface at the crossing), and whichever region holds them mixes the two.
    bool contested_at_crossing = false;
    for (std::uint8_t p = 0; p < count && !contested_at_crossing; ++p) {
        contested_at_crossing = claims[p][0] && claims[p][1] && h.laser_of_peak[p] == kNone &&
                                distance(d.mm[0][p], d.mm[1][p]) < 2 * std::int32_t{s.min_pipe_height_mm};
    }
    const bool rows_mixed = crossing_way || only_interleaved || contested_at_crossing ||
                            !runs_at_most(h.laser_of_peak, count, kMaxRegionBands);
    h.inseparable = a == b || rows_mixed;
    h.crossing_ways_only = crossing_way && !only_interleaved && !contested_at_crossing && a != b &&
                           runs_at_most(h.laser_of_peak, count, 1);
    if (a == b && !rows_mixed) {
        // Every peak above the shared seabed one laser's and every peak below it the other's (the
        // sheets move opposite ways in the image on a raised surface).
        std::int8_t above = kNone, below = kNone;
        bool sides_hold = true;
        for (std::uint8_t p = 0; p < count; ++p) {
            const std::int8_t laser = h.laser_of_peak[p];
            if (laser == kNone || laser == kBoth) continue;
            std::int8_t& side = p < a ? above : below;
            sides_hold = sides_hold && (side == kNone || side == laser);
            side = laser;
        }
        h.shared_seabed_only = sides_hold && (above == kNone || below == kNone || above != below);
    }
    const std::int8_t alone = a == kNone ? b : a;
    h.complete = (a != kNone && b != kNone) || d.mm[a == kNone ? 1 : 0][alone] < s.pair_min_depth_mm;
    // The other laser's seabed lies at the sheets' crossing (both sheets put it at one depth), and
    // this laser's only stripe is a seabed seen only between its columns, raised above it on this
    // sheet: this laser's light on the outer columns is unexplained unless it is in that same peak,
    // the seabed both lasers share, and the peak taken for its seabed is a raised surface on it.
    // Such a reading leaves out a stripe (the reading with the shared seabed does not).
    for (int laser = 0; laser < 2 && h.complete && a != b; ++laser) {
        const std::int8_t own = h.seabed[laser];
        const std::int8_t other = h.seabed[1 - laser];
        if (own == kNone || other == kNone || d.mm[laser][other] < 0) continue;
        const bool other_at_crossing = distance(d.mm[0][other], d.mm[1][other]) < 2 * std::int32_t{s.min_pipe_height_mm};
        const bool own_raised = d.mm[laser][other] - d.mm[laser][own] >= std::int32_t{s.min_pipe_height_mm};
        bool alone_in_reading = true;
        for (std::uint8_t p = 0; p < count; ++p) alone_in_reading = alone_in_reading && (p == own || h.laser_of_peak[p] != laser);
        h.complete = !(other_at_crossing && own_raised && alone_in_reading &&
                       footprint_encloses(footprints, static_cast<std::uint8_t>(other), static_cast<std::uint8_t>(own)));
    }
    return h;
}

// True if the two hypotheses give some peak to different lasers.
bool conflict(const Hypothesis& x, const Hypothesis& y, std::uint8_t count) {
    for (std::uint8_t p = 0; p < count; ++p) {
        const std::int8_t lx = x.laser_of_peak[p];
        const std::int8_t ly = y.laser_of_peak[p];
        if (lx != kNone && ly != kNone && lx != kBoth && ly != kBoth && lx != ly) return true;
    }
    return false;
}

// True if y is x with its two seabed peaks traded between the lasers and every other peak given to
// the same laser: the readings disagree on the seabed only.
bool seabeds_traded(const Hypothesis& x, const Hypothesis& y, std::uint8_t count) {
    if (x.seabed[0] == kNone || x.seabed[1] == kNone || x.seabed[0] == x.seabed[1]) return false;
    if (y.seabed[0] != x.seabed[1] || y.seabed[1] != x.seabed[0]) return false;
    for (std::uint8_t p = 0; p < count; ++p) {
        if (p == x.seabed[0] || p == x.seabed[1]) continue;
        if (x.laser_of_peak[p] != y.laser_of_peak[p]) return false;
    }
    return true;
}

// The readings may still agree on every raised peak and differ only in the seabeds. Returns the
// one contender whose lasers' rows do not interleave if every contender that conflicts with it is
// it with the seabeds traded (and not inseparable), and there is such a contender; else -1. The
// extractor checks that its pipes keep clear of the seabeds, which are left to neither laser.
int seabeds_only_reading(const Hypothesis* hypotheses, int n, std::uint8_t count, const auto& contender) {
    int separate = -1;
    int separable = 0;
    for (int i = 0; i < n; ++i) {
        if (contender(i) && !hypotheses[i].inseparable && runs_at_most(hypotheses[i].laser_of_peak, count, 1)) {
            separate = i;
            ++separable;
        }
    }
    if (separable != 1) return -1;
    int traded = 0;
    for (int i = 0; i < n; ++i) {
        if (i == separate || !contender(i) || !conflict(hypotheses[i], hypotheses[separate], count)) continue;
        if (traded > 0 || hypotheses[i].inseparable || !seabeds_traded(hypotheses[separate], hypotheses[i], count)) return -1;
        ++traded;
    }
    return traded == 1 ? separate : -1;
}

// The laser's pipe peak in h: its peak nearest on its sheet, nearer than its seabed; -1 if it has
// none (or no seabed).
int nearest_raised_peak(const Hypothesis& h, const PeakDepths& d, std::uint8_t count, int laser) {
    const std::int8_t seabed = h.seabed[laser];
    if (seabed == kNone) return -1;
    std::int32_t nearest = d.mm[laser][seabed];
    int found = -1;
    for (std::uint8_t p = 0; p < count; ++p) {
        if (h.laser_of_peak[p] != laser || p == seabed || d.mm[laser][p] >= nearest) continue;
        nearest = d.mm[laser][p];
        found = p;
    }
    return found;
}

// Both lasers' pipe peaks in h, or false if a laser has none.
bool pipe_peaks(const Hypothesis& h, const PeakDepths& d, std::uint8_t count, std::uint8_t out[2]) {
    for (int laser = 0; laser < 2; ++laser) {
        const int p = nearest_raised_peak(h, d, count, laser);
        if (p < 0) return false;
        out[laser] = static_cast<std::uint8_t>(p);
    }
    return true;
}

// The stripes of the pipe peaks, followed once each (pipe_cross_section.hpp), and their shape on
// each sheet: the smaller bulge of a reading's two pipes, or -1 where it cannot be judged.
struct CrossSections {
    const image::ImageView& image;
    const RowPeak* peaks;
    std::uint8_t count;
    const PeakFootprints& footprints;
    const SheetGeometry& geometry;
    std::uint8_t min_contrast;
    StripeArc arcs[kMaxRowPeaks];
    bool followed[kMaxRowPeaks] = {};

    std::int32_t bulge_q8(const Hypothesis& h, const PeakDepths& d) {
        std::uint8_t pipe[2];
        if (!pipe_peaks(h, d, count, pipe)) return -1;
        std::int32_t worst = 0x7FFFFFFF;
        for (int laser = 0; laser < 2; ++laser) {
            const std::uint8_t p = pipe[laser];
            if (!followed[p]) {
                arcs[p] = follow_stripe_arc(image, peaks, count, p, footprints, min_contrast);
                followed[p] = true;
            }
            const std::int32_t b = arc_bulge_q8(arcs[p], *geometry.lasers[laser]);
            if (b < 0) return -1;
            worst = b < worst ? b : worst;
        }
        return worst;
    }
};

// True if every peak that x and y give to different lasers is a seabed peak in one of them (with
// same_pipe_peaks: the seabeds traded, or a crossing reading beside a split one).
bool differ_in_seabeds_only(const Hypothesis& x, const Hypothesis& y, std::uint8_t count) {
    for (std::uint8_t p = 0; p < count; ++p) {
        const std::int8_t lx = x.laser_of_peak[p];
        const std::int8_t ly = y.laser_of_peak[p];
        if (lx == kNone || ly == kNone || lx == kBoth || ly == kBoth || lx == ly) continue;
        const bool seabed = p == x.seabed[0] || p == x.seabed[1] || p == y.seabed[0] || p == y.seabed[1];
        if (!seabed) return false;
    }
    return true;
}

// True if x and y take the same peak for each laser's pipe (pipe_peaks).
bool same_pipe_peaks(const Hypothesis& x, const Hypothesis& y, const PeakDepths& d, std::uint8_t count) {
    std::uint8_t px[2], py[2];
    return pipe_peaks(x, d, count, px) && pipe_peaks(y, d, count, py) && px[0] == py[0] && px[1] == py[1];
}

// The one separable contender whose pipes both bulge towards the camera by min_pipe_bulge_q8 if
// every contender that conflicts with it has a pipe that bulges less (a trough: the mirror, or a
// seabed piece read as a pipe) or has the same pipe peaks and differs from it in the seabeds only
// (then seabeds_open: the extractor checks the pipes keep clear of the seabeds, as for
// SeabedAmbiguous); else -1.
int round_pipe_reading(const Hypothesis* hypotheses, int n, std::uint8_t count, const auto& contender, const PeakDepths& d,
                       CrossSections& sections, const ExtractionSettings& s, bool& seabeds_open) {
    seabeds_open = false;
    int chosen = -1;
    for (int i = 0; i < n; ++i) {
        if (!contender(i) || hypotheses[i].inseparable || !runs_at_most(hypotheses[i].laser_of_peak, count, 1)) continue;
        if (sections.bulge_q8(hypotheses[i], d) < std::int32_t{s.min_pipe_bulge_q8}) continue;
        if (chosen >= 0 && conflict(hypotheses[i], hypotheses[chosen], count)) return -1;
        if (chosen < 0 || hypotheses[i].score > hypotheses[chosen].score) chosen = i;
    }
    if (chosen < 0) return -1;
    for (int i = 0; i < n; ++i) {
        if (i == chosen || !contender(i) || !conflict(hypotheses[i], hypotheses[chosen], count)) continue;
        if (same_pipe_peaks(hypotheses[chosen], hypotheses[i], d, count) &&
            differ_in_seabeds_only(hypotheses[chosen], hypotheses[i], count)) {
            seabeds_open = true;
            continue;
        }
        const std::int32_t b = sections.bulge_q8(hypotheses[i], d);
        if (b < 0 || b >= std::int32_t{s.min_pipe_bulge_q8}) return -1;
    }
    return chosen;
}

// True if h's pipes both bulge towards the camera by min_pipe_bulge_q8 and every crossing way of
// sharing out its open peaks (Hypothesis::crossing_ways) makes some laser's pipe a surface that can
// be judged and bulges less (a trough: the other laser's pipe read on this sheet).
bool crossing_ways_are_troughs(const Hypothesis& h, const PeakDepths& d, CrossSections& sections, const ExtractionSettings& s) {
    if (sections.bulge_q8(h, d) < std::int32_t{s.min_pipe_bulge_q8}) return false;
    for (int mask = 0; mask < (1 << h.open_count); ++mask) {
        if (((h.crossing_ways >> mask) & 1U) == 0) continue;
        Hypothesis way = h;
        for (int i = 0; i < h.open_count; ++i) way.laser_of_peak[h.open[i]] = static_cast<std::int8_t>((mask >> i) & 1);
        const std::int32_t b = sections.bulge_q8(way, d);
        if (b < 0 || b >= std::int32_t{s.min_pipe_bulge_q8}) return false;
    }
    return true;
}

// True if every contender that gives some peak to the other laser than `chosen` does has a pipe
// that can be judged and bulges less than min_pipe_bulge_q8 (none: true).
bool rivals_are_troughs(const Hypothesis* hypotheses, int n, int chosen, std::uint8_t count, const auto& contender,
                        const PeakDepths& d, CrossSections& sections, const ExtractionSettings& s) {
    for (int i = 0; i < n; ++i) {
        if (i == chosen || !contender(i) || !conflict(hypotheses[i], hypotheses[chosen], count)) continue;
        const std::int32_t b = sections.bulge_q8(hypotheses[i], d);
        if (b < 0 || b >= std::int32_t{s.min_pipe_bulge_q8}) return false;
    }
    return true;
}

// Largest distance of the hypothesis' seabed depths from the hint, or -1 if the hint says nothing.
std::int32_t hint_deviation(const Hypothesis& h, const PeakDepths& d, const DepthHint& hint) {
    std::int32_t worst = -1;
    for (int laser = 0; laser < 2; ++laser) {
        if (h.seabed[laser] == kNone || hint.seabed_depth_mm[laser] < 0) continue;
        const std::int32_t dev = distance(d.mm[laser][h.seabed[laser]], hint.seabed_depth_mm[laser]);
        worst = dev > worst ? dev : worst;
    }
    return worst;
}

// The hint's tolerance, mm: hint_tolerance_mm plus hint_tolerance_permille of the hinted depth (the
// deeper of the two lasers' hints); 0 without a hint. Depth <= 2^16 mm, times <= 500: < 2^25.
std::int32_t hint_tolerance(const DepthHint& hint, const ExtractionSettings& s) {
    const std::int32_t depth = hint.seabed_depth_mm[0] > hint.seabed_depth_mm[1] ? hint.seabed_depth_mm[0] : hint.seabed_depth_mm[1];
    if (depth <= 0) return 0;
    const std::int32_t clamped = depth > 65535 ? 65535 : depth;
    return std::int32_t{s.hint_tolerance_mm} + (clamped * std::int32_t{s.hint_tolerance_permille} + 500) / 1000;
}

// Rows [row - half_width, row + half_width], clamped to the image.
RowRange rows_around(int row, int half_width, int image_height) {
    const int top = row - half_width;
    const int bottom = row + half_width;
    return RowRange{static_cast<std::uint16_t>(top < 0 ? 0 : top),
                    static_cast<std::uint16_t>(bottom > image_height - 1 ? image_height - 1 : bottom)};
}

void build_regions(const Hypothesis& h, const RowPeak* peaks, std::uint8_t count, const PeakDepths& d,
                   const ExtractionSettings& s, PeakAttribution& out) {
    for (std::uint8_t p = 0; p < count; ++p) {
        // A seabed both lasers share is explained but left to neither (its laser is open).
        out.laser_of_peak[p] = h.laser_of_peak[p] == kBoth ? kNone : h.laser_of_peak[p];
        if (h.laser_of_peak[p] == kNone) ++out.unattributed_peaks;
    }
    out.contested_peaks = h.contested;
    out.unattributed_peaks = static_cast<std::uint8_t>(out.unattributed_peaks - h.contested);
    // The runs of consecutive peaks of one laser, in row order: one band of rows each.
    struct Run {
        std::int8_t laser;
        std::uint8_t first, last;  // peaks
        int top, bottom;           // rows
    };
    Run runs[kMaxRowPeaks];
    int run_count = 0;
    for (std::uint8_t p = 0; p < count; ++p) {
        const std::int8_t laser = h.laser_of_peak[p];
        if (laser == kNone || laser == kBoth) continue;
        if (run_count > 0 && runs[run_count - 1].laser == laser) {
            runs[run_count - 1].last = p;
        } else {
            runs[run_count++] = Run{laser, p, p, 0, 0};
        }
    }
    for (int i = 0; i < run_count; ++i) {
        const int top = int{peaks[runs[i].first].row} - s.region_half_width;
        const int bottom = int{peaks[runs[i].last].row} + s.region_half_width;
        runs[i].top = top < 0 ? 0 : top;
        runs[i].bottom = bottom > s.image_height - 1 ? s.image_height - 1 : bottom;
    }
    // Bands must not share rows: split an overlap halfway between the two lasers' nearest peaks.
    // Where the stripes cross (more than two runs), the rows between two bands are split the same
    // way: a pipe's flank runs from its top towards its seabed, past the other laser's stripe.
    const bool crossing = run_count > 2;
    for (int i = 0; i + 1 < run_count; ++i) {
        if (runs[i].bottom < runs[i + 1].top && !crossing) continue;
        const int middle = (int{peaks[runs[i].last].row} + int{peaks[runs[i + 1].first].row}) / 2;
        runs[i].bottom = middle;
        runs[i + 1].top = middle + 1;
    }
    // A seabed both lasers share (the sheets cross at its depth): each laser's region reaches over
    // its rows, so that both find the seabed line under their pipes. Only there do they share rows.
    if (h.seabed[0] != kNone && h.seabed[0] == h.seabed[1]) {
        const RowRange seabed = rows_around(peaks[h.seabed[0]].row, s.region_half_width, s.image_height);
        for (int i = 0; i < run_count; ++i) {
            runs[i].top = seabed.top < runs[i].top ? seabed.top : runs[i].top;
            runs[i].bottom = seabed.bottom > runs[i].bottom ? seabed.bottom : runs[i].bottom;
        }
    }
    for (int laser = 0; laser < 2; ++laser) {
        if (h.seabed[laser] == kNone) continue;
        StripeRegion& r = out.regions[static_cast<std::size_t>(laser)];
        const std::int8_t seabed = h.seabed[laser];
        r.found = true;
        r.seabed_peak_row = peaks[seabed].row;
        r.seabed_depth_mm = d.mm[laser][seabed];
        const std::int8_t other = h.seabed[1 - laser];
        r.other_seabed_depth_mm = other != kNone && other != seabed ? d.mm[laser][other] : -1;
        const int pipe = nearest_raised_peak(h, d, count, laser);
        r.has_pipe_peak = pipe >= 0;
        r.pipe_peak_row = pipe >= 0 ? peaks[pipe].row : 0;
        for (int i = 0; i < run_count; ++i) {
            if (runs[i].laser != laser || r.band_count == kMaxRegionBands) continue;  // runs_at_most: <= 2
            r.bands[r.band_count++] = RowRange{static_cast<std::uint16_t>(runs[i].top), static_cast<std::uint16_t>(runs[i].bottom)};
        }
        if (r.band_count == 0) {  // only the shared seabed: its rows
            r.bands[r.band_count++] = rows_around(r.seabed_peak_row, s.region_half_width, s.image_height);
        }
        r.rows = RowRange{r.bands[0].top, r.bands[r.band_count - 1].bottom};
    }
}

// True if a laser's pipe stripe in h, followed across the pipe (follow_stripe_arc), reaches the
// edge of the band of rows its peak lies in (build_regions): its flank runs into the other
// laser's band.
constexpr int kBandEdgeRows = 8;

bool pipe_leaves_band(const Hypothesis& h, const RowPeak* peaks, std::uint8_t count, const PeakDepths& d,
                      const PeakFootprints& footprints, const ExtractionSettings& s, const image::ImageView& image) {
    PeakAttribution regions;
    build_regions(h, peaks, count, d, s, regions);
    std::uint8_t pipe[2];
    if (!pipe_peaks(h, d, count, pipe)) return false;
    for (int laser = 0; laser < 2; ++laser) {
        // A grazing flank is dim: followed down to a sixteenth of the way from the background.
        const StripeArc arc = follow_stripe_arc(image, peaks, count, pipe[laser], footprints, s.min_contrast, 16);
        if (!arc.found) continue;
        const StripeRegion& r = regions.regions[static_cast<std::size_t>(laser)];
        const std::uint16_t row = peaks[pipe[laser]].row;
        for (std::uint8_t b = 0; b < r.band_count; ++b) {
            if (row < r.bands[b].top || row > r.bands[b].bottom) continue;
            // The arc stops within 3 rows of another peak's row (a band's edge lies halfway to it),
            // and where the flank turns steeper than its steps follow (1.5 rows a column), a few
            // rows short of the silhouette: within kBandEdgeRows of the edge, the flank crosses it.
            if (arc.extreme[0].v <= r.bands[b].top + kBandEdgeRows || arc.extreme[1].v + kBandEdgeRows >= r.bands[b].bottom) {
                return true;
            }
        }
    }
    return false;
}

// Rows either side of a seabed peak's row that its stripe may take (its thickness, a little tilt):
// the band of the crossing pipe stripes starts beyond them.
constexpr int kCrossingSeabedRows = 8;

// Attribution::PipesCross: h's two seabed peaks lie at one depth, and every other peak lies between
// their rows and in front of both seabeds on both sheets (at most two: the pipe's two stripes,
// apart or as one peak). Fills the band between the seabed stripes and the peaks' columns.
bool crossing_pipe_reading(const Hypothesis& h, const RowPeak* peaks, std::uint8_t count, const PeakDepths& d,
                           const PeakFootprints& footprints, const ExtractionSettings& s, CrossingReading& out) {
    const std::int8_t a = h.seabed[0], b = h.seabed[1];
    if (a == kNone || b == kNone || a == b || !footprints.valid) return false;
    const int upper = peaks[a].row < peaks[b].row ? 0 : 1;
    const int top = peaks[h.seabed[upper]].row, bottom = peaks[h.seabed[1 - upper]].row;
    int middle = 0, first = 0x7FFF, last = -1;
    for (std::uint8_t p = 0; p < count; ++p) {
        if (p == a || p == b) continue;
        const bool between = peaks[p].row > top + kCrossingSeabedRows && peaks[p].row + kCrossingSeabedRows < bottom;
        const bool in_front = d.mm[0][p] >= 0 && d.mm[1][p] >= 0 &&
                              d.mm[0][a] - d.mm[0][p] >= std::int32_t{s.min_pipe_height_mm} &&
                              d.mm[1][b] - d.mm[1][p] >= std::int32_t{s.min_pipe_height_mm};
        int f = 0, l = 0;
        if (!between || !in_front || !footprint_span(footprints, p, f, l)) return false;
        first = f < first ? f : first;
        last = l > last ? l : last;
        ++middle;
    }
    if (middle == 0 || middle > 2) return false;
    out.band = RowRange{static_cast<std::uint16_t>(top + kCrossingSeabedRows), static_cast<std::uint16_t>(bottom - kCrossingSeabedRows)};
    out.first_column = static_cast<std::uint16_t>(first * kFootprintStep);
    const int last_column = last * kFootprintStep + kFootprintStep - 1;
    out.last_column = static_cast<std::uint16_t>(last_column >= s.image_width ? s.image_width - 1 : last_column);
    out.upper_laser = static_cast<std::uint8_t>(upper);
    return true;
}

// True if the reading leaves some peak to no laser (every peak a crossing reading explains: its
// lasers' seabeds, and between them the pipe's two stripes).
bool explains_fewer(const Hypothesis& rival, std::uint8_t count) {
    for (std::uint8_t p = 0; p < count; ++p) {
        if (rival.laser_of_peak[p] == kNone) return true;
    }
    return false;
}

// Each laser's region in a crossing reading: from beyond its own seabed stripe across the band to
// the other seabed stripe's edge, so that the walk finds its seabed line and follows its flank;
// the other laser's seabed stripe stays outside.
void build_crossing_regions(const Hypothesis& h, const RowPeak* peaks, std::uint8_t count, const PeakDepths& d,
                            const ExtractionSettings& s, const CrossingReading& crossing, PeakAttribution& out) {
    build_regions(h, peaks, count, d, s, out);
    out.contested_peaks = 0;
    out.unattributed_peaks = 0;
    for (int laser = 0; laser < 2; ++laser) {
        StripeRegion& r = out.regions[static_cast<std::size_t>(laser)];
        const bool upper = laser == crossing.upper_laser;
        const RowRange own = rows_around(r.seabed_peak_row, s.region_half_width, s.image_height);
        r.band_count = 1;
        r.bands[0] = upper ? RowRange{own.top, crossing.band.bottom} : RowRange{crossing.band.top, own.bottom};
        r.rows = r.bands[0];
        r.other_seabed_depth_mm = -1;
    }
}

}  // namespace

const char* describe(Attribution attribution) {
    switch (attribution) {
        case Attribution::NoPeaks: return "no row peak either laser's sheet can produce";
        case Attribution::Unique: return "peaks attributed to the lasers by the sheet geometry";
        case Attribution::ResolvedByHint: return "peaks attributed with the help of the depth hint";
        case Attribution::Ambiguous: return "the peaks fit either laser: not attributed";
        case Attribution::SeabedAmbiguous: return "raised peaks attributed, the seabed peaks fit either laser: no seabed emitted";
        case Attribution::ResolvedByCrossSection: return "peaks attributed by the pipes' cross-sections (no other reading's pipes both bulge towards the camera)";
        case Attribution::PipesCross: return "seabeds attributed by rows, the two pipe stripes followed through each other";
    }
    return "unknown attribution";
}

PeakAttribution attribute_peaks(const RowPeak* peaks, std::uint8_t count, const PeakFootprints& footprints,
                                const ExtractionSettings& settings, const SheetGeometry& geometry, const DepthHint& hint,
                                const image::ImageView* image) {
    PeakAttribution out;
    out.laser_of_peak.fill(kNone);
    if (count == 0) return out;
    const PeakDepths d = peak_depths(peaks, count, settings, geometry);
    // Every pair of seabed peaks (kNone: that laser has no stripe): at most 9 x 9 hypotheses.
    constexpr int kMaxHypotheses = (kMaxRowPeaks + 1) * (kMaxRowPeaks + 1);
    Hypothesis hypotheses[kMaxHypotheses];
    int n = 0;
    bool any_complete = false;
    for (int a = -1; a < count; ++a) {
        for (int b = -1; b < count; ++b) {
            const Hypothesis h = evaluate(static_cast<std::int8_t>(a), static_cast<std::int8_t>(b), peaks, count, d, footprints, settings);
            if (!h.valid || h.score <= 0) continue;
            hypotheses[n++] = h;
            any_complete = any_complete || h.complete;
        }
    }
    // Where some hypothesis has every stripe that should be in the image, the incomplete ones
    // neither win nor rival it.
    const auto eligible = [&](int i) { return !any_complete || hypotheses[i].complete; };
    int best = -1;
    for (int i = 0; i < n; ++i) {
        if (eligible(i) && (best < 0 || hypotheses[i].score > hypotheses[best].score)) best = i;
    }
    if (best < 0) {
        out.unattributed_peaks = count;
        return out;
    }
    // Rivals: attributions that give a peak to the other laser and explain nearly as much.
    const std::int64_t threshold = hypotheses[best].score * settings.ambiguity_ratio_q8;  // < 2^28 * 2^9
    const auto contender = [&](int i) { return eligible(i) && (i == best || hypotheses[i].score * 256 >= threshold); };
    bool rival = false;
    for (int i = 0; i < n; ++i) {
        rival = rival || (i != best && contender(i) && conflict(hypotheses[i], hypotheses[best], count));
    }
    const auto count_others = [&](int chosen) {
        std::uint8_t others = 0;
        for (int i = 0; i < n; ++i) {
            // Scores < 2^28: doubled, no overflow.
            if (i != chosen && eligible(i) && hypotheses[i].score * 2 >= hypotheses[chosen].score &&
                conflict(hypotheses[i], hypotheses[chosen], count)) {
                ++others;
            }
        }
        return others;
    };
    if (!rival && !hypotheses[best].inseparable) {
        out.other_readings = count_others(best);
        out.status = Attribution::Unique;
        build_regions(hypotheses[best], peaks, count, d, settings, out);
        return out;
    }
    // A pipe near the sheets' crossing: its peaks could be shared out the other way, interleaving
    // the lasers' rows (the pipe on the near side of the crossing, the stripes crossing). That way
    // makes a pipe a trough where the reading's pipes bulge: the cross-sections decide. A rival
    // reading must have a pipe that bulges less too (the seabed stripes taken for the pipes).
    if (image != nullptr) {
        CrossSections sections{*image, peaks, count, footprints, geometry, settings.min_contrast, {}, {}};
        for (int i = 0; i < n; ++i) {
            if (!contender(i) || !hypotheses[i].crossing_ways_only) continue;
            if (crossing_ways_are_troughs(hypotheses[i], d, sections, settings) &&
                rivals_are_troughs(hypotheses, n, i, count, contender, d, sections, settings)) {
                out.other_readings = count_others(i);
                out.status = Attribution::ResolvedByCrossSection;
                build_regions(hypotheses[i], peaks, count, d, settings, out);
                return out;
            }
        }
    }
    // A seabed at the sheets' crossing is both lasers' stripe, and no other reading rivals: the
    // raised peaks are attributed, the seabed is left open (the extractor's SeabedAmbiguous checks:
    // the pipes seen whole and clear of the seabed's rows, no seabed centre emitted).
    if (!rival && hypotheses[best].shared_seabed_only) {
        out.other_readings = count_others(best);
        out.status = Attribution::SeabedAmbiguous;
        build_regions(hypotheses[best], peaks, count, d, settings, out);
        return out;
    }
    // The hint decides for the contender nearest to it if that one lies within the hint's tolerance
    // and every conflicting contender at least one tolerance farther. Choosing wrongly then needs a
    // hint error of more than a tolerance towards the wrong reading: the wrong reading lies at
    // least a tolerance farther than the chosen one, so the true one, which the error moved away
    // from, is at least half the separation plus half a tolerance off.
    const std::int32_t tolerance = hint_tolerance(hint, settings);
    int chosen = -1;
    std::int32_t chosen_dev = 0;
    for (int i = 0; i < n; ++i) {
        const std::int32_t dev = hint_deviation(hypotheses[i], d, hint);
        if (!contender(i) || dev < 0 || dev > tolerance) continue;
        if (chosen < 0 || dev < chosen_dev || (dev == chosen_dev && hypotheses[i].score > hypotheses[chosen].score)) {
            chosen = i;
            chosen_dev = dev;
        }
    }
    bool decided = chosen >= 0;
    for (int i = 0; i < n && decided; ++i) {
        if (i == chosen || !contender(i) || !conflict(hypotheses[i], hypotheses[chosen], count)) continue;
        const std::int32_t dev = hint_deviation(hypotheses[i], d, hint);
        decided = dev >= 0 && dev >= chosen_dev + tolerance;
    }
    // The hint may choose a reading whose lasers' rows interleave (the stripes cross in the image)
    // where the only other one is it with the seabeds traded, whose rows part the lasers. The bands
    // of the first cannot hold a pipe whose flank crosses the other laser's band; the second, with
    // the seabeds open, is the same pipe and searches it in front of either seabed (extractor).
    // Where a pipe peak's stripe, followed across the pipe, leaves its band, the hint leaves the
    // seabeds open as no hint does.
    if (decided && image != nullptr && !runs_at_most(hypotheses[chosen].laser_of_peak, count, 1) &&
        seabeds_only_reading(hypotheses, n, count, contender) >= 0) {
        decided = !pipe_leaves_band(hypotheses[chosen], peaks, count, d, footprints, settings, *image);
    }
    if (!decided || hypotheses[chosen].inseparable) {
        const int separate = seabeds_only_reading(hypotheses, n, count, contender);
        if (separate < 0) {
            // The mirror reading may still be told apart by the pipes' shape; where the reading it
            // leaves differs from another only in the seabeds, those stay open (as above).
            bool seabeds_open = false;
            const int round = image == nullptr ? -1 : [&] {
                CrossSections sections{*image, peaks, count, footprints, geometry, settings.min_contrast, {}, {}};
                return round_pipe_reading(hypotheses, n, count, contender, d, sections, settings, seabeds_open);
            }();
            if (round >= 0) {
                out.other_readings = count_others(round);
                out.status = seabeds_open ? Attribution::SeabedAmbiguous : Attribution::ResolvedByCrossSection;
                build_regions(hypotheses[round], peaks, count, d, settings, out);
                return out;
            }
            // The pipe's two stripes may run through each other between seabeds the rows part:
            // the reading that explains every peak so, where every conflicting one leaves a peak
            // unexplained (the extractor follows the stripes and checks their shape).
            if (image != nullptr) {
                for (int i = 0; i < n; ++i) {
                    CrossingReading crossing;
                    if (!contender(i) || !crossing_pipe_reading(hypotheses[i], peaks, count, d, footprints, settings, crossing)) {
                        continue;
                    }
                    bool rivals_explain_less = true;
                    for (int j = 0; j < n && rivals_explain_less; ++j) {
                        if (j == i || !contender(j) || !conflict(hypotheses[j], hypotheses[i], count)) continue;
                        rivals_explain_less = explains_fewer(hypotheses[j], count);
                    }
                    if (!rivals_explain_less) continue;
                    out.other_readings = count_others(i);
                    out.status = Attribution::PipesCross;
                    out.crossing = crossing;
                    build_crossing_regions(hypotheses[i], peaks, count, d, settings, crossing, out);
                    return out;
                }
            }
            out.status = Attribution::Ambiguous;
            out.unattributed_peaks = count;
            return out;
        }
        out.other_readings = count_others(separate);
        out.status = Attribution::SeabedAmbiguous;
        build_regions(hypotheses[separate], peaks, count, d, settings, out);
        return out;
    }
    out.other_readings = count_others(chosen);
    out.status = Attribution::ResolvedByHint;
    build_regions(hypotheses[chosen], peaks, count, d, settings, out);
    return out;
}

}  // namespace slv::stripe
