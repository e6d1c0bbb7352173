#pragma once
// Run-time settings of the stripe extraction (paper Sec. III-B), with their checked ranges.
#include <array>
#include <cstdint>

namespace slv::stripe {

// Where a stripe's segment on the pipe lies in the image relative to its segment on the seabed.
// It follows from how the laser is mounted (paper Fig. 4 has both pipe segments above: "first and
// third" peak); a converging mounting puts one of them below. Derived from the calibration.
enum class PipeSide : std::uint8_t { Above, Below };  // Above = smaller row index v

struct LaserStripeLayout {
    PipeSide pipe_side = PipeSide::Above;
    // Row of this laser's stripe on a flat seabed at the working distance. Only used to tell which
    // laser a lone stripe belongs to, and which stripe is the upper one.
    std::uint16_t nominal_row = 0;
};

// [0] is laser 1, [1] is laser 2 (the numbering of eq. 5).
struct StripeLayout {
    std::array<LaserStripeLayout, 2> lasers{{{PipeSide::Above, 670}, {PipeSide::Above, 350}}};
};

struct ExtractionSettings {
    std::uint16_t image_width = 1280;   // px, 16..1280
    std::uint16_t image_height = 1024;  // px, 16..1024

    // Eq. 2: rows [v_l - h_l, v_l + h_l] around the row of maximum sum hold both stripes.
    std::uint16_t roi_half_width = 512;  // h_l, rows, 1..1023
    // Eq. 3: half-width n of the second-order difference of the row sums.
    std::uint8_t diff_half_width = 4;  // n, rows, 1..32
    // Eq. 4: half-width of a stripe region around a minimum of T.
    std::uint16_t region_half_width = 40;  // h_t, rows, 2..255
    // Two minima of T closer than this are one peak (the deeper one is kept).
    std::uint16_t min_peak_separation = 8;  // rows, 1..255
    // A row is a peak when its sum exceeds the mean of its 2n neighbours by this much.
    std::uint32_t min_peak_excess = 1500;  // DN (sum over a row), 1..326400
    // Largest image offset between a stripe's pipe and seabed segments; peaks farther apart
    // belong to different stripes.
    std::uint16_t max_pipe_offset = 160;  // rows, 1..1023

    // Segmentation inside a stripe region.
    std::uint8_t min_contrast = 16;       // DN: Otsu's two class means must differ by this, 1..255
    // Otsu's histogram takes every k-th row of the region: a stripe is several rows thick, so both
    // classes are still sampled, and on the device the histogram is the costliest step. 1..4.
    std::uint8_t otsu_row_step = 3;
    // Low threshold of the hysteresis, as a fraction of the way from the background mean up to
    // Otsu's threshold: Q0.8, 0..256 (256 = Otsu's threshold alone).
    std::uint16_t low_threshold_q8 = 128;
    std::uint16_t min_blob_area = 10;     // px: smaller 8-connected blobs are noise, 1..4096
    std::uint8_t max_stripe_thickness = 32;  // px: longest vertical run taken as a stripe cross-section, 2..64
    std::uint8_t centre_fringe = 2;       // px beyond the thresholded run that add to the centre, 0..8

    // Splitting a stripe's centre profile into pieces and finding its pipe segment.
    std::uint8_t piece_jump = 3;          // px: a larger step between neighbouring columns starts a piece, 1..64
    std::uint8_t max_column_gap = 8;      // columns without a centre tolerated inside a piece, 0..64
    std::uint8_t min_pipe_offset = 6;     // px: displacement towards the pipe side that puts a piece on the pipe, 1..255
    std::uint16_t min_pipe_columns = 16;  // columns: shortest pipe segment accepted, 2..1280

    StripeLayout layout{};
};

// Result of checking settings: ok, or the field at fault and why.
struct SettingsCheck {
    bool ok = true;
    const char* field = "";
    const char* reason = "";
};

[[nodiscard]] SettingsCheck validate(const ExtractionSettings& settings);

}  // namespace slv::stripe
