#pragma once
// What the stripe extraction reports for one frame.
#include <array>
#include <cstdint>

#include "slv/features/feature_check.hpp"
#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/stripe_regions.hpp"

namespace slv::stripe {

enum class ColumnClass : std::uint8_t {
    None = 0,    // no stripe centre in this column
    Seabed = 1,  // on the stripe, not on the pipe (seabed or any other surface)
    Pipe = 2,    // on the stripe's pipe segment
};

enum class StripeStatus : std::uint8_t {
    NotFound,          // no peak of T attributed to this laser, or no contrast in its region
    TooFragmented,     // more stripe pieces than the piece table holds: not trusted
    NoPipe,            // stripe found, no pipe segment on it
    PipeAtImageEdge,   // pipe segment runs into the image border: its end is not seen
    PipeBeyondRegion,  // pipe segment runs out of the eq. 4 region: h_t is too small
    PipeFound,         // both ends of the pipe segment seen
};

enum class FrameStatus : std::uint8_t {
    NotConfigured,     // configure() has not accepted settings and sheet tables, or a table was since refused
    FrameMismatch,     // the frame is not the configured size, or has no pixels
    NoStripe,          // neither laser's stripe found
    OneStripe,         // only one stripe found
    PipeNotInView,     // both stripes found, no pipe on either
    PipeOnOneStripe,   // pipe found on one stripe only
    PipeAtImageEdge,   // a pipe segment runs into the image border
    PipeBeyondRegion,  // a pipe segment leaves its eq. 4 region
    StripeUnreliable,  // a stripe was too fragmented to trust
    StripesAmbiguous,  // the stripes fit either laser's sheet: nothing attributed (see attribution)
    FeaturesFound,     // four boundary points and their centroid are valid
};

// Why the walk from one end of the pipe segment out to the pipe's silhouette end stopped
// (pipe_ends.hpp). Faded, Seabed and OffCurve are the silhouette ends seen; the others say the end
// found may lie short of the true one.
enum class PipeEndStop : std::uint8_t {
    NotRun = 0,  // no pipe segment: nothing walked
    Faded,       // no cross-section above the local background: the stripe ends (the silhouette)
    Seabed,      // the next cross-section lies on the seabed line: the pipe meets the seabed
    OffCurve,    // the next cross-section is off the pipe's extrapolated curve (the seabed stripe, clutter)
    OffSheet,    // the next centre is not on this laser's sheet within the depth range
    PipeColumn,  // the next column is already on another raised piece
    RegionEdge,  // the search reaches the stripe region's top or bottom row
    ImageEdge,   // the next column is outside the image
    Limit,       // EndSettings::max_columns added and the stripe goes on
    // Seabeds open: the stripe runs on as a seabed stripe (EndSettings::max_row_columns level
    // centres in its rows) and no flank goes on past it: the end is where it joined that stripe,
    // the same column whichever laser that seabed stripe is.
    SeabedStripe,
};

// Why the extractor refused the reading the attribution took (the frame is then StripesAmbiguous
// and FrameResult::attribution Ambiguous): what the stripes showed that the reading cannot explain.
enum class ReadingRefusal : std::uint8_t {
    None = 0,
    StripeBehindSeabed,  // centres behind a seabed line, where another reading of the peaks fits
    TroughPipe,          // a pipe segment nearest at its ends: the other laser's pipe on this sheet
    BandsCrossed,        // stripes crossing in the image, and a pipe not seen whole in its band
    PipeInSeabedRows,    // seabeds left open, and a pipe not seen whole or reaching the seabeds' rows
    ChosenPipeOutside,   // the hint or the cross-section chose the reading, and its pipe leaves its region
    // Attribution::PipesCross: the two pipe stripes could not be followed through each other, or
    // followed, they are not each a pipe on its own laser's sheet and a trough on the other's.
    CrossingNotFollowed,
};

[[nodiscard]] const char* describe(ReadingRefusal refusal);
[[nodiscard]] const char* describe(StripeStatus status);
[[nodiscard]] const char* describe(FrameStatus status);
[[nodiscard]] const char* describe(PipeEndStop stop);

struct PipeSegment {
    std::uint16_t first_column = 0;  // left end (eq. 5: p_l)
    std::uint16_t last_column = 0;   // right end (eq. 5: p_r)
    // Rows of eq. 5's boundary points at those columns, Q23.8. Where the walk reached the
    // silhouette, that column's cross-section mixes the pipe with what lies beyond it (0.3-1 px
    // off): it is the boundary point, and the profile gives it no centre.
    std::int32_t first_v_q8 = 0;
    std::int32_t last_v_q8 = 0;
};

// The centre profile of one laser's whole stripe: every column, on the pipe and on the seabed.
struct StripeProfile {
    StripeStatus status = StripeStatus::NotFound;
    bool has_pipe_peak = false;          // eq. 4 found a pipe region for this stripe
    std::uint16_t pipe_peak_row = 0;     // v_l1 / v_l2 of eq. 4 (valid if has_pipe_peak)
    std::uint16_t seabed_peak_row = 0;   // row of the stripe's seabed segment
    std::uint16_t region_top = 0;        // rows searched for this stripe (inclusive)
    std::uint16_t region_bottom = 0;
    // 2 where the other laser's stripe crosses this one's in the image: the rows band_gap_top..
    // band_gap_bottom inside the region are the other laser's and not searched.
    std::uint8_t region_bands = 0;
    std::uint16_t band_gap_top = 0;
    std::uint16_t band_gap_bottom = 0;
    std::uint8_t threshold = 0;          // Otsu's threshold: stripe pixels are > threshold
    std::uint8_t background = 0;         // mean gray value of the pixels <= threshold
    std::uint16_t blobs_kept = 0;
    std::uint16_t blobs_removed = 0;     // removed by the area filter
    std::uint16_t valid_columns = 0;
    // Dropped, never silently: centres in the region that this laser's sheet cannot image within
    // the depth range (another laser's light, clutter), and pieces behind the seabed line.
    std::uint16_t columns_off_sheet = 0;
    std::uint8_t pieces_behind_seabed = 0;
    // Attribution::SeabedAmbiguous: centres of raised pieces off the pipe segment in the seabeds'
    // rows (either laser's seabed stripe, where the two part with roll or slope): dropped.
    std::uint16_t columns_in_open_seabeds = 0;
    // Columns whose cross-section mixes two surfaces (extraction.md, "Mixed columns"): no centre.
    std::uint16_t columns_mixed = 0;
    std::int32_t seabed_peak_depth_mm = 0;  // depth of the seabed peak on this sheet (attribution); 0: none
    PipeSegment pipe{};                  // valid if status is PipeFound, PipeAtImageEdge or PipeBeyondRegion
    // Columns the walk to the silhouette ends moved each end of the pipe segment outwards ([0]
    // first_column, [1] last_column; pipe holds the moved ends; a skipped gap column keeps what it
    // had) and why each walk stopped.
    std::array<std::uint8_t, 2> pipe_end_added{};
    std::array<PipeEndStop, 2> pipe_end_stop{};

