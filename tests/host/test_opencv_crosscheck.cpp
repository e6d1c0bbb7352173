// Cross-check of the fixed-point stripe extraction (shared/) against its OpenCV / double-precision
// restatement (tests/opencv/) on the reference frames and on simple variations of them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "opencv_pipeline.hpp"
#include "pgm_mat.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/calibration/sensor_json.hpp"
#include "slv/stripe/extractor.hpp"

namespace {

using slv::opencv_reference::ReferenceResult;
using slv::opencv_reference::ReferenceStripe;
using slv::stripe::ColumnClass;
using slv::stripe::ColumnState;
using slv::stripe::ExtractionSettings;
using slv::stripe::FrameResult;
using slv::stripe::RunComponents;
using slv::stripe::SheetGeometry;
using slv::stripe::StripeExtractor;
using slv::stripe::StripeProfile;

const std::string kFrames = std::string(SLV_REFERENCE_DIR) + "/frames/";

struct FrameCase {
    std::string name;
    cv::Mat image;
    ExtractionSettings settings;
    SheetGeometry geometry;  // the sheet tables of the frame's calibration (kept alive by setup_for)
};

// The settings and sheet tables the product derives from a reference folder's calibration alone.
const slv::calibration::ExtractionSetup& setup_for(const std::string& folder) {
    static std::map<std::string, std::unique_ptr<slv::calibration::ExtractionSetup>> setups;
    auto& setup = setups[folder];
    if (!setup) {
        setup = slv::calibration::derive_extraction_setup(
            slv::calibration::read_sensor_geometry(kFrames + folder + "/frame_0000.json"));
    }
    return *setup;
}

// Callers keep the extractor (~150 KiB) on the heap, not the stack. configure() forgets the
// previous frames, so the core has no depth hint, as the reference (attribute_peaks without one).
const FrameResult& extract_with_core(const FrameCase& c, StripeExtractor& extractor) {
    const slv::stripe::SettingsCheck check = extractor.configure(c.settings, c.geometry);
    INFO(check.field << ": " << check.reason);
    REQUIRE(check.ok);
    return extractor.extract(slv::opencv_reference::image_view(c.image));
}

// Approximately Gaussian noise, the sum of four uniforms from raw mt19937 words (<random>'s
// distributions differ between standard libraries; the engine does not).
cv::Mat with_noise(const cv::Mat& frame, double sigma, std::uint32_t seed) {
    std::mt19937 engine(seed);
    const double scale = sigma * std::sqrt(3.0);  // the sum of 4 U(0,1) has standard deviation 1/sqrt(3)
    cv::Mat noisy = frame.clone();
    for (int v = 0; v < noisy.rows; ++v) {
        auto* row = noisy.ptr<std::uint8_t>(v);
        for (int u = 0; u < noisy.cols; ++u) {
            double sum = 0.0;
            for (int k = 0; k < 4; ++k) {
                sum += static_cast<double>(engine()) / 4294967296.0;
            }
            row[u] = cv::saturate_cast<std::uint8_t>(std::lround(row[u] + (sum - 2.0) * scale));
        }
    }
    return noisy;
}

// Bright square blobs over the rows of both stripes: 3x3 ones (area 9) fall to the area filter,
// 4x4 ones (16) survive it, unless they touch the stripe.
cv::Mat with_bright_blobs(const cv::Mat& frame, std::uint32_t seed) {
    std::mt19937 engine(seed);
    cv::Mat out = frame.clone();
    for (int i = 0; i < 120; ++i) {
        const int size = i % 4 == 0 ? 4 : 3;
        const auto u = static_cast<int>(engine() % static_cast<std::uint32_t>(frame.cols - size));
        const auto v = static_cast<int>(250 + engine() % 550U);
        cv::rectangle(out, cv::Rect(u, v, size, size), cv::Scalar(255), cv::FILLED);
    }
    return out;
}

// Vertical bars across the found stripes: short ones (20 rows) bend the centre, long ones (45 rows,
// above max_stripe_thickness) make Thick columns.
cv::Mat with_vertical_bars(const cv::Mat& frame, const ExtractionSettings& settings, const SheetGeometry& geometry) {
    auto extractor = std::make_unique<StripeExtractor>();
    REQUIRE(extractor->configure(settings, geometry).ok);
    const FrameResult& result = extractor->extract(slv::opencv_reference::image_view(frame));
    cv::Mat out = frame.clone();
    int height = 20;
    for (const StripeProfile& stripe : result.stripes) {
        for (int u = 150; u < frame.cols - 10; u += 140) {
            if (stripe.column_class[static_cast<std::size_t>(u)] == ColumnClass::None) {
                continue;
            }
            const int centre = stripe.centre_v_q8[static_cast<std::size_t>(u)] / 256;
            cv::rectangle(out, cv::Rect(u, centre - height / 2, 3, height), cv::Scalar(230), cv::FILLED);
            height = height == 20 ? 45 : 20;
        }
    }
    return out;
}

// Moves a band of columns up so the stripe there runs against the top of its eq. 4 region:
// those columns become Clipped.
cv::Mat with_columns_shifted_up(const cv::Mat& frame, int first_column, int columns, int rows) {
    cv::Mat out = frame.clone();
    const cv::Rect band(first_column, rows, columns, frame.rows - rows);
    frame(band).copyTo(out(cv::Rect(first_column, 0, columns, frame.rows - rows)));
    return out;
}

cv::Mat with_gain_and_offset(const cv::Mat& frame) {
    cv::Mat out;
    frame.convertTo(out, CV_8U, 0.75, 30.0);
    return out;
}

const std::vector<FrameCase>& frame_cases() {
    static const std::vector<FrameCase> cases = [] {
        std::vector<FrameCase> all;
        for (const std::string folder : {"pb_straight_pipe_parallel", "a_flat_seabed_450", "d_plate_700"}) {
            const slv::calibration::ExtractionSetup& setup = setup_for(folder);
            const ExtractionSettings& settings = setup.settings;
            const SheetGeometry geometry = setup.geometry();
            const cv::Mat noisy = slv::opencv_reference::read_pgm(kFrames + folder + "/frame_0000.pgm");
            const cv::Mat clean = slv::opencv_reference::read_pgm(kFrames + folder + "/frame_0000_clean.pgm");
            all.push_back({folder + "/noisy", noisy, settings, geometry});
            all.push_back({folder + "/clean", clean, settings, geometry});
            all.push_back({folder + "/noisy+blobs", with_bright_blobs(noisy, 7), settings, geometry});
            all.push_back({folder + "/clean+noise6", with_noise(clean, 6.0, 11), settings, geometry});
            all.push_back({folder + "/noisy+noise12", with_noise(noisy, 12.0, 13), settings, geometry});
            all.push_back({folder + "/noisy+bars", with_vertical_bars(noisy, settings, geometry), settings, geometry});
            all.push_back({folder + "/noisy*0.75+30", with_gain_and_offset(noisy), settings, geometry});
            all.push_back({folder + "/noisy, columns 600-605 up 40", with_columns_shifted_up(noisy, 600, 6, 40), settings,
                           geometry});
        }
        return all;
    }();
    return cases;
}

ReferenceResult run_reference(const FrameCase& c) {
    ReferenceResult result;
    slv::opencv_reference::run_reference_pipeline(c.image, c.settings, c.geometry, result);
    return result;
}

// OpenCV's 8-connected components of the pixels > threshold: labels and area per label.
struct OpenCvComponents {
    cv::Mat labels;
    std::vector<int> area;  // index = label; [0] is the background
};

OpenCvComponents opencv_components(const cv::Mat& region, int threshold) {
    cv::Mat mask;
    cv::threshold(region, mask, threshold, 255, cv::THRESH_BINARY);
    OpenCvComponents out;
    cv::Mat stats;
    cv::Mat centroids;
    const int count = cv::connectedComponentsWithStats(mask, out.labels, stats, centroids, 8, CV_32S);
    for (int label = 0; label < count; ++label) {
        out.area.push_back(stats.at<int>(label, cv::CC_STAT_AREA));
    }
    return out;
}

// Multiset of component areas from the run table alone: each component of area A adds exactly A
// run pixels to the runs whose component_area is A, so count(A) = pixels(A) / A.
std::map<std::uint32_t, std::uint32_t> core_area_counts(const RunComponents& components, bool kept_only) {
    std::map<std::uint32_t, std::uint64_t> pixels;
    for (std::uint16_t i = 0; i < components.run_count(); ++i) {
        if (!kept_only || components.kept(i)) {
            const slv::stripe::PixelRun& run = components.run(i);
            pixels[components.component_area(i)] += std::uint32_t{run.last} - run.first + 1U;
        }
    }
    std::map<std::uint32_t, std::uint32_t> counts;
    for (const auto& [area, total] : pixels) {
        CHECK(total % area == 0);
        counts[area] = static_cast<std::uint32_t>(total / area);
    }
    return counts;
}

std::map<std::uint32_t, std::uint32_t> opencv_area_counts(const std::vector<int>& areas, std::size_t first) {
    std::map<std::uint32_t, std::uint32_t> counts;
    for (std::size_t i = first; i < areas.size(); ++i) {
        ++counts[static_cast<std::uint32_t>(areas[i])];
    }
    return counts;
}

// Every core run is a maximal run of one OpenCV component, and carries that component's area.
void check_runs_match_labels(const RunComponents& components, const OpenCvComponents& cv_components, int region_top) {
    std::size_t mismatches = 0;
    std::string first_mismatch;
    for (std::uint16_t i = 0; i < components.run_count(); ++i) {
        const slv::stripe::PixelRun& run = components.run(i);
        const int* labels = cv_components.labels.ptr<int>(run.row - region_top);
        const int label = labels[run.first];
        bool ok = label > 0 && (run.first == 0 || labels[run.first - 1] == 0) &&
                  (run.last + 1 == cv_components.labels.cols || labels[run.last + 1] == 0);
        for (int u = run.first; u <= run.last && ok; ++u) {
            ok = labels[u] == label;
        }
        ok = ok && static_cast<std::uint32_t>(cv_components.area[static_cast<std::size_t>(label)]) ==
                       components.component_area(i);
        if (!ok && mismatches++ == 0) {
            first_mismatch = "row " + std::to_string(run.row) + " columns " + std::to_string(run.first) + ".." +
                             std::to_string(run.last);
        }
    }
    INFO("first mismatching run: " << first_mismatch);
    CHECK(mismatches == 0);
}

std::size_t count_runs(const cv::Mat& region, int threshold) {
    std::size_t runs = 0;
    for (int r = 0; r < region.rows; ++r) {
        const auto* row = region.ptr<std::uint8_t>(r);
        for (int u = 0; u < region.cols; ++u) {
            runs += row[u] > threshold && (u == 0 || row[u - 1] <= threshold) ? 1U : 0U;
        }
    }
    return runs;
}

cv::Mat region_of(const FrameCase& c, const StripeProfile& stripe) {
    return c.image.rowRange(stripe.region_top, stripe.region_bottom + 1);
}

}  // namespace

