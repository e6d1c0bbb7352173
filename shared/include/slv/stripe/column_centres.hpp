#pragma once
// The gray-gravity centre of the stripe in every column of a stripe region (paper Sec. III-B).
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/run_components.hpp"

namespace slv::stripe {

enum class ColumnState : std::uint8_t {
    Empty = 0,    // no kept stripe pixel in the column
    Valid = 1,    // centre computed
    Clipped = 2,  // the cross-section touches the region's top or bottom row: the stripe leaves the region
    Thick = 3,    // the cross-section is thicker than a stripe can be (a blob, a reflection)
};

struct CentreSettings {
    std::uint8_t threshold = 0;    // stripe pixels are > threshold
    std::uint8_t background = 0;   // subtracted from every gray value before weighting
    std::uint8_t max_thickness = 32;
    std::uint8_t fringe = 2;       // rows beyond the thresholded cross-section that add to the centre
};

struct ColumnCentres {
    std::array<ColumnState, image::kMaxWidth> state{};
    std::array<std::int32_t, image::kMaxWidth> v_q8{};  // Q23.8 row of the centre where Valid
    std::array<std::uint8_t, image::kMaxWidth> peak{};  // brightest gray value of the cross-section
};

// Scratch memory for column_centres, kept by the caller so nothing large lives on the stack.
struct ColumnScratch {
    // (component area << 8) | gray of the best pixel so far: one comparison orders by area, then
    // brightness. Areas < 2^21, so keys < 2^29. 0 = no kept pixel in the column.
    std::array<std::uint32_t, image::kMaxWidth> best_key{};
    std::array<std::uint16_t, image::kMaxWidth> best_row{};
};

// In each column, the cross-section is the vertical run of pixels > threshold around the
// brightest pixel of the largest kept component in that column. Its centre is
//   v_c = sum(v * w) / sum(w),  w = max(gray - background, 0),
// over the run widened by `fringe` rows on each side (within the region). Subtracting the
// background keeps the weights of the faint flanks, which a plain threshold cut would bias.
//
// With `merge`, the centres already in `centres` (another band of the same laser's region) are
// kept, and a column with a cross-section in both bands becomes Thick: one laser's sheet meets the
// scene once a column, so two cross-sections there mix in another laser's light.
void column_centres(const image::ImageView& image, RowRange region, const RunComponents& components,
                    const CentreSettings& settings, ColumnScratch& scratch, ColumnCentres& centres, bool merge = false);

// The centres by the rule above of the columns whose peak pixel `scratch` gives (best_key != 0;
// its row best_row), within `region`; the other columns are left as they are. Line streaming
// (window_centres.hpp) calls it on its windows laid side by side as one image.
void centres_at_peaks(const image::ImageView& image, RowRange region, const CentreSettings& settings, const ColumnScratch& scratch,
                      ColumnCentres& centres);

// A mixed column at a piece's end: column u is a seabed column whose neighbour on one side has no
// centre and that is under 3/4 as bright as its neighbour on the other. Beside a silhouette such a
// pixel sees the seabed stripe in part and the pipe's flank in the rest, and its centre lies rows
// off the surface its centre sees; the profile gives it no centre. A stripe fading out over
// columns (the fan's end, turbid water) loses far less than a quarter a column. `peaks` holds
// the columns' brightest gray values (<= 255: the products stay < 2^10); the neighbour with a
// centre exists (its class is not None).
[[nodiscard]] constexpr bool dim_seabed_end(ColumnClass before, ColumnClass here, ColumnClass after, const std::uint8_t* peaks,
                                            std::uint32_t u) {
    if (here != ColumnClass::Seabed || (before == ColumnClass::None) == (after == ColumnClass::None)) return false;
    const std::uint32_t inner = before == ColumnClass::None ? u + 1 : u - 1;
    return std::uint32_t{peaks[u]} * 4U < std::uint32_t{peaks[inner]} * 3U;
}

}  // namespace slv::stripe
