#pragma once
// The whole stripe extraction of one frame (paper Sec. III-B): row sums, the eq. 2 ROI, eq. 3's
// second-order difference, eq. 4's stripe regions, Otsu, 8-connected blobs with the area filter,
// gray-gravity centres of every column, the pipe segments, eq. 5's four boundary image points and
// eq. 8's centroid. All memory is inside the object (about 150 KiB): make it static on the device.
#include <array>
#include <bit>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/crossing_stripes.hpp"
#include "slv/stripe/otsu.hpp"
#include "slv/stripe/pipe_segment.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/run_components.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"
#include "slv/stripe/stripe_regions.hpp"
#include "slv/stripe/tracking_extractor.hpp"

namespace slv::stripe {

class StripeExtractor : public TrackingExtractor {
public:
    // TrackingExtractor::configure, and forgets the previous frames.
    SettingsCheck configure(const ExtractionSettings& settings, const SheetGeometry& geometry);

    // The camera-to-seabed depth along the optical axis from outside (the DVL's altitude through
    // the mounting), mm; 0 clears it. Only ever used to decide an ambiguous attribution.
    void set_seabed_hint(std::uint16_t depth_mm) { external_hint_mm_ = depth_mm; }

    // Extracts both stripes of a frame of the configured size. The result stays valid until the
    // next call. Without an outside hint, the last attributed frame's seabed (within
    // hint_max_age_frames) is the hint. NotConfigured (nothing extracted) also once a table in use
    // has been cleared by a refused load_table.
    const FrameResult& extract(const image::ImageView& frame);

    [[nodiscard]] const std::uint32_t* row_sums() const { return row_sums_.data(); }
    [[nodiscard]] const std::int32_t* second_difference() const { return second_difference_.data(); }

private:
    // track: Attribution::PipesCross, this laser's followed pipe stripe, whose centres replace the
    // region's in the columns either stripe was followed (crossing_first_..crossing_last_).
    void extract_stripe(const image::ImageView& frame, const StripeRegion& region,
                        const triangulation::CompactSheetTable& sheet, StripeProfile& profile, bool seabed_laser_open,
                        const CrossingTrack* track = nullptr);
    // Attribution::PipesCross: follows the two pipe stripes and tells which is which laser's
    // (track_of_laser); false if they cannot be followed or told apart.
    bool follow_crossing(const image::ImageView& frame, const CrossingReading& reading, std::uint8_t track_of_laser[2]);
    // After find_pipe_segment: the walk to the pipe's silhouette ends (pipe_ends.hpp) and the status
    // that follows from where it stopped.
    void find_pipe_ends(const image::ImageView& frame, const StripeRegion& region, const triangulation::CompactSheetTable& sheet,
                        bool seabed_laser_open, StripeProfile& profile);
    [[nodiscard]] DepthHint current_hint() const;

    // Zero-initialised like the base (a static extractor stays in .bss).
    std::uint16_t external_hint_mm_ = 0;
    // The last attributed frame's seabed depths (valid once have_previous_), and frames since.
    // Zero-initialised like everything here, so a static extractor stays in .bss.
    bool have_previous_ = false;
    std::int32_t previous_seabed_mm_[2] = {0, 0};
    std::uint32_t frames_since_attributed_ = 0;
    std::array<std::uint32_t, image::kMaxHeight> row_sums_{};
    std::array<std::int32_t, image::kMaxHeight> second_difference_{};
    Histogram histogram_{};
    PeakFootprints footprints_{};
    RunComponents components_{};
    ColumnScratch scratch_{};
    CrossingStripes crossing_{};
    std::uint16_t crossing_first_ = 0;  // columns either crossing stripe was followed in and 4 beyond, inclusive
    std::uint16_t crossing_last_ = 0;
};

}  // namespace slv::stripe