TEST_CASE("Eq. 2 to eq. 4: the core's row sums, ROI, T, attribution and regions equal OpenCV's", "[opencv][crosscheck]") {
    auto extractor = std::make_unique<StripeExtractor>();
    for (const FrameCase& c : frame_cases()) {
        INFO("frame " << c.name);
        const FrameResult& core = extract_with_core(c, *extractor);
        const ReferenceResult reference = run_reference(c);
        for (int v = 0; v < c.image.rows; ++v) {
            REQUIRE(double(extractor->row_sums()[v]) == reference.row_sums.at<double>(v));
        }
        CHECK(core.max_sum_row == reference.max_sum_row);
        CHECK(core.roi_top == reference.roi_top);
        CHECK(core.roi_bottom == reference.roi_bottom);
        std::size_t t_mismatches = 0;
        for (int v = reference.roi_top; v <= reference.roi_bottom; ++v) {
            const double t = reference.second_difference.at<double>(v);
            REQUIRE(t == std::floor(t));  // T is an integer in double as well
            t_mismatches += extractor->second_difference()[v] == static_cast<std::int32_t>(t) ? 0U : 1U;
        }
        CHECK(t_mismatches == 0);
        REQUIRE(core.peak_count == reference.peaks.size());
        for (std::size_t i = 0; i < reference.peaks.size(); ++i) {
            CHECK(core.peak_rows[i] == reference.peaks[i].row);
        }
        // Eq. 4 by the sheet geometry: the same attribution of every peak, decided by the sheets alone.
        CHECK(core.attribution == reference.attribution.status);
        CHECK(core.attribution == slv::stripe::Attribution::Unique);
        CHECK(core.unattributed_peaks == reference.attribution.unattributed_peaks);
        CHECK(core.contested_peaks == reference.attribution.contested_peaks);
        for (std::size_t i = 0; i < reference.peaks.size(); ++i) {
            INFO("peak " << i << " at row " << reference.peaks[i].row);
            CHECK(core.peak_laser[i] == reference.attribution.laser_of_peak[i]);
        }
        for (std::size_t laser = 0; laser < 2; ++laser) {
            const StripeProfile& s = core.stripes[laser];
            const ReferenceStripe& r = reference.stripes[laser];
            INFO("laser " << laser + 1);
            CHECK(r.region_found);
            CHECK(s.region_top == r.top);
            CHECK(s.region_bottom == r.bottom);
            CHECK(s.seabed_peak_row == reference.attribution.regions[laser].seabed_peak_row);
            CHECK(s.seabed_peak_depth_mm == reference.attribution.regions[laser].seabed_depth_mm);
        }
    }
}

