#pragma once
// Line streaming's acquisition: where the stripes are, found from rows as they arrive, in two
// frames, so that LineTracker can place its windows (no frame is kept at any point).
//
// 1. Rows: each row's sum (eq. 1). At the frame's end: eq. 2's ROI, eq. 3's second difference,
//    the row peaks and their attribution to the lasers (eq. 4's regions), as extract() finds them
//    but without the peaks' footprints (they read rows around the peaks, which have passed by
//    then: the attribution does without that test).
// 2. Columns, on the next frame: in each laser's region, each column's brightest pixel (the upper
//    one on ties) and Otsu's histogram of the region's rows (every otsu_row_step-th row, every
//    kOtsuColumnStep-th column, as extract() takes it). At the frame's end: a FrameResult to track
//    from, whose centres are the brightest pixels above Otsu's threshold.
// Neither frame has a result of its own: the frame loop sends their feature packets without
// features, flagged as acquiring.
#include <array>
#include <bit>
#include <cstdint>

#include "slv/stripe/otsu.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/stripe_regions.hpp"
#include "slv/stripe/tracking_extractor.hpp"

namespace slv::stripe {

enum class AcquireStatus : std::uint8_t {
    Ok,
    NotConfigured,   // the extractor has no settings and tables
    WrongStage,      // a call out of the order begin_rows, add_row..., finish_rows, begin_columns, add_row..., finish_columns
    RowsIncomplete,  // a row was missed, came out of order, or the frame ended early
    NoStripes,       // no attribution line streaming can track (no peaks, ambiguous, open seabeds, crossing, two bands)
    NoContrast,      // no region whose Otsu threshold parts a stripe from the background by min_contrast
};
[[nodiscard]] const char* describe(AcquireStatus status);

class LineAcquisition {
public:
    AcquireStatus begin_rows(const TrackingExtractor& extractor);
    // Row v (width bytes) of the frame in the current stage.
    AcquireStatus add_row(std::uint16_t v, const std::uint8_t* pixels);
    AcquireStatus finish_rows(const DepthHint& hint);
    AcquireStatus begin_columns();
    // `seed`: peaks, attribution, regions, thresholds, and each laser's centres at its columns'
    // brightest pixels (class Seabed: the tracked frame's pipe search classes them).
    AcquireStatus finish_columns(FrameResult& seed);

private:
    enum class Stage : std::uint8_t { Idle, Rows, RowsDone, Columns };
    void add_column_row(std::uint16_t v, const std::uint8_t* pixels);

    Stage stage_ = Stage::Idle;
    const TrackingExtractor* extractor_ = nullptr;
    std::uint16_t width_ = 0, height_ = 0;
    std::uint16_t next_row_ = 0;
    bool skipped_ = false;
    std::array<std::uint32_t, image::kMaxHeight> row_sums_{};  // < 1280 * 255 < 2^19 each
    std::array<std::int32_t, image::kMaxHeight> second_difference_{};
    // Stage 1's findings, as FrameResult holds them (the seed gets them).
    struct RowFindings {
        std::uint16_t max_sum_row = 0, roi_top = 0, roi_bottom = 0;
        std::uint8_t peak_count = 0;
        std::array<std::uint16_t, kMaxRowPeaks> peak_rows{};
        std::array<std::int8_t, kMaxRowPeaks> peak_laser{};
        Attribution attribution = Attribution::NoPeaks;
        std::uint8_t unattributed_peaks = 0, contested_peaks = 0;
    };
    RowFindings rows_{};
    // Zero bytes until finish_rows() (StripeRegion's defaults are not 0): a static one stays in .bss.
    std::array<StripeRegion, 2> regions_ =
        std::bit_cast<std::array<StripeRegion, 2>>(std::array<std::uint8_t, sizeof(std::array<StripeRegion, 2>)>{});
    std::array<Histogram, 2> histograms_{};  // counts < 2^21 (a region's rows, every 4th column)
    // Per laser and column: the brightest gray value so far and its row (low and high bytes apart,
    // so that four columns go in one word on the M7).
    std::array<std::array<std::uint8_t, image::kMaxWidth>, 2> brightest_{};
    std::array<std::array<std::uint8_t, image::kMaxWidth>, 2> row_low_{};
    std::array<std::array<std::uint8_t, image::kMaxWidth>, 2> row_high_{};
};

}  // namespace slv::stripe
