#pragma once
// Line streaming's frame: windows placed from the previous frame's stripes, the rows as the camera
// delivers them, and the tracked result (TrackingExtractor::extract_tracked). No frame is kept: the
// windows hold kWindowRows rows a column.
//
// Each laser's windows are centred on the previous frame's centres. Columns without one between
// two that have one, up to max_column_gap apart (the pipe's ends the walk took the centre from, a
// dropped column), get the row between them, or across a step (a pipe's end) each side's row up
// to the middle; the stripe's ends are carried kEndColumns further at their end row (a stripe that
// grows across the image as the vehicle moves). The threshold and background are the previous
// frame's.
//
// A frame whose stripes left the predicted rows (clipped cross-sections, or far fewer centres than
// the previous frame had) is reported as Lost: its result is not to be used, and the next frame is
// acquired again (whole-frame extraction, or the acquisition stages of the line image).
#include <array>
#include <bit>
#include <cstdint>

#include "slv/stripe/tracking_extractor.hpp"
#include "slv/stripe/window_centres.hpp"

namespace slv::stripe {

enum class TrackStatus : std::uint8_t {
    Tracked,         // the stripes stayed in their windows: the result stands
    Lost,            // a stripe left its predicted rows: acquire the next frame again
    NotTrackable,    // the previous frame gives nothing to track (TrackingExtractor::trackable)
    RowsIncomplete,  // a row was missed or the frame ended early (WindowStatus): no result
};
[[nodiscard]] const char* describe(TrackStatus status);

struct TrackCounts {
    std::array<WindowCounts, 2> lasers{};
    std::array<std::uint16_t, 2> previous_valid{};  // centres each laser had in the previous frame
};

class LineTracker {
public:
    static constexpr std::uint16_t kEndColumns = 8;

    // Starts a frame predicted from `previous` (a result of extract() or extract_tracked()), which
    // must stay as it is until finish() and must not be the extractor's own result() (which
    // finish() rewrites; copy it first).
    TrackStatus begin(const FrameResult& previous, const ExtractionSettings& settings);
    WindowStatus add_row(std::uint16_t v, const std::uint8_t* pixels);
    // The frame's result (extract_tracked on the windows' centres) and how the tracking went.
    TrackStatus finish(TrackingExtractor& extractor, const FrameResult*& result, TrackCounts& counts);

private:
    bool begun_ = false;
    const FrameResult* previous_ = nullptr;
    std::uint16_t width_ = 0;
    // Zero bytes until begin() (CentreSettings' defaults are not 0): a static tracker stays in .bss.
    std::array<CentreSettings, 2> centre_settings_ =
        std::bit_cast<std::array<CentreSettings, 2>>(std::array<std::uint8_t, sizeof(std::array<CentreSettings, 2>)>{});
    std::array<WindowedCentres, 2> windows_{};
    WindowScratch scratch_{};  // both lasers' windows finish in it, one after the other
    std::array<ColumnCentres, 2> centres_{};
    std::array<std::uint16_t, image::kMaxWidth> tops_{};
};

}  // namespace slv::stripe