TEST_CASE("Otsu: the core's threshold equals cv::threshold(THRESH_OTSU) on every stripe region", "[opencv][otsu]") {
    auto extractor = std::make_unique<StripeExtractor>();
    for (const FrameCase& c : frame_cases()) {
        const FrameResult& core = extract_with_core(c, *extractor);
        const ReferenceResult reference = run_reference(c);
        for (std::size_t laser = 0; laser < 2; ++laser) {
            const StripeProfile& s = core.stripes[laser];
            const ReferenceStripe& r = reference.stripes[laser];
            const cv::Mat region = region_of(c, s);
            // Every pixel, every otsu_row_step-th row, and that on every second column as the
            // extractor samples them.
            const std::uint8_t row_step = c.settings.otsu_row_step;
            const std::pair<std::uint8_t, std::uint8_t> samplings[] = {{1, 1}, {row_step, 1}, {row_step, slv::stripe::kOtsuColumnStep}};
            for (const auto& [step, column_step] : samplings) {
                INFO("frame " << c.name << ", laser " << laser + 1 << ", row step " << int{step} << ", column step "
                              << int{column_step});
                slv::stripe::Histogram histogram{};
                slv::stripe::histogram_of_rows(slv::opencv_reference::image_view(c.image),
                                               {s.region_top, s.region_bottom}, histogram, step, false, column_step);
                const cv::Mat sampled =
                    slv::opencv_reference::every_nth_column(slv::opencv_reference::every_nth_row(region, step), column_step);
                const slv::stripe::OtsuResult otsu = slv::stripe::otsu_threshold(histogram);
                CHECK(int{otsu.threshold} == slv::opencv_reference::otsu_threshold_opencv(sampled));
                const cv::Mat cv_histogram = slv::opencv_reference::gray_histogram(sampled);
                CHECK(int{otsu.background_mean} ==
                      slv::opencv_reference::rounded_mean_of_bins(cv_histogram, 0, otsu.threshold));
                CHECK(int{otsu.foreground_mean} ==
                      slv::opencv_reference::rounded_mean_of_bins(cv_histogram, otsu.threshold + 1, 255));
            }
            INFO("frame " << c.name << ", laser " << laser + 1 << ", as extracted");
            CHECK(int{s.threshold} == r.otsu);
            CHECK(int{s.background} == r.background_mean);
        }
    }
}