    // Per column u. centre_v_q8: row of the gray-gravity centre, Q23.8 (1/256 px; integer v is a
    // pixel centre); valid where column_class != None. peak: brightest gray value of the centre's
    // cross-section (intensity for the point cloud).
    std::array<std::int32_t, image::kMaxWidth> centre_v_q8{};
    std::array<ColumnClass, image::kMaxWidth> column_class{};
    std::array<std::uint8_t, image::kMaxWidth> peak{};

    [[nodiscard]] bool pipe_segment_known() const {
        return status == StripeStatus::PipeFound || status == StripeStatus::PipeAtImageEdge ||
               status == StripeStatus::PipeBeyondRegion;
    }
};

struct FrameResult {
    FrameStatus status = FrameStatus::NotConfigured;
    std::uint16_t max_sum_row = 0;  // v_l of eq. 2
    std::uint16_t roi_top = 0;      // eq. 2 ROI rows (inclusive)
    std::uint16_t roi_bottom = 0;
    std::uint8_t peak_count = 0;    // minima of T in the ROI, top to bottom
    std::array<std::uint16_t, kMaxRowPeaks> peak_rows{};
    // Which laser each peak was given to (0, 1; -1: none), and how the attribution was decided.
    std::array<std::int8_t, kMaxRowPeaks> peak_laser{};
    Attribution attribution = Attribution::NoPeaks;
    // Set where the extractor refused the attribution's reading: what it was and why.
    Attribution refused_attribution = Attribution::NoPeaks;
    ReadingRefusal refusal = ReadingRefusal::None;
    std::uint8_t unattributed_peaks = 0;  // peaks no laser explains: dropped
    std::uint8_t contested_peaks = 0;     // raised peaks either laser could claim: dropped
    std::array<StripeProfile, 2> stripes{};  // [0] laser 1, [1] laser 2

    // Eq. 5's four image points (p1l, p1r, p2l, p2r) and eq. 8's centroid; valid if FeaturesFound.
    features::BoundaryPoints boundary{};
    features::ImagePointQ8 centroid{};
};

}  // namespace slv::stripe
