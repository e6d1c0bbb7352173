#pragma once
// Eq. 5's boundary points at the pipe's true silhouette ends. The pipe segment of find_pipe_segment
// ends where the stripe on the pipe's flank, lit at grazing incidence, drops below the hysteresis'
// low threshold, a few columns inside the pipe's silhouette (or where its lower flank, less than
// min_pipe_height_mm above the seabed, was classed with the seabed). From each end of the segment
// this walks outwards column by column along the pipe's curve: in each column it looks for a
// stripe cross-section near the row extrapolated from the last two centres, standing above the
// column's local background, and takes its gray-gravity centre; it stops at the first column
// without one, off the curve, off the sheet, or on the seabed line.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/pipe_segment.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::stripe {

struct EndSettings {
    std::uint8_t max_columns = 32;        // columns an end moves at most (<= 255 - max_gap)
    std::uint8_t max_gap = 1;             // columns without a cross-section skipped inside the walk
    std::uint8_t search_rows = 4;         // rows either side of the extrapolated row searched for the peak
    std::uint8_t centre_rows = 4;         // rows either side of the peak in the gray-gravity centre
    // The cross-section's 3-row sum at its peak must exceed 3 x the local background (the mean of
    // the 4 pixels 2 and 3 rows beyond the centre window, both sides) by this much plus the
    // background's spread (the two neighbouring pairs' differences), DN. The extractor sets it
    // from the stripe's contrast, between 6 and min_centre_excess: in turbid water the flank fades
    // to a few DN before the silhouette (at 12 DN the ends stayed 1-3 columns inside), while a
    // bright stripe spills that much into the column beyond its silhouette.
    std::uint8_t min_excess = 6;
    // A column taken with less excess than this (plus the spread) moves the end but gives no
    // centre, nor does the column just inside it: the gray-gravity centre of so faint a
    // cross-section is too rough for the profile (keeping them raised the clean images' centre RMS
    // from 0.016 to 0.020 px).
    std::uint8_t min_centre_excess = 12;
    // A faint cross-section must lie this near the extrapolated row (1/256 px): noise peaks
    // anywhere within the search rows, so a faint peak off the curve is noise more likely.
    std::uint16_t max_faint_offset_q8 = 256;
    std::uint16_t max_offset_q8 = 768;    // 1/256 px: a centre farther from the extrapolated row is off the curve
    std::uint8_t seabed_tolerance_mm = 4; // a centre within this of the seabed line is the seabed
    // A flank that comes down to the seabed line (a buried pipe, or a lower flank the camera sees)
    // ends where it meets the seabed, not where it drops below seabed_tolerance_mm: below that the
    // walk goes on while the centre stands at least foot_height_q4 (Q4 mm) above the line, for at
    // most max_foot_columns columns.
    std::uint8_t foot_height_q4 = 16;
    std::uint8_t max_foot_columns = 8;
    std::uint16_t min_depth_mm = 250;     // the depth range of a centre on the sheet
    std::uint16_t max_depth_mm = 1200;
    // The seabed's laser is open (Attribution::SeabedAmbiguous): the seabed line may be the other
    // laser's seabed stripe read on this sheet, and a pipe in front of the true seabed may run on
    // behind it. Then only a run of more than max_line_columns centres on the line is the seabed;
    // columns on the line are skipped, and the walk goes on behind it, up to max_open_columns.
    bool seabed_open = false;
    std::uint8_t max_line_columns = 3;
    std::uint8_t max_open_columns = 96;   // <= 255 - max_line_columns - max_gap
    // With seabed_open: the rows of the seabed stripe around the seabed peak (top > bottom: none).
    // A walk that takes more than max_row_columns centres in a row in them, each within 1.5 px of
    // the first, follows a seabed stripe (the other laser's, which on this sheet is no seabed
    // line): the end goes back to where the flank joined it (PipeEndStop::SeabedStripe), unless
    // the flank's curve goes on past it (OffCurve).
    RowRange seabed_rows{1, 0};
    std::uint8_t max_row_columns = 12;  // >= 4
};

struct PipeEnds {
    // Columns each end moved outwards ([0] first_column, [1] last_column): the columns taken and the
    // gaps between them.
    std::array<std::uint8_t, 2> added{};
    std::array<PipeEndStop, 2> stop{};
};

// Moves the ends of search.segment outwards (search.status must say the segment is known).
// Every column taken gets its centre and peak in `centres` (state Valid), its sheet coordinates in
// `search`, and class Pipe in `classes`; the segment's ends move to the last column taken. The
// image must be the one `centres` came from, and `region` its stripe region.
void extend_pipe_ends(const image::ImageView& image, RowRange region, const triangulation::CompactSheetTable& sheet,
                      const EndSettings& settings, PipeSearch& search, ColumnCentres& centres,
                      std::array<ColumnClass, image::kMaxWidth>& classes, PipeEnds& ends);

}  // namespace slv::stripe
