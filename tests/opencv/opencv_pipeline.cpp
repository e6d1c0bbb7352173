#include "opencv_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "slv/stripe/otsu.hpp"
#include "slv/stripe/stripe_regions.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::opencv_reference {
namespace {

// Eq. 2: the first row of largest sum (minMaxLoc scans in order and keeps the first maximum).
void find_roi(const stripe::ExtractionSettings& settings, ReferenceResult& result) {
    cv::Point max_location;
    cv::minMaxLoc(result.row_sums, nullptr, nullptr, nullptr, &max_location);
    const int height = result.row_sums.rows;
    result.max_sum_row = max_location.y;
    result.roi_top = std::max(0, result.max_sum_row - settings.roi_half_width);
    result.roi_bottom = std::min(height - 1, result.max_sum_row + settings.roi_half_width);
}

// Eq. 3 with an unnormalised box filter: T = box_{2n+1}(s) - (2n+1) s. Integers below 2^53 are
// exact in double, so T is exact. Rows whose window leaves the image, and rows outside the ROI, are 0.
void second_difference(const stripe::ExtractionSettings& settings, ReferenceResult& result) {
    const int n = settings.diff_half_width;
    const int height = result.row_sums.rows;
    cv::Mat window_sums;
    cv::boxFilter(result.row_sums, window_sums, CV_64F, cv::Size(1, 2 * n + 1), cv::Point(-1, -1), false,
                  cv::BORDER_CONSTANT);
    result.second_difference = window_sums - (2.0 * n + 1.0) * result.row_sums;
    const int first = std::max(result.roi_top, n);
    const int last = std::min(result.roi_bottom, height - 1 - n);
    for (int v = 0; v < height; ++v) {
        if (v < first || v > last) {
            result.second_difference.at<double>(v) = 0.0;
        }
    }
}

// Minima of T in the ROI at least min_depth deep with no deeper (or equally deep, earlier) row
// within +-separation; the kMaxRowPeaks deepest (earlier first on ties), sorted by row.
void find_peaks(const stripe::ExtractionSettings& settings, ReferenceResult& result) {
    const cv::Mat& t = result.second_difference;
    const double min_depth = 2.0 * settings.diff_half_width * settings.min_peak_excess;
    const int separation = settings.min_peak_separation;
    result.peaks.clear();
    for (int i = result.roi_top; i <= result.roi_bottom; ++i) {
        const double ti = t.at<double>(i);
        if (ti > -min_depth) {
            continue;
        }
        bool is_minimum = true;
        const int lo = std::max(result.roi_top, i - separation);
        const int hi = std::min(result.roi_bottom, i + separation);
        for (int j = lo; j <= hi && is_minimum; ++j) {
            const double tj = t.at<double>(j);
            is_minimum = !(tj < ti || (tj == ti && j < i));
        }
        if (is_minimum) {
            result.peaks.push_back(stripe::RowPeak{static_cast<std::uint16_t>(i), static_cast<std::int32_t>(-ti)});
        }
    }
    std::stable_sort(result.peaks.begin(), result.peaks.end(),
                     [](const stripe::RowPeak& a, const stripe::RowPeak& b) { return a.depth > b.depth; });
    if (result.peaks.size() > stripe::kMaxRowPeaks) {
        result.peaks.resize(stripe::kMaxRowPeaks);
    }
    std::sort(result.peaks.begin(), result.peaks.end(),
              [](const stripe::RowPeak& a, const stripe::RowPeak& b) { return a.row < b.row; });
}

void label_components(const cv::Mat& region, const stripe::ExtractionSettings& settings, ReferenceStripe& stripe) {
    cv::Mat mask;
    cv::threshold(region, mask, stripe.low, 255, cv::THRESH_BINARY);  // pixels > low
    cv::Mat stats;
    cv::Mat centroids;
    const int count = cv::connectedComponentsWithStats(mask, stripe.labels, stats, centroids, 8, CV_32S);
    stripe.components.assign(static_cast<std::size_t>(std::max(count - 1, 0)), ReferenceComponent{});
    for (int label = 1; label < count; ++label) {
        stripe.components[static_cast<std::size_t>(label - 1)].area = stats.at<int>(label, cv::CC_STAT_AREA);
    }
    for (int r = 0; r < region.rows; ++r) {
        const std::uint8_t* gray = region.ptr<std::uint8_t>(r);
        const int* label = stripe.labels.ptr<int>(r);
        for (int u = 0; u < region.cols; ++u) {
            if (label[u] > 0) {
                int& brightest = stripe.components[static_cast<std::size_t>(label[u] - 1)].brightest;
                brightest = std::max(brightest, int{gray[u]});
            }
        }
    }
    for (ReferenceComponent& component : stripe.components) {
        component.kept = component.area >= settings.min_blob_area && component.brightest > stripe.seed;
    }
}

// The cross-section rule of the core's column_centres, restated: in each column the brightest
// pixel of the largest kept component (upper on ties), the vertical run of pixels > low around
// it, Thick / Clipped checks, then the gray-gravity centre over the run widened by the fringe.
void column_centres(const cv::Mat& region, const stripe::ExtractionSettings& settings, ReferenceStripe& stripe) {
    const int width = region.cols;
    std::vector<int> best_area(static_cast<std::size_t>(width), 0);
    std::vector<int> best_value(static_cast<std::size_t>(width), 0);
    std::vector<int> best_row(static_cast<std::size_t>(width), 0);
    for (int r = 0; r < region.rows; ++r) {
        const std::uint8_t* gray = region.ptr<std::uint8_t>(r);
        const int* label = stripe.labels.ptr<int>(r);
        for (int u = 0; u < width; ++u) {
            if (label[u] == 0) {
                continue;
            }
            const ReferenceComponent& component = stripe.components[static_cast<std::size_t>(label[u] - 1)];
            const auto c = static_cast<std::size_t>(u);
            if (component.kept && (component.area > best_area[c] ||
                                   (component.area == best_area[c] && gray[u] > best_value[c]))) {
                best_area[c] = component.area;
                best_value[c] = gray[u];
                best_row[c] = r;
            }
        }
    }
    const int last_row = region.rows - 1;
    const int fringe = settings.centre_fringe;
    stripe.columns.assign(static_cast<std::size_t>(width), ReferenceColumn{});
    for (int u = 0; u < width; ++u) {
        const auto c = static_cast<std::size_t>(u);
        if (best_area[c] == 0) {
            continue;
        }
        ReferenceColumn& column = stripe.columns[c];
        int top = best_row[c];
        int bottom = top;
        while (top > 0 && region.at<std::uint8_t>(top - 1, u) > stripe.low) {
            --top;
        }
        while (bottom < last_row && region.at<std::uint8_t>(bottom + 1, u) > stripe.low) {
            ++bottom;
        }
        for (int r = top; r <= bottom; ++r) {
            column.peak = std::max(column.peak, int{region.at<std::uint8_t>(r, u)});
        }
        if (bottom - top + 1 > settings.max_stripe_thickness) {
            column.state = stripe::ColumnState::Thick;
            continue;
        }
        if (top == 0 || bottom == last_row) {
            column.state = stripe::ColumnState::Clipped;
            continue;
        }
        double sum_w = 0.0;
        double sum_vw = 0.0;
        for (int r = std::max(0, top - fringe); r <= std::min(last_row, bottom + fringe); ++r) {
            const double w = std::max(0.0, static_cast<double>(region.at<std::uint8_t>(r, u)) - stripe.background_mean);
            sum_w += w;
            sum_vw += (stripe.top + r) * w;
        }
        if (sum_w > 0.0) {
            column.state = stripe::ColumnState::Valid;
            column.centre_v = sum_vw / sum_w;
        }
    }
}

// Whether each Valid centre lies where the laser's sheet is imaged at a depth within the range:
// the table has a cell there and 1/z is within [1/max_depth, 1/min_depth] (as the core tests it).
void mark_on_sheet(const triangulation::CompactSheetTable& sheet, const stripe::ExtractionSettings& settings,
                   ReferenceStripe& stripe) {
    const std::int64_t w_near = (std::int64_t{1} << 36) / settings.min_depth_mm;
    const std::int64_t w_far = (std::int64_t{1} << 36) / settings.max_depth_mm;
    stripe.columns_off_sheet = 0;
    for (std::size_t u = 0; u < stripe.columns.size(); ++u) {
        ReferenceColumn& column = stripe.columns[u];
        if (column.state != stripe::ColumnState::Valid) {
            continue;
        }
        triangulation::SheetCoordinates c{};
        const auto u_q8 = static_cast<std::int32_t>(u << 8);
        const auto v_q8 = static_cast<std::int32_t>(std::lround(column.centre_v * 256.0));
        column.on_sheet = triangulation::lookup_sheet(sheet, u_q8, v_q8, c) == triangulation::CompactLookupStatus::Ok &&
                          c.w_q36 <= w_near && c.w_q36 >= w_far;
        stripe.columns_off_sheet += column.on_sheet ? 0 : 1;
    }
}

void extract_stripe(const cv::Mat& frame, const stripe::StripeRegion& found, const stripe::ExtractionSettings& settings,
                    const triangulation::CompactSheetTable& sheet, ReferenceStripe& stripe) {
    cv::Mat labels = stripe.labels;  // keeps its buffer from frame to frame
    stripe = ReferenceStripe{};
    stripe.labels = labels;
    stripe.region_found = found.found;
    if (!found.found) {
        return;
    }
    stripe.top = found.rows.top;
    stripe.bottom = found.rows.bottom;
    const cv::Mat region = frame.rowRange(stripe.top, stripe.bottom + 1);
    double min_gray = 0.0;
    double max_gray = 0.0;
    cv::minMaxLoc(region, &min_gray, &max_gray);
    stripe.separable = min_gray != max_gray;
    if (!stripe.separable) {
        return;
    }
    // Otsu's threshold and the class means from the pixels the core samples (every otsu_row_step-th
    // row, every kOtsuColumnStep-th column).
    const cv::Mat sampled = every_nth_column(every_nth_row(region, settings.otsu_row_step), slv::stripe::kOtsuColumnStep);
    stripe.otsu = otsu_threshold_opencv(sampled);
    const cv::Mat histogram = gray_histogram(sampled);
    stripe.background_mean = rounded_mean_of_bins(histogram, 0, stripe.otsu);
    stripe.foreground_mean = rounded_mean_of_bins(histogram, stripe.otsu + 1, 255);
    stripe.has_contrast = stripe.foreground_mean - stripe.background_mean >= settings.min_contrast;
    if (!stripe.has_contrast) {
        return;
    }
    stripe.low = low_threshold(stripe.background_mean, stripe.otsu, settings.low_threshold_q8);
    stripe.seed = seed_threshold(stripe.background_mean, stripe.otsu, stripe.low, settings.min_contrast);
    label_components(region, settings, stripe);
    column_centres(region, settings, stripe);
    mark_on_sheet(sheet, settings, stripe);
}

}  // namespace

