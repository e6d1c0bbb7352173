#pragma once
// The shape of a pipe's stripe, to tell a converging sensor's mirror readings apart. A row peak
// that one reading gives to laser l and its mirror to the other laser is the same stripe on two
// sheets, which move in opposite directions in the image on a nearer surface: the arc that bulges
// towards the camera on its own sheet (a pipe: its top nearer than the ends where the stripe fades
// at the silhouette) is a trough on the other sheet (its middle farther than its ends).
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/peak_footprints.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::stripe {

// A pixel of a stripe: column, row.
struct ArcPixel {
    std::uint16_t u = 0, v = 0;
};

// The stripe of one row peak followed from the middle of its footprint to both sides, every
// kArcStep columns, while it stays bright: where it was last seen on each side, and its highest
// and lowest samples (one of them is the surface's nearest point, whichever the sheet says).
struct StripeArc {
    bool found = false;
    ArcPixel end[2];            // [0] left, [1] right
    ArcPixel extreme[2];        // [0] the smallest row, [1] the largest
    std::uint16_t samples = 0;  // columns followed, both sides, <= 1280 / kArcStep + 1
};

inline constexpr std::uint16_t kArcStep = 4;        // columns between samples
inline constexpr std::uint16_t kArcSearchRows = 6;  // rows searched either side of the last one

// Follows peak p's stripe (peaks sorted by row). At each step the brightest pixel within
// kArcSearchRows of the previous row; the walk stops where that pixel is darker than a quarter of
// the way from the background (the darkest of rows v +- 8 at the start) to the start's brightness
// (and min_contrast above the background), at the image border, or within 3 rows of another peak's
// row (a stripe that reaches the seabed's or another laser's rows). At most 2 x 320 x 13 pixel reads.
// fade_divisor: the walk stops where the stripe is darker than 1 / fade_divisor of the way from
// the background to the start (4: a quarter; larger follows a dim flank farther), 1..255.
[[nodiscard]] StripeArc follow_stripe_arc(const image::ImageView& image, const RowPeak* peaks, std::uint8_t count, std::uint8_t p,
                                          const PeakFootprints& footprints, std::uint8_t min_contrast,
                                          std::uint8_t fade_divisor = 4);

// How far an arc triangulated on a sheet bulges towards the camera, over its half-width, Q8 (256:
// by its half-width; about 0.5-0.8 for a pipe seen whole, less for a buried pipe's crown): the
// nearer end's depth less that of the nearer of the two extremes, 0 where that extreme is an end
// (a trough, a straight or tilted line). -1 if the arc's pixels are not all on the sheet or it is
// narrower than 4 mm (half-width: half the ends' lateral distance).
[[nodiscard]] std::int32_t arc_bulge_q8(const StripeArc& arc, const triangulation::CompactSheetTable& sheet);

}  // namespace slv::stripe
