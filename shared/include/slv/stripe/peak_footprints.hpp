#pragma once
// Which columns the stripe behind each row peak occupies. A laser's sheet meets the scene once in
// every column, so two peaks of one laser (its seabed and a raised surface) share almost no
// columns, while a peak that spans the same columns as a laser's seabed is the other laser's.
// The row peaks alone (row sums) cannot tell this; the attribution uses it to refuse such claims.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"

namespace slv::stripe {

inline constexpr std::uint16_t kFootprintStep = 8;  // every 8th column is sampled
inline constexpr std::uint16_t kFootprintColumns = image::kMaxWidth / kFootprintStep;  // 160
inline constexpr std::uint16_t kFootprintWords = (kFootprintColumns + 31) / 32;          // 5
inline constexpr std::uint8_t kFootprintHalfRows = 2;  // rows v-2..v+2 around a peak's row

struct PeakFootprints {
    bool valid = false;  // false: no footprints (the attribution then does without the test)
    std::array<std::array<std::uint32_t, kFootprintWords>, kMaxRowPeaks> bits{};  // bit c: column c * 8
    std::array<std::uint8_t, kMaxRowPeaks> columns{};  // set bits, <= 160
    // Bit q of overlaps[p]: peaks p and q share more than half of the smaller footprint's columns
    // (worked out once per frame; the attribution asks for every pair in up to 81 hypotheses).
    std::array<std::uint8_t, kMaxRowPeaks> overlaps{};
    // Bit q of encloses[p]: peak p's footprint reaches at least kEncloseMargin samples beyond both
    // ends of peak q's (a surface seen on both sides of q's columns).
    std::array<std::uint8_t, kMaxRowPeaks> encloses{};
};

inline constexpr std::uint8_t kEncloseMargin = 2;  // samples (16 columns) beyond each end

// In each sampled column, the brightest pixel of the rows v-2..v+2 around each peak; the column is
// in the peak's footprint when that pixel lies above the background (the darkest of those values
// and of the rows v-8 and v+8, over all peaks) by at least a third of the way to the peak's own
// brightest one, and by at least min_contrast. At most 8 peaks x 160 columns x 7 rows = 8,960
// pixel reads.
void find_peak_footprints(const image::ImageView& image, const RowPeak* peaks, std::uint8_t count,
                          std::uint8_t min_contrast, PeakFootprints& out);

// First and last set sample of peak p's footprint (column / kFootprintStep), or false if it is empty.
[[nodiscard]] bool footprint_span(const PeakFootprints& f, std::uint8_t p, int& first, int& last);

// True if peak p's footprint extends beyond both ends of peak q's (false without footprints). A
// raised surface (a pipe) lies between columns where its laser's seabed shows: it can never have
// its own seabed only in the middle of its columns, as the mirror reading of a converging sensor
// would have it (seabed and pipe swapped).
[[nodiscard]] inline bool footprint_encloses(const PeakFootprints& f, std::uint8_t p, std::uint8_t q) {
    return f.valid && ((std::uint32_t{f.encloses[p]} >> q) & 1U) != 0;
}

// True if peaks p and q share more than half of the smaller footprint's columns (false without footprints).
[[nodiscard]] inline bool footprints_overlap(const PeakFootprints& f, std::uint8_t p, std::uint8_t q) {
    return f.valid && ((std::uint32_t{f.overlaps[p]} >> q) & 1U) != 0;
}

}  // namespace slv::stripe
