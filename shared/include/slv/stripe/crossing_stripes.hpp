#pragma once
// Two pipe stripes that run through each other in the image. On a converging sensor a pipe whose
// surface passes the sheets' crossing depth (its top in front of the crossing, its seabed behind
// it) has both lasers' stripes in the rows between the two seabed stripes: they cross where the
// surface is at the crossing depth, or touch at the top. Rows cannot part them there; each stripe
// is followed column by column from where the two lie apart, through the columns where they are
// one cross-section, by extrapolating its course (Attribution::PipesCross, extractor).
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::stripe {

// One followed stripe over columns [first, last]: where it has a centre (peak[u] > 0), the row of
// its gray-gravity centre (Q23.8) and its brightest gray value. A column where the two stripes
// lie too close to part their light (a mixed cross-section) has none.
struct CrossingTrack {
    bool found = false;
    std::uint16_t first = 0;  // columns, inclusive
    std::uint16_t last = 0;
    std::uint16_t centres = 0;  // columns with a centre
    std::array<std::int32_t, image::kMaxWidth> v_q8{};
    std::array<std::uint8_t, image::kMaxWidth> peak{};
};

inline constexpr std::uint8_t kMaxMerges = 3;

struct CrossingStripes {
    // [0] the stripe nearer the band's top where the following starts (the two apart), [1] the
    // other, each taken after a merge in the order the two met: whether they crossed over there is
    // left to their shapes (flip_after_merges).
    std::array<CrossingTrack, 2> tracks{};
    std::uint16_t start_column = 0;
    std::uint16_t merged_columns = 0;  // columns where the two were one cross-section
    // Where the two parted again after being one cross-section, and in which direction from the
    // start column the following went (-1, +1).
    std::uint8_t merges = 0;
    std::array<std::uint16_t, kMaxMerges> merge_column{};
    std::array<std::int8_t, kMaxMerges> merge_dir{};
};

struct CrossingSettings {
    RowRange band{1, 0};             // rows searched: between the two seabed stripes
    std::uint16_t first_column = 0;  // the pipe peaks' footprints: the following starts beside them
    std::uint16_t last_column = 0;
    // A cross-section's 3-row sum must exceed 3 x the darkest pixel of its search window by 3 x
    // this (DN).
    std::uint8_t min_excess = 8;
    std::uint8_t search_rows = 3;  // rows either side of a stripe's extrapolated row
    std::uint8_t centre_rows = 3;  // rows either side of the peak in the gray-gravity centre
    // Two stripes nearer than this (rows) are one cross-section: neither gets the column.
    std::uint8_t merge_rows = 4;
    std::uint8_t max_gap = 3;  // columns without a cross-section before a stripe ends
    // Consecutive merged columns: up to max_short_merge each stripe keeps its extrapolated course
    // (two stripes crossing); beyond it both follow the one cross-section (a pipe's top at the
    // crossing depth, or a shallow crossing). Beyond max_merged the following gives up.
    std::uint8_t max_short_merge = 24;
    std::uint16_t max_merged = 640;
    std::uint8_t start_search = 64;  // columns beside the footprints searched for the two apart
};

// Follows both stripes; false if no column beside the footprints shows them apart, they stay
// merged for more than max_merged columns, or they merge more than kMaxMerges times. A column's
// search spans the two extrapolated rows, each widened by search_rows and up to 8 rows more (a
// row per 3 columns unseen), and while merged by search_rows + merge_rows + 2 more: at most the
// band's rows (256 at most). Each start column tried reads the whole band (2 x start_search at most).
[[nodiscard]] bool follow_crossing_stripes(const image::ImageView& image, const CrossingSettings& settings, CrossingStripes& out);

// Swaps the two tracks' columns beyond every merge whose bit is set in `mask` (bit m: merge m), and
// gives both the columns either was followed in (first, last): the same mask again undoes it.
void flip_after_merges(CrossingStripes& stripes, unsigned mask);

// True if the track, triangulated on `sheet`, is a pipe seen across: every centre on the sheet,
// its nearest point inside it with the depth falling towards it from both ends (by more than
// tolerance_mm nowhere rising), and bulging towards the camera by at least min_bulge_q8 of its
// half-width (arc_bulge_q8).
[[nodiscard]] bool track_is_pipe(const CrossingTrack& track, const triangulation::CompactSheetTable& sheet, std::int32_t min_bulge_q8,
                                 std::int32_t tolerance_mm);

}  // namespace slv::stripe
