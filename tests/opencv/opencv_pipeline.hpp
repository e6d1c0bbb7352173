#pragma once
// The stripe extraction of paper Sec. III-B (row sums, eq. 2 ROI, eq. 3 T, eq. 4 regions, Otsu,
// 8-connected components with hysteresis and the area filter, per-column gray-gravity centres)
// written with OpenCV and double precision, apart from the fixed-point core in shared/. It is
// the cross-check reference for the core and the OpenCV baseline of the benchmark.
//
// Shared with the core: only the settings type, the ColumnState names, attribute_peaks (eq. 4's
// attribution of the minima of T to the two lasers by the calibration's sheet geometry: integer
// bookkeeping, no image processing) and the compact sheet tables' lookup, which tells whether a
// centre lies where its laser's sheet is imaged within the depth range (the core drops the others).
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"
#include "slv/stripe/stripe_regions.hpp"

namespace slv::opencv_reference {

struct ReferenceComponent {
    int area = 0;       // pixels (cv::CC_STAT_AREA)
    int brightest = 0;  // brightest gray value in the component
    bool kept = false;  // area >= min_blob_area and brightest > Otsu's threshold
};

struct ReferenceColumn {
    stripe::ColumnState state = stripe::ColumnState::Empty;
    double centre_v = 0.0;  // gray-gravity row of the centre where Valid
    int peak = 0;           // brightest gray value of the cross-section (0 where Empty)
    // Where Valid: the centre lies where this laser's sheet is imaged within the depth range.
    bool on_sheet = false;
};

struct ReferenceStripe {
    bool region_found = false;
    int top = 0;  // region rows, inclusive
    int bottom = 0;
    bool separable = false;  // the region holds more than one gray value
    // From every otsu_row_step-th row of the region, as the core samples it:
    int otsu = 0;            // cv::threshold(THRESH_OTSU): stripe pixels are > otsu
    int background_mean = 0; // rounded mean of the sampled pixels <= otsu
    int foreground_mean = 0; // rounded mean of the sampled pixels > otsu
    bool has_contrast = false;  // foreground - background >= min_contrast: components were labelled
    int low = 0;             // hysteresis low threshold: components grow over pixels > low
    int seed = 0;            // a kept component holds a pixel > seed: min(otsu, background + 2 min_contrast), >= low
    cv::Mat labels;          // CV_32S, region-sized, from connectedComponentsWithStats (0 = background)
    std::vector<ReferenceComponent> components;  // index = label - 1
    std::vector<ReferenceColumn> columns;        // one per image column (empty if !has_contrast)
    int columns_off_sheet = 0;  // Valid columns whose centre is not on this laser's sheet
};

struct ReferenceResult {
    cv::Mat row_sums;  // CV_64F, height x 1
    int max_sum_row = 0;
    int roi_top = 0;
    int roi_bottom = 0;
    cv::Mat second_difference;  // CV_64F, height x 1: eq. 3's T; 0 where the window leaves the image or the ROI
    std::vector<stripe::RowPeak> peaks;  // minima of T, sorted by row
    stripe::PeakAttribution attribution;  // attribute_peaks with no depth hint
    std::array<ReferenceStripe, 2> stripes;  // [0] laser 1, [1] laser 2
};

// Runs the whole reference on an 8-bit single-channel frame, with the core's sheet geometry (the
// caller keeps the tables alive). `result` is reused between calls so the benchmark does not time
// allocation of buffers OpenCV can keep.
void run_reference_pipeline(const cv::Mat& frame, const stripe::ExtractionSettings& settings,
                            const stripe::SheetGeometry& geometry, ReferenceResult& result);

// Pieces of the pipeline, exposed for the cross-check tests.
// Rows 0, step, 2 step, ... of `image` as a strided view (no copy): the rows Otsu's histogram samples.
[[nodiscard]] cv::Mat every_nth_row(const cv::Mat& image, int step);
// Every step-th column of an image from column 0, as a copy (a column sampling has no view).
[[nodiscard]] cv::Mat every_nth_column(const cv::Mat& image, int step);
// Otsu's threshold as cv::threshold(THRESH_OTSU) returns it (foreground is gray > threshold).
[[nodiscard]] int otsu_threshold_opencv(const cv::Mat& region);
// 256-bin gray histogram of an 8-bit image (cv::calcHist; CV_32F counts, exact below 2^24).
[[nodiscard]] cv::Mat gray_histogram(const cv::Mat& image);
// Mean gray value of the histogram's bins [lo, hi], rounded half up; -1 if they are empty.
[[nodiscard]] int rounded_mean_of_bins(const cv::Mat& histogram, int lo, int hi);
// Low threshold of the hysteresis: background + (otsu - background) * q8 / 256, rounded half up.
[[nodiscard]] int low_threshold(int background, int otsu, int low_threshold_q8);
// Seed threshold of the hysteresis: Otsu's, capped at two contrasts above the background, not below low.
[[nodiscard]] int seed_threshold(int background, int otsu, int low, int min_contrast);

}  // namespace slv::opencv_reference
