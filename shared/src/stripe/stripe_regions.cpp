#include "slv/stripe/stripe_regions.hpp"

namespace slv::stripe {
namespace {

struct PeakGroup {
    std::uint8_t first = 0;  // peak indices, inclusive
    std::uint8_t last = 0;
    std::int64_t depth = 0;  // summed depths (each < 2^25)
};

int distance(int a, int b) { return a > b ? a - b : b - a; }

StripeRegion region_of(const RowPeak* peaks, const PeakGroup& group, PipeSide side, const ExtractionSettings& s) {
    StripeRegion region;
    region.found = true;
    const std::uint16_t upper = peaks[group.first].row;
    const std::uint16_t lower = peaks[group.last].row;
    region.has_pipe_peak = group.last > group.first;
    if (side == PipeSide::Above) {
        region.pipe_peak_row = upper;
        region.seabed_peak_row = lower;
    } else {
        region.pipe_peak_row = lower;
        region.seabed_peak_row = upper;
    }
    if (!region.has_pipe_peak) {
        region.pipe_peak_row = 0;
    }
    const int top = int{upper} - s.region_half_width;
    const int bottom = int{lower} + s.region_half_width;
    region.rows.top = static_cast<std::uint16_t>(top < 0 ? 0 : top);
    region.rows.bottom = static_cast<std::uint16_t>(bottom > s.image_height - 1 ? s.image_height - 1 : bottom);
    return region;
}

}  // namespace

std::array<StripeRegion, 2> find_stripe_regions(const RowPeak* peaks, std::uint8_t count,
                                                const ExtractionSettings& settings) {
    std::array<StripeRegion, 2> regions{};
    if (count == 0) {
        return regions;
    }
    // Group neighbouring peaks.
    std::array<PeakGroup, kMaxRowPeaks> groups{};
    std::uint8_t group_count = 0;
    for (std::uint8_t i = 0; i < count; ++i) {
        if (group_count > 0 && peaks[i].row - peaks[groups[group_count - 1].last].row <= settings.max_pipe_offset) {
            groups[group_count - 1].last = i;
        } else {
            groups[group_count++] = PeakGroup{i, i, 0};
        }
        groups[group_count - 1].depth += peaks[i].depth;
    }
    // The two deepest groups, in row order.
    std::uint8_t a = 0;
    for (std::uint8_t g = 1; g < group_count; ++g) {
        if (groups[g].depth > groups[a].depth) {
            a = g;
        }
    }
    std::uint8_t b = kMaxRowPeaks;  // none
    for (std::uint8_t g = 0; g < group_count; ++g) {
        if (g != a && (b == kMaxRowPeaks || groups[g].depth > groups[b].depth)) {
            b = g;
        }
    }
    const auto& lasers = settings.layout.lasers;
    const std::uint8_t upper_laser = lasers[0].nominal_row <= lasers[1].nominal_row ? 0 : 1;
    if (b == kMaxRowPeaks) {
        // One stripe: the laser whose nominal row is nearest to its seabed segment.
        const PeakGroup& g = groups[a];
        const int middle = (int{peaks[g.first].row} + int{peaks[g.last].row}) / 2;
        const std::uint8_t laser =
            distance(middle, lasers[0].nominal_row) <= distance(middle, lasers[1].nominal_row) ? 0 : 1;
        regions[laser] = region_of(peaks, g, lasers[laser].pipe_side, settings);
        return regions;
    }
    const PeakGroup& upper = groups[a < b ? a : b];
    const PeakGroup& lower = groups[a < b ? b : a];
    const auto lower_laser = static_cast<std::uint8_t>(1 - upper_laser);
    StripeRegion& up = regions[upper_laser];
    StripeRegion& down = regions[lower_laser];
    up = region_of(peaks, upper, lasers[upper_laser].pipe_side, settings);
    down = region_of(peaks, lower, lasers[lower_laser].pipe_side, settings);
    // Regions must not share rows: split an overlap halfway between the two groups' nearest peaks.
    if (up.rows.bottom >= down.rows.top) {
        const auto middle = static_cast<std::uint16_t>((peaks[upper.last].row + peaks[lower.first].row) / 2);
        up.rows.bottom = middle;
        down.rows.top = static_cast<std::uint16_t>(middle + 1);
    }
    return regions;
}

}  // namespace slv::stripe