cv::Mat every_nth_row(const cv::Mat& image, int step) {
    CV_Assert(step >= 1);
    const int rows = (image.rows + step - 1) / step;
    return cv::Mat(rows, image.cols, image.type(), image.data, image.step[0] * static_cast<std::size_t>(step));
}

cv::Mat every_nth_column(const cv::Mat& image, int step) {
    CV_Assert(step >= 1 && image.type() == CV_8UC1);
    cv::Mat out(image.rows, (image.cols + step - 1) / step, CV_8UC1);
    for (int v = 0; v < image.rows; ++v) {
        for (int k = 0; k < out.cols; ++k) out.at<std::uint8_t>(v, k) = image.at<std::uint8_t>(v, k * step);
    }
    return out;
}

int otsu_threshold_opencv(const cv::Mat& region) {
    cv::Mat binary;
    return static_cast<int>(cv::threshold(region, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU));
}

cv::Mat gray_histogram(const cv::Mat& image) {
    const int channels[] = {0};
    const int bins[] = {256};
    const float range[] = {0.0F, 256.0F};
    const float* ranges[] = {range};
    cv::Mat histogram;
    cv::calcHist(&image, 1, channels, cv::Mat(), histogram, 1, bins, ranges);
    return histogram;
}

int rounded_mean_of_bins(const cv::Mat& histogram, int lo, int hi) {
    double count = 0.0;
    double sum = 0.0;
    for (int g = lo; g <= hi; ++g) {
        const double n = histogram.at<float>(g);
        count += n;
        sum += g * n;
    }
    // sum / count is correctly rounded, and an exact .5 is representable: floor(x + 0.5) rounds half up.
    return count > 0.0 ? static_cast<int>(std::floor(sum / count + 0.5)) : -1;
}

