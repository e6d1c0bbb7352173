#include "bench_core_stages.hpp"

#include <array>
#include <memory>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "pgm_mat.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/stripe/pipe_ends.hpp"
#include "slv/stripe/row_sums.hpp"

namespace slv::bench {
namespace {

using namespace slv::stripe;

// Every buffer the extractor holds, plus each stage's inputs, prepared by one pass in order.
struct StageState {
    ExtractionSettings settings{};
    SheetGeometry geometry{};
    image::ImageView view{};
    std::array<std::uint32_t, image::kMaxHeight> sums{};
    std::array<std::int32_t, image::kMaxHeight> t{};
    std::array<RowPeak, kMaxRowPeaks> peaks{};
    std::array<StripeRegion, 2> regions{};
    std::array<Histogram, 2> histograms{};
    std::array<OtsuResult, 2> otsu{};
    std::array<RunThresholds, 2> thresholds{};
    std::array<RunComponents, 2> components{};
    ColumnScratch scratch{};
    std::array<ColumnCentres, 2> centres{};
    PipeSearch search{};
    FrameResult result{};
};

void stage_reset_result(StageState& s) {
    s.result = FrameResult{};
    benchmark::DoNotOptimize(&s.result);
}

void stage_row_sums(StageState& s) { sum_rows(s.view, s.sums.data()); }

// Eq. 2 ROI, eq. 3 T, its minima and eq. 4's attribution to the lasers by the sheet geometry
// (a few table lookups per peak) and regions: work on 1024 row sums only.
void stage_rows(StageState& s) {
    const StripeRoi roi = find_stripe_roi(s.sums.data(), s.view.height, s.settings.roi_half_width);
    second_difference(s.sums.data(), s.view.height, roi.rows, s.settings.diff_half_width, s.t.data());
    const auto min_depth = static_cast<std::int32_t>(2U * s.settings.diff_half_width * s.settings.min_peak_excess);
    const std::uint8_t count =
        find_row_peaks(s.t.data(), roi.rows, min_depth, s.settings.min_peak_separation, s.peaks.data(), kMaxRowPeaks);
    // No depth hint: as extract() right after configure(); a hint is only read for ambiguous frames.
    PeakFootprints footprints;
    find_peak_footprints(s.view, s.peaks.data(), count, s.settings.min_contrast, footprints);
    s.regions = attribute_peaks(s.peaks.data(), count, footprints, s.settings, s.geometry, DepthHint{}).regions;
}

void stage_histogram(StageState& s) {
    for (std::size_t k = 0; k < 2; ++k) {
        histogram_of_rows(s.view, s.regions[k].rows, s.histograms[k], s.settings.otsu_row_step, false,
                          kOtsuColumnStep);
    }
}

void stage_otsu(StageState& s) {
    for (std::size_t k = 0; k < 2; ++k) {
        s.otsu[k] = otsu_threshold(s.histograms[k]);
        s.thresholds[k] = hysteresis_thresholds(s.otsu[k], s.settings.low_threshold_q8, s.settings.min_contrast);
    }
}

void stage_label(StageState& s) {
    for (std::size_t k = 0; k < 2; ++k) {
        s.components[k].label(s.view, s.regions[k].rows, s.thresholds[k]);
        s.components[k].filter_by_area(s.settings.min_blob_area);
    }
}

void stage_column_centres(StageState& s) {
    for (std::size_t k = 0; k < 2; ++k) {
        const CentreSettings centre{s.thresholds[k].low, s.otsu[k].background_mean, s.settings.max_stripe_thickness,
                                    s.settings.centre_fringe};
        column_centres(s.view, s.regions[k].rows, s.components[k], centre, s.scratch, s.centres[k]);
    }
}

// The centres put on the laser's sheet (table lookups), the seabed line and pipe segment search,
// the walk to the pipe's ends, the pipe's shape check, and the copy of the centres into the frame result.
void stage_pipe_segment(StageState& s) {
    for (std::size_t k = 0; k < 2; ++k) {
        const PieceSettings pieces{s.settings.piece_jump,          s.settings.max_column_gap,
                                   s.settings.min_pipe_columns,    s.settings.seabed_tolerance_mm,
                                   s.settings.min_pipe_height_mm,  s.settings.min_depth_mm,
                                   s.settings.max_depth_mm,        s.regions[k].seabed_depth_mm,
                                   s.settings.max_seabed_step_mm};
        StripeProfile& profile = s.result.stripes[k];
        find_pipe_segment(s.centres[k], s.view.width, *s.geometry.lasers[k], pieces, s.search, profile.column_class);
        const StripeStatus found = s.search.status;
        if (found == StripeStatus::PipeFound || found == StripeStatus::PipeAtImageEdge || found == StripeStatus::PipeBeyondRegion) {
            EndSettings ends_settings;
            ends_settings.seabed_tolerance_mm = s.settings.seabed_tolerance_mm;
            ends_settings.min_depth_mm = s.settings.min_depth_mm;
            ends_settings.max_depth_mm = s.settings.max_depth_mm;
            PipeEnds ends;
            extend_pipe_ends(s.view, s.regions[k].rows, *s.geometry.lasers[k], ends_settings, s.search, s.centres[k],
                             profile.column_class, ends);
            // The silhouette columns are the boundary points and get no profile centre (as in extract()).
            if (ends.added[0] > 0) profile.column_class[s.search.segment.first_column] = ColumnClass::None;
            if (ends.added[1] > 0) profile.column_class[s.search.segment.last_column] = ColumnClass::None;
            benchmark::DoNotOptimize(segment_nearest_at_ends(s.search, profile.column_class, s.settings.min_pipe_height_mm));
        }
        for (std::uint16_t u = 0; u < s.view.width; ++u) {
            const bool valid = profile.column_class[u] != ColumnClass::None;
            profile.centre_v_q8[u] = valid ? s.centres[k].v_q8[u] : 0;
            profile.peak[u] = valid ? s.centres[k].peak[u] : 0;
        }
    }
    benchmark::DoNotOptimize(&s.result);
}

using Stage = void (*)(StageState&);

const std::array<std::pair<const char*, Stage>, 8> kStages{{
    {"reset_result", stage_reset_result},
    {"row_sums", stage_row_sums},
    {"roi_T_peaks_regions", stage_rows},
    {"histogram", stage_histogram},
    {"otsu", stage_otsu},
    {"label_and_area_filter", stage_label},
    {"column_centres", stage_column_centres},
    {"pipe_segment_and_copy", stage_pipe_segment},
}};

std::unique_ptr<StageState> prepared_state(const BenchFrame& frame) {
    auto state = std::make_unique<StageState>();
    state->settings = frame.settings;
    state->geometry = frame.geometry;
    state->view = opencv_reference::image_view(frame.image);
    for (const auto& stage : kStages) {
        stage.second(*state);
    }
    // The stages must see what extract() sees, or their times mean nothing.
    auto extractor = std::make_unique<StripeExtractor>();
    if (!extractor->configure(frame.settings, frame.geometry).ok) {
        throw std::logic_error("settings or sheet geometry refused for " + frame.name);
    }
    const FrameResult& whole = extractor->extract(state->view);
    for (std::size_t k = 0; k < 2; ++k) {
        const StripeProfile& p = whole.stripes[k];
        if (p.region_top != state->regions[k].rows.top || p.region_bottom != state->regions[k].rows.bottom ||
            p.threshold != state->otsu[k].threshold || p.centre_v_q8 != state->result.stripes[k].centre_v_q8) {
            throw std::logic_error("stage benchmark inputs differ from StripeExtractor::extract on " + frame.name);
        }
    }
    return state;
}

}  // namespace

const std::vector<std::string>& core_stage_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> all;
        for (const auto& stage : kStages) {
            all.emplace_back(stage.first);
        }
        return all;
    }();
    return names;
}

void register_core_stage_benchmarks(const std::vector<BenchFrame>& frames) {
    for (const BenchFrame& frame : frames) {
        std::shared_ptr<StageState> state = prepared_state(frame);
        for (const auto& [name, stage] : kStages) {
            benchmark::RegisterBenchmark(("stage/" + std::string(name) + "/" + frame.name).c_str(),
                                         [state, run = stage](benchmark::State& bench) {
                                             for (auto _ : bench) {
                                                 run(*state);
                                                 benchmark::ClobberMemory();
                                             }
                                         })
                ->Unit(benchmark::kMillisecond);
        }
    }
}

}  // namespace slv::bench
