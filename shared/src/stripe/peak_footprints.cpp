#include "slv/stripe/peak_footprints.hpp"

#include <bit>

namespace slv::stripe {
namespace {
constexpr int kBackgroundOffset = 8;  // rows from a peak's row to its background samples

bool share_columns(const PeakFootprints& f, std::uint8_t p, std::uint8_t q) {
    int shared = 0;
    for (std::uint16_t w = 0; w < kFootprintWords; ++w) {
        std::uint32_t x = f.bits[p][w] & f.bits[q][w];
        while (x != 0) {  // Kernighan's count: one pass per set bit
            x &= x - 1;
            ++shared;
        }
    }
    const int smaller = f.columns[p] < f.columns[q] ? f.columns[p] : f.columns[q];
    return 2 * shared > smaller;
}

}  // namespace

bool footprint_span(const PeakFootprints& f, std::uint8_t p, int& first, int& last) {
    first = -1;
    last = -1;
    for (int w = 0; w < kFootprintWords; ++w) {
        const std::uint32_t x = f.bits[p][static_cast<std::size_t>(w)];
        if (x == 0) continue;
        if (first < 0) first = w * 32 + std::countr_zero(x);
        last = w * 32 + 31 - std::countl_zero(x);
    }
    return first >= 0;
}

void find_peak_footprints(const image::ImageView& image, const RowPeak* peaks, std::uint8_t count,
                          std::uint8_t min_contrast, PeakFootprints& out) {
    out = PeakFootprints{};
    if (count > kMaxRowPeaks || !image.is_valid()) return;
    const std::uint16_t samples = static_cast<std::uint16_t>((image.width + kFootprintStep - 1) / kFootprintStep);
    // brightest[p][c]: the brightest pixel near peak p's row in sampled column c.
    std::uint8_t brightest[kMaxRowPeaks][kFootprintColumns];
    std::uint8_t darkest = 255;
    std::uint8_t top[kMaxRowPeaks] = {};
    for (std::uint8_t p = 0; p < count; ++p) {
        const int first = int{peaks[p].row} - kFootprintHalfRows;
        const int last = int{peaks[p].row} + kFootprintHalfRows;
        for (std::uint16_t c = 0; c < samples; ++c) brightest[p][c] = 0;
        for (int v = first < 0 ? 0 : first; v <= last && v < image.height; ++v) {
            const std::uint8_t* row = image.row(static_cast<std::uint16_t>(v));
            for (std::uint16_t c = 0; c < samples; ++c) {
                const std::uint8_t g = row[c * kFootprintStep];
                if (g > brightest[p][c]) brightest[p][c] = g;
            }
        }
        for (std::uint16_t c = 0; c < samples; ++c) {
            if (brightest[p][c] > top[p]) top[p] = brightest[p][c];
        }
        // The background: the darkest pixel kBackgroundOffset rows above and below, where a stripe
        // seldom reaches, and the darkest in the window (a stripe over some columns only).
        for (const int v : {int{peaks[p].row} - kBackgroundOffset, int{peaks[p].row} + kBackgroundOffset}) {
            if (v < 0 || v >= image.height) continue;
            const std::uint8_t* row = image.row(static_cast<std::uint16_t>(v));
            for (std::uint16_t c = 0; c < samples; ++c) {
                if (row[c * kFootprintStep] < darkest) darkest = row[c * kFootprintStep];
            }
        }
        for (std::uint16_t c = 0; c < samples; ++c) {
            if (brightest[p][c] < darkest) darkest = brightest[p][c];
        }
    }
    for (std::uint8_t p = 0; p < count; ++p) {
        // darkest <= top <= 255: the threshold stays within 0..255.
        int threshold = darkest + (top[p] - darkest) / 3;
        if (threshold < darkest + min_contrast) threshold = darkest + min_contrast;
        for (std::uint16_t c = 0; c < samples; ++c) {
            if (brightest[p][c] < threshold) continue;
            out.bits[p][c / 32] |= 1U << (c % 32);
            ++out.columns[p];
        }
    }
    for (std::uint8_t p = 0; p < count; ++p) {
        for (std::uint8_t q = 0; q < count; ++q) {
            if (share_columns(out, p, q)) out.overlaps[p] = static_cast<std::uint8_t>(out.overlaps[p] | (1U << q));
        }
    }
    int first[kMaxRowPeaks], last[kMaxRowPeaks];
    bool any[kMaxRowPeaks];
    for (std::uint8_t p = 0; p < count; ++p) any[p] = footprint_span(out, p, first[p], last[p]);
    for (std::uint8_t p = 0; p < count; ++p) {
        for (std::uint8_t q = 0; q < count; ++q) {
            if (p == q || !any[p] || !any[q]) continue;
            if (first[p] + kEncloseMargin <= first[q] && last[p] >= last[q] + kEncloseMargin) {
                out.encloses[p] = static_cast<std::uint8_t>(out.encloses[p] | (1U << q));
            }
        }
    }
    out.valid = true;
}

}  // namespace slv::stripe