namespace {

// An image holding exactly the histogram's pixels, for cv::threshold.
cv::Mat image_of_histogram(const slv::stripe::Histogram& histogram) {
    std::vector<std::uint8_t> pixels;
    for (int g = 0; g < 256; ++g) {
        pixels.insert(pixels.end(), histogram[static_cast<std::size_t>(g)], static_cast<std::uint8_t>(g));
    }
    return cv::Mat(pixels, true).reshape(1, 1);
}

// Thresholds of largest between-class variance, exactly: the variance at t is proportional to
// N^2 / (w0 w1), N = w0 * total_sum - total * sum0. For totals < 2^18, N^2 * w0 w1 < 2^124.
std::vector<int> exact_otsu_maximisers(const slv::stripe::Histogram& histogram) {
    __extension__ typedef unsigned __int128 U128;
    std::uint64_t total = 0;
    std::uint64_t total_sum = 0;
    for (std::size_t g = 0; g < 256; ++g) {
        total += histogram[g];
        total_sum += g * histogram[g];
    }
    REQUIRE(total < (1U << 18));
    std::vector<int> best;
    U128 best_numerator = 0;
    U128 best_denominator = 1;
    std::uint64_t w0 = 0;
    std::uint64_t sum0 = 0;
    for (std::size_t t = 0; t < 256; ++t) {
        w0 += histogram[t];
        sum0 += t * histogram[t];
        if (w0 == 0 || w0 == total) {
            continue;
        }
        const std::uint64_t a = w0 * total_sum;
        const std::uint64_t b = total * sum0;
        const U128 n = a > b ? a - b : b - a;
        const U128 numerator = n * n;
        const U128 denominator = U128{w0} * (total - w0);
        const U128 lhs = numerator * best_denominator;
        const U128 rhs = best_numerator * denominator;
        if (lhs > rhs || best.empty()) {
            best.assign(1, static_cast<int>(t));
            best_numerator = numerator;
            best_denominator = denominator;
        } else if (lhs == rhs) {
            best.push_back(static_cast<int>(t));
        }
    }
    return best;
}

// True if some pixel lies between thresholds a < b, i.e. they split the histogram differently.
bool populated_between(const slv::stripe::Histogram& histogram, int a, int b) {
    for (int g = a + 1; g <= b; ++g) {
        if (histogram[static_cast<std::size_t>(g)] != 0) {
            return true;
        }
    }
    return false;
}

slv::stripe::Histogram spikes(std::initializer_list<std::pair<int, std::uint32_t>> bins) {
    slv::stripe::Histogram histogram{};
    for (const auto& [gray, count] : bins) {
        histogram[static_cast<std::size_t>(gray)] += count;
    }
    return histogram;
}

}  // namespace

