#include "slv/stripe/line_acquisition.hpp"

#include <cstring>

#include "slv/stripe/peak_footprints.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/row_sums.hpp"

#if defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#endif

namespace slv::stripe {

const char* describe(AcquireStatus status) {
    switch (status) {
        case AcquireStatus::Ok: return "ok";
        case AcquireStatus::NotConfigured: return "the extractor has no settings and sheet tables: configure it first";
        case AcquireStatus::WrongStage: return "acquisition calls out of order (rows, then columns, each begun and finished)";
        case AcquireStatus::RowsIncomplete: return "a row was missed or came out of order, or the frame ended early: acquire again";
        case AcquireStatus::NoStripes:
            return "no stripe attribution line streaming can track (no peaks, ambiguous, open seabeds, crossing stripes)";
        case AcquireStatus::NoContrast: return "no stripe region stands out of the background by min_contrast";
    }
    return "unknown acquisition status";
}

namespace {

bool trackable_attribution(const PeakAttribution& a) {
    const bool settled =
        a.status == Attribution::Unique || a.status == Attribution::ResolvedByHint || a.status == Attribution::ResolvedByCrossSection;
    return settled && a.regions[0].band_count <= 1 && a.regions[1].band_count <= 1 && (a.regions[0].found || a.regions[1].found);
}

// Keeps, per column, the brightest gray value so far and its row (rows <= 1023: two bytes);
// a later row wins only where strictly brighter, so the upper pixel wins ties.
void keep_brightest(const std::uint8_t* pixels, std::uint16_t width, std::uint16_t v, std::uint8_t* best, std::uint8_t* row_low,
                    std::uint8_t* row_high) {
    std::uint32_t u = 0;
#if defined(__ARM_FEATURE_SIMD32)
    // Four columns a word: USUB8 best - pixel sets a lane's GE flag where best >= pixel, and SEL
    // keeps those lanes of the best values and of both row bytes (2.75 instructions a pixel).
    const std::uint32_t low = 0x01010101U * (v & 0xFFU);
    const std::uint32_t high = 0x01010101U * (v >> 8);
    for (; u + 4 <= width; u += 4) {
        std::uint32_t p = 0, b = 0, rl = 0, rh = 0;
        std::memcpy(&p, pixels + u, 4);
        std::memcpy(&b, best + u, 4);
        std::memcpy(&rl, row_low + u, 4);
        std::memcpy(&rh, row_high + u, 4);
        (void)__usub8(b, p);
        b = __sel(b, p);
        rl = __sel(rl, low);
        rh = __sel(rh, high);
        std::memcpy(best + u, &b, 4);
        std::memcpy(row_low + u, &rl, 4);
        std::memcpy(row_high + u, &rh, 4);
    }
#endif
    for (; u < width; ++u) {
        if (pixels[u] > best[u]) {
            best[u] = pixels[u];
            row_low[u] = static_cast<std::uint8_t>(v & 0xFFU);
            row_high[u] = static_cast<std::uint8_t>(v >> 8);
        }
    }
}

}  // namespace

AcquireStatus LineAcquisition::begin_rows(const TrackingExtractor& extractor) {
    stage_ = Stage::Idle;
    if (!extractor.configured()) return AcquireStatus::NotConfigured;
    extractor_ = &extractor;
    width_ = extractor.settings().image_width;
    height_ = extractor.settings().image_height;
    next_row_ = 0;
    skipped_ = false;
    stage_ = Stage::Rows;
    return AcquireStatus::Ok;
}

AcquireStatus LineAcquisition::add_row(std::uint16_t v, const std::uint8_t* pixels) {
    if (stage_ != Stage::Rows && stage_ != Stage::Columns) return AcquireStatus::WrongStage;
    if (v != next_row_ || v >= height_) {
        skipped_ = true;
        if (v >= height_) return AcquireStatus::RowsIncomplete;
    }
    next_row_ = static_cast<std::uint16_t>(v + 1);
    if (stage_ == Stage::Rows) {
        row_sums_[v] = sum_row(pixels, width_);
    } else {
        add_column_row(v, pixels);
    }
    return skipped_ ? AcquireStatus::RowsIncomplete : AcquireStatus::Ok;
}

AcquireStatus LineAcquisition::finish_rows(const DepthHint& hint) {
    if (stage_ != Stage::Rows) return AcquireStatus::WrongStage;
    stage_ = Stage::Idle;
    if (skipped_ || next_row_ != height_) return AcquireStatus::RowsIncomplete;
    const ExtractionSettings& s = extractor_->settings();
    // As StripeExtractor::extract, up to the attribution.
    rows_ = RowFindings{};
    const StripeRoi roi = find_stripe_roi(row_sums_.data(), height_, s.roi_half_width);
    rows_.max_sum_row = roi.max_sum_row;
    rows_.roi_top = roi.rows.top;
    rows_.roi_bottom = roi.rows.bottom;
    second_difference(row_sums_.data(), height_, roi.rows, s.diff_half_width, second_difference_.data());
    // -T = 2n (s(i) - mean of its 2n neighbours) >= 2n * min_peak_excess; < 2^6 * 2^19 = 2^25.
    const auto min_depth = static_cast<std::int32_t>(2U * s.diff_half_width * s.min_peak_excess);
    std::array<RowPeak, kMaxRowPeaks> peaks{};
    rows_.peak_count = find_row_peaks(second_difference_.data(), roi.rows, min_depth, s.min_peak_separation, peaks.data(), kMaxRowPeaks);
    for (std::uint8_t i = 0; i < rows_.peak_count; ++i) rows_.peak_rows[i] = peaks[i].row;
    const PeakFootprints no_footprints{};  // not valid: the attribution does without them
    const PeakAttribution attribution =
        attribute_peaks(peaks.data(), rows_.peak_count, no_footprints, s, extractor_->geometry(), hint, nullptr);
    rows_.attribution = attribution.status;
    rows_.peak_laser = attribution.laser_of_peak;
    rows_.unattributed_peaks = attribution.unattributed_peaks;
    rows_.contested_peaks = attribution.contested_peaks;
    regions_ = attribution.regions;
    if (!trackable_attribution(attribution)) return AcquireStatus::NoStripes;
    stage_ = Stage::RowsDone;
    return AcquireStatus::Ok;
}

AcquireStatus LineAcquisition::begin_columns() {
    if (stage_ != Stage::RowsDone) return AcquireStatus::WrongStage;
    for (std::size_t laser = 0; laser < 2; ++laser) {
        histograms_[laser].fill(0U);
        brightest_[laser].fill(0U);
        row_low_[laser].fill(0U);
        row_high_[laser].fill(0U);
    }
    next_row_ = 0;
    skipped_ = false;
    stage_ = Stage::Columns;
    return AcquireStatus::Ok;
}

void LineAcquisition::add_column_row(std::uint16_t v, const std::uint8_t* pixels) {
    const std::uint8_t row_step = extractor_->settings().otsu_row_step;
    for (std::size_t laser = 0; laser < 2; ++laser) {
        const StripeRegion& region = regions_[laser];
        if (!region.found || v < region.rows.top || v > region.rows.bottom) continue;
        keep_brightest(pixels, width_, v, brightest_[laser].data(), row_low_[laser].data(), row_high_[laser].data());
        if ((v - region.rows.top) % row_step == 0) {
            // The row alone, as histogram_of_rows takes it from the region's rows in a frame.
            const image::ImageView row{pixels, width_, 1, width_};
            histogram_of_rows(row, RowRange{0, 0}, histograms_[laser], 1, true, kOtsuColumnStep);
        }
    }
}

AcquireStatus LineAcquisition::finish_columns(FrameResult& seed) {
    if (stage_ != Stage::Columns) return AcquireStatus::WrongStage;
    stage_ = Stage::Idle;
    if (skipped_ || next_row_ != height_) return AcquireStatus::RowsIncomplete;
    const ExtractionSettings& s = extractor_->settings();
    seed = FrameResult{};
    seed.max_sum_row = rows_.max_sum_row;
    seed.roi_top = rows_.roi_top;
    seed.roi_bottom = rows_.roi_bottom;
    seed.peak_count = rows_.peak_count;
    seed.peak_rows = rows_.peak_rows;
    seed.peak_laser = rows_.peak_laser;
    seed.attribution = rows_.attribution;
    seed.unattributed_peaks = rows_.unattributed_peaks;
    seed.contested_peaks = rows_.contested_peaks;
    bool any = false;
    for (std::size_t laser = 0; laser < 2; ++laser) {
        const StripeRegion& region = regions_[laser];
        StripeProfile& profile = seed.stripes[laser];
        profile = StripeProfile{};
        if (!region.found) continue;
        profile.has_pipe_peak = region.has_pipe_peak;
        profile.pipe_peak_row = region.pipe_peak_row;
        profile.seabed_peak_row = region.seabed_peak_row;
        profile.region_top = region.rows.top;
        profile.region_bottom = region.rows.bottom;
        profile.region_bands = region.band_count;
        profile.seabed_peak_depth_mm = region.seabed_depth_mm > 0 ? region.seabed_depth_mm : 0;
        const OtsuResult otsu = otsu_threshold(histograms_[laser]);
        profile.threshold = otsu.threshold;
        profile.background = otsu.background_mean;
        if (!otsu.separable || otsu.foreground_mean - otsu.background_mean < s.min_contrast) continue;
        std::uint16_t valid = 0;
        for (std::uint16_t u = 0; u < width_; ++u) {
            if (brightest_[laser][u] <= otsu.threshold) continue;
            const std::int32_t row = row_low_[laser][u] | (std::int32_t{row_high_[laser][u]} << 8);
            profile.column_class[u] = ColumnClass::Seabed;
            profile.centre_v_q8[u] = row << 8;
            profile.peak[u] = brightest_[laser][u];
            ++valid;
        }
        profile.valid_columns = valid;
        profile.status = valid > 0 ? StripeStatus::NoPipe : StripeStatus::NotFound;
        any = any || valid > 0;
    }
    return any ? AcquireStatus::Ok : AcquireStatus::NoContrast;
}

}  // namespace slv::stripe