int low_threshold(int background, int otsu, int low_threshold_q8) {
    return background + static_cast<int>(std::floor((otsu - background) * low_threshold_q8 / 256.0 + 0.5));
}

int seed_threshold(int background, int otsu, int low, int min_contrast) {
    return std::max(low, std::min(otsu, background + 2 * min_contrast));
}

void run_reference_pipeline(const cv::Mat& frame, const stripe::ExtractionSettings& settings,
                            const stripe::SheetGeometry& geometry, ReferenceResult& result) {
    CV_Assert(frame.type() == CV_8UC1 && !frame.empty());
    CV_Assert(geometry.lasers[0] != nullptr && geometry.lasers[1] != nullptr);  // checked once, by the caller
    cv::reduce(frame, result.row_sums, 1, cv::REDUCE_SUM, CV_64F);
    find_roi(settings, result);
    second_difference(settings, result);
    find_peaks(settings, result);
    // The footprints are the core's own code: they read a few pixels per peak, nothing to cross-check.
    const image::ImageView view{frame.data, static_cast<std::uint16_t>(frame.cols), static_cast<std::uint16_t>(frame.rows),
                                static_cast<std::uint32_t>(frame.step)};
    stripe::PeakFootprints footprints;
    stripe::find_peak_footprints(view, result.peaks.data(), static_cast<std::uint8_t>(result.peaks.size()), settings.min_contrast,
                                 footprints);
    result.attribution = stripe::attribute_peaks(result.peaks.data(), static_cast<std::uint8_t>(result.peaks.size()),
                                                 footprints, settings, geometry, stripe::DepthHint{});
    for (std::size_t laser = 0; laser < 2; ++laser) {
        extract_stripe(frame, result.attribution.regions[laser], settings, *geometry.lasers[laser], result.stripes[laser]);
    }
}

}  // namespace slv::opencv_reference
