#pragma once
// Splits a stripe's centre profile into continuous pieces, finds the seabed under the stripe and
// the pieces raised above it, and the pipe segment whose two ends are eq. 5's boundary points.
//
// Every centre is first put on the laser's sheet: (s, w) = (x/z, 1/z) from the calibration's
// compact sheet table. On a sheet, a seabed plane is a straight line w = w0 + b (s - s0) (exactly
// for a planar sheet, to a fraction of a millimetre for the refracted one), however refraction
// bows the stripe in the image and roll, pitch or slope tilt it. So the seabed is found as the
// line that most pieces lie on with no piece behind it, on both sides of a pipe, and a piece is
// raised when it lies min_pipe_height_mm or more in front of that line.
#include <array>
#include <cstdint>

#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::stripe {

enum class PieceClass : std::uint8_t {
    Seabed,        // on the seabed line
    Raised,        // min_pipe_height_mm or more in front of it: the pipe
    Between,       // in front of the seabed, but less than min_pipe_height_mm (a stone, a low edge)
    BehindSeabed,  // behind the seabed line: not this laser's seabed (dropped, counted)
};

struct StripePiece {
    std::uint16_t first = 0;  // columns, inclusive
    std::uint16_t last = 0;
    std::uint16_t columns = 0;  // columns with a centre on this laser's sheet
    PieceClass piece_class = PieceClass::Seabed;
    // Fit sums in s' = s >> 14 (Q16) and w' = w >> 12 (Q24 per mm): |s'| < 2^16, w' < 2^19
    // (z > 32 mm); over <= 1280 columns sums of s'^2 < 2^43 and of s' w' < 2^46.
    std::int64_t sum_s = 0, sum_w = 0, sum_ss = 0, sum_sw = 0;
    std::int32_t s_first = 0, s_last = 0;  // s' of the first and last columns
};

// The seabed line in (s', w'): w' = w0 + slope (s' - s0), slope Q16.
struct SeabedLine {
    bool found = false;
    std::int32_t s0 = 0;
    std::int32_t w0 = 0;
    std::int64_t slope_q16 = 0;
    [[nodiscard]] std::int64_t at(std::int32_t s) const { return w0 + ((std::int64_t{s} - s0) * slope_q16) / 65536; }
};

struct PieceSettings {
    std::uint8_t piece_jump = 3;       // px
    std::uint8_t max_column_gap = 8;   // columns
    std::uint16_t min_pipe_columns = 16;
    std::uint8_t seabed_tolerance_mm = 4;
    std::uint8_t min_pipe_height_mm = 10;
    std::uint16_t min_depth_mm = 250;
    std::uint16_t max_depth_mm = 1200;
    std::int32_t seabed_depth_mm = -1;  // the seabed peak's depth: a starting line (-1: none)
    // A seabed line candidate more than this in front of the seabed peak's depth is the raised
    // surface the attribution told from the seabed (a wide pipe's top), not the seabed.
    std::uint16_t max_seabed_step_mm = 120;
    // The seabed peak's laser is not known (Attribution::SeabedAmbiguous): the seabed stripe in
    // this laser's rows may be the other laser's, which on this sheet fits no line. Where no line
    // fits, the level line at seabed_depth_mm is taken if no piece lies behind it, so that the
    // pipe still stands out (the extractor keeps the frame only if the pipe is seen whole and
    // clear of the seabeds, and drops the seabed centres).
    bool seabed_laser_open = false;
    // The seabed is the level line at seabed_depth_mm, fitted to nothing: the seabed peak taken
    // lies outside this laser's region (the other laser's rows, where the seabeds' lasers are open
    // and that peak is this laser's seabed in the traded reading).
    bool seabed_level_only = false;
    // With seabed_level_only: the line the first search took for the seabed (the other laser's
    // seabed stripe on this sheet). Pieces on it are that stripe: seabed, not raised.
    SeabedLine other_stripe{};
    // With seabed_laser_open: the rows around the seabed peak (top > bottom: none), where either
    // laser's seabed stripe may lie. Raised pieces in them at a pipe segment's ends are a seabed
    // stripe, not the flank. With seabed_level_only and no other_stripe line (the other laser's
    // seabed stripe, bowed by refraction, fits no line on this sheet), pieces in them are that
    // stripe too. A piece whose first or last columns lie in them and whose others do not is split
    // where it leaves them (a pipe's arc that runs on into a seabed stripe without a jump).
    RowRange seabed_peak_rows{1, 0};
};

inline constexpr std::uint8_t kMaxPieces = 64;

// Sheet coordinates as the pipe search keeps them: s' = s_q30 >> 14 (Q16), w' = w_q36 >> 12 (Q24 per mm).
inline constexpr int kSheetShiftS = 14;
inline constexpr int kSheetShiftW = 12;