TEST_CASE("Otsu: the core equals cv::threshold on crafted histograms", "[opencv][otsu]") {
    std::vector<std::pair<std::string, slv::stripe::Histogram>> cases{
        {"single value 0", spikes({{0, 1000}})},
        {"single value 137", spikes({{137, 1000}})},
        {"single value 255", spikes({{255, 1}})},
        {"two adjacent values", spikes({{100, 500}, {101, 700}})},
        {"two equal spikes", spikes({{10, 5000}, {200, 5000}})},
        {"two unequal spikes", spikes({{10, 90000}, {200, 1234}})},
        {"two spikes at the ends", spikes({{0, 3}, {255, 7}})},
        {"three symmetric spikes (exact tie)", spikes({{10, 1000}, {128, 400}, {246, 1000}})},
        {"three spikes, tie broken by one pixel up", spikes({{10, 1000}, {128, 400}, {246, 1001}})},
        {"three spikes, tie broken by one pixel down", spikes({{10, 1001}, {128, 400}, {246, 1000}})},
        {"dim background, one bright pixel", spikes({{12, 103679}, {250, 1}})},
    };
    slv::stripe::Histogram uniform{};
    uniform.fill(400);
    cases.emplace_back("uniform", uniform);
    slv::stripe::Histogram ramp{};
    for (std::size_t g = 0; g < 256; ++g) {
        ramp[g] = static_cast<std::uint32_t>(g + 1);
    }
    cases.emplace_back("ramp", ramp);
    std::mt19937 engine(5);
    for (int k = 0; k < 40; ++k) {
        slv::stripe::Histogram random{};
        const int bins = 2 + static_cast<int>(engine() % 12U);
        for (int b = 0; b < bins; ++b) {
            random[engine() % 256U] += static_cast<std::uint32_t>(1U + engine() % 5000U);
        }
        cases.emplace_back("random " + std::to_string(k), random);
    }
    for (int k = 0; k < 8; ++k) {  // mirror-symmetric: thresholds t and 254 - t tie exactly
        slv::stripe::Histogram symmetric{};
        for (int b = 0; b < 4; ++b) {
            const std::size_t g = engine() % 128U;
            const auto count = static_cast<std::uint32_t>(1U + engine() % 3000U);
            symmetric[g] += count;
            symmetric[255 - g] += count;
        }
        cases.emplace_back("mirror-symmetric " + std::to_string(k), symmetric);
    }
    int separable_ties = 0;
    for (const auto& [name, histogram] : cases) {
        INFO(name);
        const slv::stripe::OtsuResult core = slv::stripe::otsu_threshold(histogram);
        const int opencv = slv::opencv_reference::otsu_threshold_opencv(image_of_histogram(histogram));
        const std::vector<int> maximisers = exact_otsu_maximisers(histogram);
        if (maximisers.empty()) {  // a single gray value: nothing to separate
            CHECK_FALSE(core.separable);
            CHECK(int{core.threshold} == opencv);
            continue;
        }
        CHECK(int{core.threshold} == maximisers.front());  // the first of largest variance, exactly
        if (!populated_between(histogram, maximisers.front(), maximisers.back())) {
            CHECK(int{core.threshold} == opencv);  // one segmentation (ties only across empty bins)
        } else {
            // Two different segmentations tie exactly: OpenCV's double arithmetic may pick a later
            // one (it does here, e.g. 128 instead of 10 for the three symmetric spikes).
            ++separable_ties;
            INFO("exact tie: core " << int{core.threshold} << ", OpenCV " << opencv);
            CHECK(std::find(maximisers.begin(), maximisers.end(), opencv) != maximisers.end());
        }
    }
    CHECK(separable_ties >= 1);  // the symmetric cases above
}

