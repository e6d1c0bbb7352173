#include "slv/stripe/pipe_cross_section.hpp"

#include "slv/features/pipe_pose.hpp"

namespace slv::stripe {
namespace {

constexpr int kBackgroundOffset = 8;  // rows from the start to the background samples
constexpr int kPeakClearance = 3;     // rows from another peak's row where the walk stops

// The brightest pixel of column u within kArcSearchRows of row v (the first of equals).
ArcPixel brightest_near(const image::ImageView& image, int u, int v, std::uint8_t& value) {
    const int first = v - kArcSearchRows < 0 ? 0 : v - kArcSearchRows;
    const int last = v + kArcSearchRows >= image.height ? image.height - 1 : v + kArcSearchRows;
    ArcPixel best{static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(first)};
    value = 0;
    for (int r = first; r <= last; ++r) {
        const std::uint8_t g = image.at(static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(r));
        if (g > value) {
            value = g;
            best.v = static_cast<std::uint16_t>(r);
        }
    }
    return best;
}

bool near_other_peak(const RowPeak* peaks, std::uint8_t count, std::uint8_t p, int v) {
    for (std::uint8_t q = 0; q < count; ++q) {
        const int d = v - int{peaks[q].row};
        if (q != p && d >= -kPeakClearance && d <= kPeakClearance) return true;
    }
    return false;
}

}  // namespace

StripeArc follow_stripe_arc(const image::ImageView& image, const RowPeak* peaks, std::uint8_t count, std::uint8_t p,
                            const PeakFootprints& footprints, std::uint8_t min_contrast, std::uint8_t fade_divisor) {
    StripeArc arc;
    if (!image.is_valid() || !footprints.valid || p >= count || footprints.columns[p] == 0) return arc;
    // The middle of the footprint's span: the pipe's top, for a pipe's peak.
    int first = -1, last = -1;
    if (!footprint_span(footprints, p, first, last)) return arc;
    const int start_u = (first + last) / 2 * kFootprintStep;
    if (start_u >= image.width) return arc;
    std::uint8_t top = 0;
    const ArcPixel start = brightest_near(image, start_u, peaks[p].row, top);
    std::uint8_t background = 255;
    for (const int v : {int{start.v} - kBackgroundOffset, int{start.v} + kBackgroundOffset}) {
        if (v < 0 || v >= image.height) continue;
        const std::uint8_t g = image.at(start.u, static_cast<std::uint16_t>(v));
        background = g < background ? g : background;
    }
    if (background == 255 || top < background + min_contrast) return arc;
    // background < top <= 255: the threshold stays within 0..255.
    int threshold = background + (top - background) / (fade_divisor > 0 ? fade_divisor : 1);
    if (threshold < background + min_contrast) threshold = background + min_contrast;
    arc.found = true;
    arc.samples = 1;
    arc.extreme[0] = arc.extreme[1] = start;
    for (int side = 0; side < 2; ++side) {
        const int step = side == 0 ? -int{kArcStep} : int{kArcStep};
        ArcPixel seen = start;
        for (int u = start.u + step; u >= 0 && u < image.width; u += step) {
            std::uint8_t value = 0;
            const ArcPixel next = brightest_near(image, u, seen.v, value);
            if (value < threshold || near_other_peak(peaks, count, p, next.v)) break;
            seen = next;
            ++arc.samples;  // <= 1280 / 4 + 1
            if (next.v < arc.extreme[0].v) arc.extreme[0] = next;
            if (next.v > arc.extreme[1].v) arc.extreme[1] = next;
        }
        arc.end[side] = seen;
    }
    return arc;
}

std::int32_t arc_bulge_q8(const StripeArc& arc, const triangulation::CompactSheetTable& sheet) {
    if (!arc.found) return -1;
    features::Point3Q16 ends[2]{}, extremes[2]{};
    const auto point = [&](ArcPixel px, features::Point3Q16& out) {
        return triangulation::lookup_point(sheet, std::int32_t{px.u} << 8, std::int32_t{px.v} << 8, out) ==
               triangulation::CompactLookupStatus::Ok;
    };
    if (!point(arc.end[0], ends[0]) || !point(arc.end[1], ends[1]) || !point(arc.extreme[0], extremes[0]) ||
        !point(arc.extreme[1], extremes[1])) {
        return -1;
    }
    // Q16 mm, |c| < 8192 mm (lookup_point's bound): differences < 2^30, in 64 bits from here on.
    const std::int64_t nearest = extremes[0].z < extremes[1].z ? extremes[0].z : extremes[1].z;
    const std::int64_t nearer_end = ends[0].z < ends[1].z ? ends[0].z : ends[1].z;
    const std::int64_t depth = nearer_end - nearest;
    const std::int64_t dx = std::int64_t{ends[1].x} - ends[0].x;
    const std::int64_t half_width = (dx < 0 ? -dx : dx) / 2;
    if (half_width < (std::int64_t{2} << 16)) return -1;                    // narrower than 4 mm
    const std::int64_t bulge = (depth < 0 ? 0 : depth) * 256 / half_width;  // < 2^30 * 2^8 / 2^17
    return static_cast<std::int32_t>(bulge);
}

}  // namespace slv::stripe
