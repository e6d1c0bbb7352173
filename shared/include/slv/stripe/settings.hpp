#pragma once
// Run-time settings of the stripe extraction (paper Sec. III-B), with their checked ranges.
#include <array>
#include <cstdint>

namespace slv::stripe {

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
    // Depth range (camera z, mm) in which a laser's stripe can be seen: derived from the calibration.
    // A centre is attributed to a laser only where that laser's sheet images it at a depth inside
    // this range (its compact sheet table has a cell there). 32..8000 mm, min < max.
    std::uint16_t min_depth_mm = 250;
    std::uint16_t max_depth_mm = 1200;
    // From this depth on both stripes are in the image (the calibration's visible range): a seabed
    // under one laser at least this far away means the other laser's stripe should be seen too, so
    // an attribution that leaves it out cannot rival one that has both. Below max_depth_mm; at or
    // below min_depth_mm both stripes are expected at every depth.
    std::uint16_t pair_min_depth_mm = 250;
    // Largest depth difference between the two lasers' seabed stripes (seabed slope, roll and
    // pitch over the distance between the sheets): larger differences are not one seabed. 1..4000 mm.
    std::uint16_t max_seabed_step_mm = 120;
    // A row peak farther than this in front of a laser's seabed is not that laser's pipe. 1..4000 mm.
    // The envelope's tallest pipe tops stand 300 mm over the seabed under the camera; where a
    // converging sheet meets it, ahead of or behind the camera, a rising leg on a sloping seabed
    // under a pitched camera stands up to about 330 mm (slv-envelope --seed 2, rising-leg #47):
    // 360 keeps a margin. A lower bound (320 until this commit) left such a frame only its mirror.
    std::uint16_t max_pipe_height_mm = 360;
    // A second attribution of the row peaks to the lasers that explains at least this fraction of
    // what the best one explains makes the frame ambiguous (Q0.8, 1..256; 256: only exact ties).
    std::uint16_t ambiguity_ratio_q8 = 224;
    // How far a pipe's stripe bulges towards the camera at least, over its half-width (Q8, 1..256,
    // pipe_cross_section.hpp): readings the hint leaves open are told apart where only one gives
    // both lasers' pipes this much bulge and every other makes one of them bulge less (a trough).
    // A pipe seen whole: about 0.5-0.8; a crown buried to a tenth of its diameter: about 0.3.
    std::uint16_t min_pipe_bulge_q8 = 64;  // 0.25
    // The error a depth hint (the DVL's altitude, or the previous frame's seabed) may have: its
    // tolerance is hint_tolerance_mm plus hint_tolerance_permille of the hinted depth. The hint
    // decides an ambiguous attribution for the reading nearest to it if that one lies within the
    // tolerance and every conflicting reading at least one tolerance farther: a wrong choice then
    // needs an error above the tolerance. The defaults, 20 mm + 6 % (56 mm at 600 mm, 92 mm at
    // 1200 mm), are 3.5 sigma of a DVL whose altitude errs by 2 % of range and 10 mm (1 sigma each).
    // mm 1..1000, per mille 0..500; and for how many frames the previous frame's seabed stays a
    // hint (0: never).
    std::uint16_t hint_tolerance_mm = 20;
    std::uint16_t hint_tolerance_permille = 60;
    std::uint8_t hint_max_age_frames = 10;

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
    std::uint16_t min_pipe_columns = 16;  // columns: shortest pipe segment accepted, 2..1280
    // The seabed under a stripe is a straight line in the sheet's (s = x/z, w = 1/z): the image of
    // a plane on that sheet, with refraction, roll, pitch and slope. Columns within this distance
    // (along z) of the line are seabed, 1..255 mm.
    std::uint8_t seabed_tolerance_mm = 4;
    // A piece at least this much nearer than the seabed is raised: the pipe, 1..255 mm.
    std::uint8_t min_pipe_height_mm = 10;
};

// Result of checking settings: ok, or the field at fault and why.
struct SettingsCheck {
    bool ok = true;
    const char* field = "";
    const char* reason = "";
};

[[nodiscard]] SettingsCheck validate(const ExtractionSettings& settings);

}  // namespace slv::stripe