TEST_CASE("Components: RunComponents areas equal connectedComponentsWithStats (8-connected)", "[opencv][blobs]") {
    auto extractor = std::make_unique<StripeExtractor>();
    auto components = std::make_unique<RunComponents>();
    for (const FrameCase& c : frame_cases()) {
        const FrameResult& core = extract_with_core(c, *extractor);
        const ReferenceResult reference = run_reference(c);
        for (std::size_t laser = 0; laser < 2; ++laser) {
            const StripeProfile& s = core.stripes[laser];
            const ReferenceStripe& r = reference.stripes[laser];
            REQUIRE(r.has_contrast);
            const cv::Mat region = region_of(c, s);
            // Hysteresis off (low == high) at Otsu's threshold, at the low threshold, near the
            // background where noise makes many small components, and around 128 and above
            // (the core's word-at-a-time background skip treats thresholds >= 128 apart).
            for (const int threshold : {r.otsu, r.low, r.background_mean + 8, 126, 127, 128, 200}) {
                INFO("frame " << c.name << ", laser " << laser + 1 << ", threshold " << threshold);
                const auto t = static_cast<std::uint8_t>(threshold);
                const bool labelled = components->label(slv::opencv_reference::image_view(c.image),
                                                        {s.region_top, s.region_bottom}, {t, t});
                if (!labelled) {  // only allowed when the run table is really too small
                    CHECK(count_runs(region, threshold) > RunComponents::kMaxRuns);
                    continue;
                }
                const OpenCvComponents cv_components = opencv_components(region, threshold);
                CHECK(components->components() + 1U == cv_components.area.size());
                CHECK(core_area_counts(*components, false) == opencv_area_counts(cv_components.area, 1));
                check_runs_match_labels(*components, cv_components, s.region_top);
            }
            // Hysteresis on: the kept components are the OpenCV-derived kept set.
            INFO("frame " << c.name << ", laser " << laser + 1 << ", hysteresis " << r.low << ".." << r.seed);
            REQUIRE(components->label(slv::opencv_reference::image_view(c.image), {s.region_top, s.region_bottom},
                                      {static_cast<std::uint8_t>(r.low), static_cast<std::uint8_t>(r.seed)}));
            components->filter_by_area(c.settings.min_blob_area);
            std::vector<int> kept_areas;
            cv::Mat kept_mask = cv::Mat::zeros(region.size(), CV_8U);
            for (std::size_t label = 1; label <= r.components.size(); ++label) {
                if (r.components[label - 1].kept) {
                    kept_areas.push_back(r.components[label - 1].area);
                    kept_mask.setTo(255, r.labels == static_cast<int>(label));
                }
            }
            CHECK(components->components_kept() == kept_areas.size());
            CHECK(core_area_counts(*components, true) == opencv_area_counts(kept_areas, 0));
            cv::Mat core_mask = cv::Mat::zeros(region.size(), CV_8U);
            for (std::uint16_t i = 0; i < components->run_count(); ++i) {
                if (components->kept(i)) {
                    const slv::stripe::PixelRun& run = components->run(i);
                    core_mask(cv::Rect(run.first, run.row - s.region_top, run.last - run.first + 1, 1)).setTo(255);
                }
            }
            CHECK(cv::countNonZero(core_mask != kept_mask) == 0);
            CHECK(s.blobs_kept == kept_areas.size());
            CHECK(s.blobs_kept + s.blobs_removed == r.components.size());
        }
    }
}

