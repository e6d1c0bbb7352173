#include "slv/stripe/column_centres.hpp"

namespace slv::stripe {
namespace {

// Accumulates the gray-gravity sums of one pixel; offsets are taken from the peak row.
// |offset| <= 64 + 8 rows, w <= 255: over <= 80 rows |sum_dw| < 80 * 72 * 255 < 2^21.
struct Gravity {
    std::int32_t sum_w = 0;
    std::int32_t sum_dw = 0;
    void add(std::uint8_t gray, std::uint8_t background, std::int32_t offset) {
        if (gray > background) {
            const std::int32_t w = std::int32_t{gray} - background;
            sum_w += w;
            sum_dw += offset * w;
        }
    }
};

// Walks the cross-section of one column from its peak up, then down, over pixels > threshold,
// adding each to g; returns whether it is thicker than max_thickness (the walk then stops). The
// walk up ends at max(region_top, peak_row - max_thickness), where a cross-section is thick exactly
// when it got there (the same rows as a test after each step); the walk down likewise. With
// `above_background` (threshold >= background) every walked pixel weighs gray - background without
// a test; the flag is a template parameter so that the loops carry no test of it.
template <bool above_background>
bool walk_cross_section(const std::uint8_t* centre, std::int32_t stride, int peak_row, int region_top, int region_bottom,
                        std::uint8_t threshold, std::uint8_t background, int max_thickness, int& top, int& bottom,
                        std::uint8_t& peak, Gravity& g) {
    const auto walked = [&](std::uint8_t gray, std::int32_t offset) {
        peak = gray > peak ? gray : peak;
        if constexpr (above_background) {
            const std::int32_t w = std::int32_t{gray} - background;
            g.sum_w += w;
            g.sum_dw += offset * w;
        } else {
            g.add(gray, background, offset);
        }
    };
    const int top_stop = peak_row - max_thickness > region_top ? peak_row - max_thickness : region_top;
    std::int32_t offset = 0;
    for (const std::uint8_t* p = centre - stride; top > top_stop && *p > threshold; p -= stride) {
        --top;
        walked(*p, --offset);
    }
    if (peak_row - top + 1 > max_thickness) return true;
    const int bottom_stop = top + max_thickness < region_bottom ? top + max_thickness : region_bottom;
    offset = 0;
    for (const std::uint8_t* p = centre + stride; bottom < bottom_stop && *p > threshold; p += stride) {
        ++bottom;
        walked(*p, ++offset);
    }
    return bottom - top + 1 > max_thickness;
}

// One pass over the columns: each column's cross-section walked from the peak up and down and
// summed at once, by pointer (no multiply a pixel).
template <bool above_background>
void centre_pass(const image::ImageView& image, RowRange region, const CentreSettings& settings, const ColumnScratch& scratch,
                 ColumnCentres& centres, bool merge) {
    const std::uint16_t width = image.width;
    const std::int32_t stride = static_cast<std::int32_t>(image.stride);
    const std::uint8_t threshold = settings.threshold;
    const std::uint8_t background = settings.background;
    const int max_thickness = settings.max_thickness;
    const int region_top = region.top;
    const int region_bottom = region.bottom;
    for (std::uint16_t u = 0; u < width; ++u) {
        if (scratch.best_key[u] == 0) {
            continue;
        }
        if (merge && centres.state[u] != ColumnState::Empty) {
            centres.state[u] = ColumnState::Thick;  // a cross-section in both bands
            continue;
        }
        const int peak_row = scratch.best_row[u];
        const std::uint8_t* const centre = image.pixels + static_cast<std::uint32_t>(peak_row) * image.stride + u;
        std::uint8_t peak = *centre;
        Gravity g;
        g.add(peak, background, 0);
        int top = peak_row;
        int bottom = peak_row;
        const bool thick = walk_cross_section<above_background>(centre, stride, peak_row, region_top, region_bottom, threshold,
                                                                background, max_thickness, top, bottom, peak, g);
        centres.peak[u] = peak;
        if (thick) {
            centres.state[u] = ColumnState::Thick;
            continue;
        }
        if (top == region_top || bottom == region_bottom) {
            centres.state[u] = ColumnState::Clipped;
            continue;
        }
        const int lo = top - region_top > settings.fringe ? top - settings.fringe : region_top;
        const int hi = region_bottom - bottom > settings.fringe ? bottom + settings.fringe : region_bottom;
        const std::uint8_t* p = centre + (lo - peak_row) * stride;
        for (int v = lo; v < top; ++v, p += stride) {
            g.add(*p, background, v - peak_row);
        }
        p = centre + (bottom + 1 - peak_row) * stride;
        for (int v = bottom + 1; v <= hi; ++v, p += stride) {
            g.add(*p, background, v - peak_row);
        }
        if (g.sum_w == 0) {
            continue;
        }
        // Rounded to the nearest 1/256 px, measured from the window's first row so the sum is not
        // negative: sum_dw + (peak_row - lo) sum_w < 2^22, times 256 < 2^30.
        const auto sum_w = static_cast<std::uint32_t>(g.sum_w);
        const auto from_lo = static_cast<std::uint32_t>(g.sum_dw + (peak_row - lo) * g.sum_w);
        centres.v_q8[u] = static_cast<std::int32_t>((static_cast<std::uint32_t>(lo) << 8) +
                                                    (from_lo * 256U + sum_w / 2U) / sum_w);
        centres.state[u] = ColumnState::Valid;
    }
}

}  // namespace

void column_centres(const image::ImageView& image, RowRange region, const RunComponents& components,
                    const CentreSettings& settings, ColumnScratch& scratch, ColumnCentres& centres, bool merge) {
    const std::uint16_t width = image.width;
    for (std::uint16_t u = 0; u < width; ++u) {
        scratch.best_key[u] = 0;
        if (merge) continue;
        centres.state[u] = ColumnState::Empty;
        centres.v_q8[u] = 0;
        centres.peak[u] = 0;
    }
    // The largest component in a column wins (a stripe beats a blob that survived the area filter);
    // within it, the brightest pixel, the upper one on ties.
    for (std::uint16_t i = 0; i < components.run_count(); ++i) {
        if (!components.kept(i)) {
            continue;
        }
        const PixelRun& run = components.run(i);
        const std::uint32_t area_key = components.component_area(i) << 8;
        const std::uint8_t* row = image.row(run.row);
        for (std::uint16_t u = run.first; u <= run.last; ++u) {
            const std::uint32_t key = area_key | row[u];
            if (key > scratch.best_key[u]) {  // strictly better: the upper pixel wins ties
                scratch.best_key[u] = key;
                scratch.best_row[u] = run.row;
            }
        }
    }
    // Walked pixels are > threshold: with threshold >= background their weight is gray - background
    // without a test (the extractor's settings always; a unit test's may not).
    if (settings.threshold >= settings.background) {
        centre_pass<true>(image, region, settings, scratch, centres, merge);
    } else {
        centre_pass<false>(image, region, settings, scratch, centres, merge);
    }
}

void centres_at_peaks(const image::ImageView& image, RowRange region, const CentreSettings& settings, const ColumnScratch& scratch,
                      ColumnCentres& centres) {
    if (settings.threshold >= settings.background) {
        centre_pass<true>(image, region, settings, scratch, centres, false);
    } else {
        centre_pass<false>(image, region, settings, scratch, centres, false);
    }
}

}  // namespace slv::stripe
