#pragma once
// The stages of the stripe extraction that read no frame: the settings and sheet tables, each
// laser's pipe search on its centres (pipe_segment.hpp), the stripe profile, and the frame's
// status, boundary points and centroid (eqs. 5, 8). StripeExtractor adds the stages that read the
// frame; line streaming (line_tracker.hpp) feeds this one centres from its windows, so its
// firmware image holds none of the frame stages' memory (their blob table alone is 128 KiB).
#include <array>
#include <bit>
#include <cstdint>

#include "slv/stripe/column_centres.hpp"
#include "slv/stripe/pipe_segment.hpp"
#include "slv/stripe/result.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"

namespace slv::stripe {

class TrackingExtractor {
public:
    // Takes the settings and the sheet geometry (the caller keeps the tables alive) if they are
    // valid together. Refused settings keep the previous ones (or none); a refused geometry leaves
    // the extractor unconfigured (its tables may be the previous ones, reloaded in place and
    // damaged). After reloading a table, configure again.
    SettingsCheck configure(const ExtractionSettings& settings, const SheetGeometry& geometry);

    // Line streaming's extraction: the stripes' centres came from windows the previous frame's
    // centres predicted (window_centres.hpp), so no frame is read. The previous frame's peaks and
    // attribution stand; each laser's centres go through the pipe search as extract()'s do, with
    // no walk to the silhouette ends (the boundary points are the segment's end columns). A
    // previous frame that cannot be tracked (trackable() false) gives StripesAmbiguous: acquire.
    const FrameResult& extract_tracked(const FrameResult& previous, const ColumnCentres& laser1, const ColumnCentres& laser2,
                                       std::uint16_t width);
    // A frame line streaming can track from: an attribution settled on one reading (not the
    // seabeds' lasers open, not crossing pipes, no region in two bands) and a stripe with centres.
    [[nodiscard]] static bool trackable(const FrameResult& previous);
    // A frame without stripes of its own (line streaming's acquisition): the result cleared, with
    // this status.
    const FrameResult& no_stripes(FrameStatus status) {
        result_ = FrameResult{};
        result_.status = status;
        return result_;
    }

    [[nodiscard]] const FrameResult& result() const { return result_; }
    [[nodiscard]] const ExtractionSettings& settings() const { return settings_; }
    [[nodiscard]] const SheetGeometry& geometry() const { return geometry_; }
    [[nodiscard]] bool configured() const { return configured_; }

protected:
    // False (and unconfigured from then on) once a table in use was cleared by a refused load.
    bool tables_usable();
    // After the pipe search: the segment, the counts, the centres copied (mixed columns dropped)
    // and the stripe's status.
    void finish_profile(std::uint16_t width, StripeProfile& profile);
    // The frame's status from the two stripes', and eq. 5's points and eq. 8's centroid.
    void summarise();

    // All-zero bytes until configure(): every member of the object is then zero-initialised, so a
    // static extractor lives in .bss instead of taking its size in flash as an initialised copy.
    ExtractionSettings settings_ = std::bit_cast<ExtractionSettings>(std::array<std::uint8_t, sizeof(ExtractionSettings)>{});
    bool configured_ = false;
    SheetGeometry geometry_{};
    ColumnCentres centres_{};
    PipeSearch pipe_search_{};
    FrameResult result_{};
};

}  // namespace slv::stripe