// Height in mm Q4 of a point at w' in front of a seabed line's w_line: z_line - z =
// 2^24 (w - w_line) / (w w_line), with z = 2^24 / w', so h_q4 = (dw 2^12) / (w w_line 2^-16).
// One 32-bit division (the Cortex-M7 has it in hardware; a 64-bit one is a library call): w' < 2^19
// (z > 32 mm) gives w w_line 2^-16 < 2^22, exact to 2^-16 relative at the far end of the range
// (z = 1200 mm: about 3000). Within a depth range from 64 mm on, |dw| < 2^24 / 64 = 2^18; it is
// clamped there so that dw 2^12 < 2^31 for any input.
[[nodiscard]] inline std::int32_t height_q4(std::int64_t w, std::int64_t w_line) {
    if (w <= 0 || w_line <= 0) return 0;
    constexpr std::int64_t kMaxDw = std::int64_t{1} << 18;
    std::int64_t dw = w - w_line;
    dw = dw > kMaxDw ? kMaxDw : (dw < -kMaxDw ? -kMaxDw : dw);
    const auto den = static_cast<std::int32_t>((w * w_line) >> 16);
    if (den <= 0) return 0;
    return static_cast<std::int32_t>(dw * 4096) / den;
}

// height_q4(w, line.at(s)) bit for bit, for many columns over one line: the line's terms stay in
// registers, and where the slope fits 32 bits the products are 32 x 32 -> 64 bits (one SMULL on
// the M7) instead of 64 x 64. Exact because s' = s_q30 >> 14 and s0 (a mean of s' values) lie in
// [-2^17, 2^17), so s - s0 fits 32 bits; w_line is taken narrow only where it is below 2^31.
class HeightOverLine {
public:
    explicit HeightOverLine(const SeabedLine& line)
        : s0_(line.s0),
          w0_(line.w0),
          slope_(line.slope_q16),
          narrow_(line.slope_q16 >= -(std::int64_t{1} << 31) && line.slope_q16 < (std::int64_t{1} << 31)) {}

    [[nodiscard]] std::int32_t operator()(std::int32_t s, std::int32_t w) const {
        if (!narrow_) return height_q4(w, w0_ + ((std::int64_t{s} - s0_) * slope_) / 65536);
        const std::int64_t product = std::int64_t{s - s0_} * static_cast<std::int32_t>(slope_);  // < 2^49
        const std::int64_t w_line = w0_ + product / 65536;
        if (w <= 0 || w_line <= 0) return 0;
        if (w_line >= (std::int64_t{1} << 31)) return height_q4(w, w_line);
        const auto wl = static_cast<std::uint32_t>(w_line);
        constexpr std::int32_t kMaxDw = std::int32_t{1} << 18;
        // w, w_line in (0, 2^31): w - w_line fits 32 bits.
        std::int32_t dw = w - static_cast<std::int32_t>(wl);
        dw = dw > kMaxDw ? kMaxDw : (dw < -kMaxDw ? -kMaxDw : dw);
        const auto den = static_cast<std::int32_t>((std::uint64_t{static_cast<std::uint32_t>(w)} * wl) >> 16);
        if (den <= 0) return 0;
        return (dw * 4096) / den;
    }

private:
    std::int32_t s0_;
    std::int64_t w0_;
    std::int64_t slope_;
    bool narrow_;
};

struct PipeSearch {
    StripeStatus status = StripeStatus::NotFound;
    PipeSegment segment{};
    SeabedLine seabed{};
    std::uint16_t columns_off_sheet = 0;  // centres this laser's sheet cannot image within the depth range
    std::uint8_t pieces_behind_seabed = 0;
    std::uint16_t columns_behind_seabed = 0;  // the columns of those pieces
    // Columns behind the line the piece search chose, before a buried pipe's refit may have moved
    // it: what the extraction weighs as evidence that the stripe is not this laser's.
    std::uint16_t columns_behind_first_line = 0;
    std::uint8_t piece_count = 0;
    std::array<StripePiece, kMaxPieces> pieces{};
    // Sheet coordinates of each column's centre (s' and w' as in StripePiece), valid where on_sheet.
    std::array<std::int32_t, image::kMaxWidth> s{};
    std::array<std::int32_t, image::kMaxWidth> w{};
    std::array<bool, image::kMaxWidth> on_sheet{};
    // Scratch of the buried-pipe search: each column's height above the seabed line, Q4 mm.
    std::array<std::int32_t, image::kMaxWidth> height{};
};

// Classifies every centre of one laser's stripe and finds its pipe segment: the widest run of
// consecutive raised pieces. Writes each column's class into `classes` (None for a centre not on
// the sheet or behind the seabed).
void find_pipe_segment(const ColumnCentres& centres, std::uint16_t width, const triangulation::CompactSheetTable& sheet,
                       const PieceSettings& settings, PipeSearch& search, std::array<ColumnClass, image::kMaxWidth>& classes);

// True if the pipe segment stands higher above the seabed line at its ends than in its middle by
// min_height_mm or more (mean heights over its first, middle and last fifths of pipe columns). A
// pipe's stripe is nearest in its middle (its top) and falls towards the silhouette on both sides;
// a "pipe" nearest at its ends is another laser's stripe read on this laser's sheet (a converging
// sensor's pipe, seen through the other sheet, turns into a trough).
[[nodiscard]] bool segment_nearest_at_ends(const PipeSearch& search, const std::array<ColumnClass, image::kMaxWidth>& classes,
                                           std::uint8_t min_height_mm);

}  // namespace slv::stripe
