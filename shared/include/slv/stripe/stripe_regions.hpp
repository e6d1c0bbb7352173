#pragma once
// Eq. 4: from the minima of T to each laser's stripe region. Which laser a minimum (a row peak)
// belongs to, and whether it is that laser's seabed or a raised surface, follows from the
// calibration's geometry (SheetGeometry), never from distances between peaks: a peak can be laser
// l's only where l's sheet is imaged at a depth inside the range, the two lasers' seabed peaks lie
// at nearly the same depth, and a pipe peak is nearer than its laser's seabed by at least
// min_pipe_height_mm and at most max_pipe_height_mm.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/peak_footprints.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"

namespace slv::stripe {

struct StripeRegion {
    bool found = false;
    bool has_pipe_peak = false;
    std::uint16_t pipe_peak_row = 0;    // v_l1 / v_l2 of eq. 4: the nearest raised peak (valid if has_pipe_peak)
    std::uint16_t seabed_peak_row = 0;
    std::int32_t seabed_depth_mm = -1;  // depth of the seabed peak on this laser's sheet
    // Depth on this laser's sheet of the other laser's seabed peak; -1 if there is none or it is
    // this one's. Where the seabeds' lasers are open (SeabedAmbiguous), that peak may be this
    // laser's seabed instead.
    std::int32_t other_seabed_depth_mm = -1;
    RowRange rows{};                    // the peaks' regions [v - h_t, v + h_t], joined
    // Where the other laser's stripe crosses this one's in the image (a converging sensor's pipe in
    // front of the sheets' crossing on a seabed behind it), this laser's peaks lie on both sides of
    // one of the other's: its region is then two bands of rows, and `rows` spans both.
    std::uint8_t band_count = 0;
    std::array<RowRange, 2> bands{};
};

inline constexpr std::uint8_t kMaxRegionBands = 2;

enum class Attribution : std::uint8_t {
    NoPeaks,         // no row peak that either laser's sheet can produce
    Unique,          // one attribution explains the peaks clearly better than any other
    ResolvedByHint,  // several did; the depth hint (DVL altitude or the previous frame) chose one
    Ambiguous,       // several did and nothing tells them apart: no stripe is attributed
    // Several did, and they differ only in which laser each of the two seabed peaks belongs to
    // (a converging sensor's seabed reading and its mirror beyond the sheets' crossing): every
    // raised peak is attributed, the seabeds are not. The extractor keeps the frame only if each
    // laser's pipe is seen whole and clear of both seabed stripes' rows, and emits no seabed centre.
    SeabedAmbiguous,
    // Several did, and all but one make some laser's pipe a surface that does not bulge towards the
    // camera: a trough (a converging sensor's mirror reading) or a flat seabed piece
    // (pipe_cross_section.hpp).
    ResolvedByCrossSection,
    // No reading's rows part the pipes, but one reading's seabeds do: the two seabed stripes lie at
    // one depth, every other peak between their rows and in front of both (a converging sensor's
    // pipe whose surface passes the sheets' crossing: its two stripes run through each other). The
    // extractor follows the two pipe stripes column by column (crossing_stripes.hpp) and keeps the
    // frame only if each, on its laser's sheet, is a pipe seen across and, on the other's, is not.
    PipesCross,
};
[[nodiscard]] const char* describe(Attribution attribution);

// A seabed depth per laser that an ambiguous attribution may be checked against; -1: none.
struct DepthHint {
    std::int32_t seabed_depth_mm[2] = {-1, -1};
};

// Attribution::PipesCross: the rows between the two seabed stripes, where both pipe stripes lie,
// and the columns of the pipe peaks' footprints.
struct CrossingReading {
    RowRange band{1, 0};
    std::uint16_t first_column = 0;
    std::uint16_t last_column = 0;
    std::uint8_t upper_laser = 0;  // the laser whose seabed stripe lies above the band
};

struct PeakAttribution {
    Attribution status = Attribution::NoPeaks;
    CrossingReading crossing{};  // Attribution::PipesCross only
    std::array<StripeRegion, 2> regions{};      // [0] laser 1, [1] laser 2
    std::array<std::int8_t, kMaxRowPeaks> laser_of_peak{};  // 0, 1, or -1 (not attributed)
    std::uint8_t unattributed_peaks = 0;  // peaks no laser explains (clutter, a surface beyond the range)
    std::uint8_t contested_peaks = 0;     // raised peaks both lasers could claim: left to neither
    // Other readings that fit the geometry, give some peak to the other laser and explain at least
    // half as much as the one taken (summed depths): 0 where the peaks can be read only one way, or
    // the other ways leave most of them out (then the stripes behind a seabed line that the
    // extractor sees are a buried pipe's seabed, not a sign of another reading).
    std::uint8_t other_readings = 0;
};

// Peaks sorted by row. Hypotheses: laser 1's seabed peak a and laser 2's b (or none); every other
// peak goes to the laser for which it is a raised surface whose footprint does not cover that
// laser's seabed peak's (to neither if both or none could claim it). A hypothesis scores the summed
// depths of the peaks it explains. Hypotheses that leave out a stripe the image should show (a
// seabed beyond pair_min_depth_mm with no seabed of the other laser) count only if no other does.
// Readings whose peaks interleave in rows (the stripes cross in the image) give a laser two bands
// of rows, if no laser's peaks fall into more than two runs. Readings rows cannot separate (more
// runs, one peak is both seabeds, a peak either laser could light at one depth) are never used but
// rival the others: if one wins or ties, the frame is Ambiguous. With the image, readings the hint
// leaves open are weighed by their pipes' cross-sections (ResolvedByCrossSection).
[[nodiscard]] PeakAttribution attribute_peaks(const RowPeak* peaks, std::uint8_t count, const PeakFootprints& footprints,
                                              const ExtractionSettings& settings, const SheetGeometry& geometry,
                                              const DepthHint& hint, const image::ImageView* image = nullptr);

}  // namespace slv::stripe