TEST_CASE("Centres: the core is within 1/64 px of the double-precision centre, in the same columns",
          "[opencv][centres]") {
    // The core keeps a centre only where its laser's sheet is imaged within the depth range (the
    // reference marks these too: on_sheet), and drops whole pieces that lie behind the seabed line
    // (counted in pieces_behind_seabed; the reference does not restate the seabed fit): a column
    // valid in the reference and not in the core is allowed only in a stripe with such a piece.
    // The columns the walk to the silhouette ends added to the pipe segment (pipe_ends.hpp: dim
    // cross-sections below the low threshold) are a later stage the reference does not restate
    // either: they are counted apart.
    auto extractor = std::make_unique<StripeExtractor>();
    for (const FrameCase& c : frame_cases()) {
        const FrameResult& core = extract_with_core(c, *extractor);
        const ReferenceResult reference = run_reference(c);
        for (std::size_t laser = 0; laser < 2; ++laser) {
            const StripeProfile& s = core.stripes[laser];
            const ReferenceStripe& r = reference.stripes[laser];
            INFO("frame " << c.name << ", laser " << laser + 1);
            REQUIRE(s.status != slv::stripe::StripeStatus::TooFragmented);
            REQUIRE(r.columns.size() == static_cast<std::size_t>(c.image.cols));
            std::ostringstream mismatches;
            int mismatch_count = 0;
            int behind_seabed = 0;  // on the sheet in the reference, dropped by the core's seabed fit
            int walked = 0;         // added by the core's walk to the pipe's silhouette ends
            int walked_off_sheet = 0;  // of those, off the sheet in the reference (the core took its own centre)
            int silhouette = 0;        // the walk's last columns: boundary points without a profile centre
            int faint = 0;             // the walk's faint columns and the one inside them: no profile centre
            int mixed = 0;             // dim seabed columns at a piece's end: no profile centre
            int valid = 0;
            double worst = 0.0;
            for (std::size_t u = 0; u < r.columns.size(); ++u) {
                const bool core_valid = s.column_class[u] != ColumnClass::None;
                const bool reference_valid = r.columns[u].state == ColumnState::Valid && r.columns[u].on_sheet;
                const bool by_walk = s.pipe_segment_known() &&
                                     ((u >= s.pipe.first_column && u < std::size_t{s.pipe.first_column} + s.pipe_end_added[0]) ||
                                      (u <= s.pipe.last_column && u + s.pipe_end_added[1] > s.pipe.last_column));
                if (by_walk && core_valid) {
                    ++walked;
                    walked_off_sheet += r.columns[u].state == ColumnState::Valid && !r.columns[u].on_sheet ? 1 : 0;
                    continue;
                }
                // The walk's silhouette column is a boundary point, not a profile centre.
                if (by_walk && (u == s.pipe.first_column || u == s.pipe.last_column)) {
                    ++silhouette;
                    walked_off_sheet += r.columns[u].state == ColumnState::Valid && !r.columns[u].on_sheet ? 1 : 0;
                    continue;
                }
                // Faint columns the walk took (below min_centre_excess), and the column just inside
                // them (the segment's end before the walk among them), move the end but give no centre.
                const bool walked_first = s.pipe_segment_known() && s.pipe_end_added[0] > 0 && u >= s.pipe.first_column &&
                                          u <= std::size_t{s.pipe.first_column} + s.pipe_end_added[0];
                const bool walked_last = s.pipe_segment_known() && s.pipe_end_added[1] > 0 && u <= s.pipe.last_column &&
                                         u + s.pipe_end_added[1] >= s.pipe.last_column;
                if ((walked_first || walked_last) && !core_valid && reference_valid) {
                    ++faint;
                    continue;
                }
                if (!core_valid && reference_valid && s.pieces_behind_seabed > 0) {
                    ++behind_seabed;
                    continue;
                }
                // A dim seabed column at a piece's end mixes two surfaces: no profile centre.
                const auto reference_peak = [&](std::size_t k) { return k < r.columns.size() ? r.columns[k].peak : 0; };
                if (!core_valid && reference_valid && r.columns[u].peak * 4 < 3 * std::max(reference_peak(u - 1), reference_peak(u + 1))) {
                    ++mixed;
                    continue;
                }
                if (core_valid != reference_valid) {
                    if (mismatch_count++ < 10) {
                        mismatches << " u=" << u << (core_valid ? " (core only)" : " (OpenCV only)");
                    }
                    continue;
                }
                if (!core_valid) {
                    continue;
                }
                ++valid;
                const double error = std::abs(s.centre_v_q8[u] / 256.0 - r.columns[u].centre_v);
                worst = std::max(worst, error);
                if (error > 1.0 / 64.0 || s.peak[u] != r.columns[u].peak) {
                    if (mismatch_count++ < 10) {
                        mismatches << " u=" << u << " (core " << s.centre_v_q8[u] / 256.0 << ", OpenCV "
                                   << r.columns[u].centre_v << ")";
                    }
                }
            }
            INFO("columns that disagree:" << mismatches.str());
            INFO("valid columns " << valid << ", largest centre difference " << worst << " px; off the sheet: core " << s.columns_off_sheet
                                  << ", OpenCV " << r.columns_off_sheet << "; " << int{s.pieces_behind_seabed} << " pieces ("
                                  << behind_seabed << " columns) behind the seabed; " << walked
                                  << " columns added by the walk to the ends, " << silhouette << " silhouette columns, " << faint
                                  << " faint ones, " << mixed << " mixed ones (core: " << s.columns_mixed << ")");
            CHECK(mismatch_count == 0);
            CHECK(mixed <= s.columns_mixed);
            CHECK(s.valid_columns == valid + walked);
            CHECK(s.columns_off_sheet + walked_off_sheet == r.columns_off_sheet);
            CHECK(valid > 0);
        }
    }
}
