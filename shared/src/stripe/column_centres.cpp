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
    // One pass per column walks the cross-section from the peak up and down and sums it at once.
    const std::uint32_t stride = image.stride;
    for (std::uint16_t u = 0; u < width; ++u) {
        if (scratch.best_key[u] == 0) {
            continue;
        }
        if (merge && centres.state[u] != ColumnState::Empty) {
            centres.state[u] = ColumnState::Thick;  // a cross-section in both bands
            continue;
        }
        const std::uint16_t peak_row = scratch.best_row[u];
        const std::uint8_t* const column = image.pixels + u;
        const auto at = [&](int v) { return column[static_cast<std::uint32_t>(v) * stride]; };
        Gravity g;
        std::uint8_t peak = at(peak_row);
        g.add(peak, settings.background, 0);
        int top = peak_row;
        int bottom = peak_row;
        bool thick = false;
        while (top > region.top && at(top - 1) > settings.threshold && !thick) {
            --top;
            const std::uint8_t gray = at(top);
            peak = gray > peak ? gray : peak;
            g.add(gray, settings.background, top - peak_row);
            thick = bottom - top + 1 > settings.max_thickness;
        }
        while (bottom < region.bottom && at(bottom + 1) > settings.threshold && !thick) {
            ++bottom;
            const std::uint8_t gray = at(bottom);
            peak = gray > peak ? gray : peak;
            g.add(gray, settings.background, bottom - peak_row);
            thick = bottom - top + 1 > settings.max_thickness;
        }
        centres.peak[u] = peak;
        if (thick) {
            centres.state[u] = ColumnState::Thick;
            continue;
        }
        if (top == region.top || bottom == region.bottom) {
            centres.state[u] = ColumnState::Clipped;
            continue;
        }
        const int lo = top - region.top > settings.fringe ? top - settings.fringe : region.top;
        const int hi = region.bottom - bottom > settings.fringe ? bottom + settings.fringe : region.bottom;
        for (int v = lo; v < top; ++v) {
            g.add(at(v), settings.background, v - peak_row);
        }
        for (int v = bottom + 1; v <= hi; ++v) {
            g.add(at(v), settings.background, v - peak_row);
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

}  // namespace slv::stripe
