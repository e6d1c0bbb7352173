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
#include "slv/stripe/otsu.hpp"
#include "slv/stripe/pipe_segment.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/run_components.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/stripe_regions.hpp"

namespace slv::stripe {

class StripeExtractor {
public:
    // Takes the settings if they are valid; otherwise keeps the previous ones (or none).
    SettingsCheck configure(const ExtractionSettings& settings);

    // Extracts both stripes of a frame of the configured size. The result stays valid until the
    // next call.
    const FrameResult& extract(const image::ImageView& frame);

    [[nodiscard]] const FrameResult& result() const { return result_; }
    [[nodiscard]] const ExtractionSettings& settings() const { return settings_; }
    [[nodiscard]] const std::uint32_t* row_sums() const { return row_sums_.data(); }
    [[nodiscard]] const std::int32_t* second_difference() const { return second_difference_.data(); }

private:
    void extract_stripe(const image::ImageView& frame, const StripeRegion& region, PipeSide pipe_side,
                        StripeProfile& profile);
    void summarise();

    // All-zero bytes until configure(): every member of the object is then zero-initialised, so a
    // static extractor lives in .bss instead of taking its size in flash as an initialised copy.
    ExtractionSettings settings_ = std::bit_cast<ExtractionSettings>(std::array<std::uint8_t, sizeof(ExtractionSettings)>{});
    bool configured_ = false;
    std::array<std::uint32_t, image::kMaxHeight> row_sums_{};
    std::array<std::int32_t, image::kMaxHeight> second_difference_{};
    Histogram histogram_{};
    RunComponents components_{};
    ColumnScratch scratch_{};
    ColumnCentres centres_{};
    PipeSearch pipe_search_{};
    FrameResult result_{};
};

}  // namespace slv::stripe
