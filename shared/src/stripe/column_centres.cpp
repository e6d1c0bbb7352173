#include "slv/stripe/column_centres.hpp"

namespace slv::stripe {
namespace {

// Gray-gravity centre of rows [lo, hi] of column u. Weights <= 255 over <= 64 + 16 rows:
// sum_w < 2^15, sum of (v - lo) * w < 80 * 2^15 < 2^22, times 256 < 2^30: fits uint32.
bool gray_gravity(const image::ImageView& image, std::uint16_t u, std::uint16_t lo, std::uint16_t hi,
                  std::uint8_t background, std::int32_t& v_q8) {
    std::uint32_t sum_w = 0;
    std::uint32_t sum_vw = 0;
    for (std::uint16_t v = lo; v <= hi; ++v) {
        const std::uint8_t gray = image.at(u, v);
        if (gray > background) {
            const std::uint32_t w = std::uint32_t{gray} - background;
            sum_w += w;
            sum_vw += (std::uint32_t{v} - lo) * w;
        }
    }
    if (sum_w == 0) {
        return false;
    }
    // Rounded to the nearest 1/256 px.
    const std::uint32_t offset_q8 = (sum_vw * 256U + sum_w / 2U) / sum_w;
    v_q8 = static_cast<std::int32_t>((std::uint32_t{lo} << 8) + offset_q8);
    return true;
}

}  // namespace

void column_centres(const image::ImageView& image, RowRange region, const RunComponents& components,
                    const CentreSettings& settings, ColumnScratch& scratch, ColumnCentres& centres) {
    const std::uint16_t width = image.width;
    for (std::uint16_t u = 0; u < width; ++u) {
        scratch.best_area[u] = 0;
        scratch.best_value[u] = 0;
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
        const std::uint32_t area = components.component_area(i);
        const std::uint8_t* row = image.row(run.row);
        for (std::uint16_t u = run.first; u <= run.last; ++u) {
            if (area > scratch.best_area[u] || (area == scratch.best_area[u] && row[u] > scratch.best_value[u])) {
                scratch.best_area[u] = area;
                scratch.best_value[u] = row[u];
                scratch.best_row[u] = run.row;
            }
        }
    }
    for (std::uint16_t u = 0; u < width; ++u) {
        if (scratch.best_area[u] == 0) {
            continue;
        }
        std::uint16_t top = scratch.best_row[u];
        std::uint16_t bottom = top;
        std::uint8_t peak = image.at(u, top);
        while (top > region.top && image.at(u, static_cast<std::uint16_t>(top - 1)) > settings.threshold) {
            --top;
            peak = image.at(u, top) > peak ? image.at(u, top) : peak;
        }
        while (bottom < region.bottom && image.at(u, static_cast<std::uint16_t>(bottom + 1)) > settings.threshold) {
            ++bottom;
            peak = image.at(u, bottom) > peak ? image.at(u, bottom) : peak;
        }
        centres.peak[u] = peak;
        if (bottom - top + 1 > settings.max_thickness) {
            centres.state[u] = ColumnState::Thick;
            continue;
        }
        if (top == region.top || bottom == region.bottom) {
            centres.state[u] = ColumnState::Clipped;
            continue;
        }
        const auto lo = static_cast<std::uint16_t>(top - region.top > settings.fringe ? top - settings.fringe : region.top);
        const auto hi = static_cast<std::uint16_t>(region.bottom - bottom > settings.fringe ? bottom + settings.fringe
                                                                                           : region.bottom);
        if (gray_gravity(image, u, lo, hi, settings.background, centres.v_q8[u])) {
            centres.state[u] = ColumnState::Valid;
        }
    }
}

}  // namespace slv::stripe
