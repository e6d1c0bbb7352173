#pragma once
// Line streaming's centres: each column's stripe centre from a window of rows predicted for it
// (from the previous frame's centre in that column), gathered from the rows as the camera
// delivers them, top to bottom. No frame buffer: kWindowRows bytes are kept a column.
//
// In a window the cross-section is the one around the window's brightest pixel (the upper one on
// ties), and its centre is column_centres' rule (cross_section_centre) within the window's rows.
// Where the window holds the whole cross-section with its fringe and the brightest pixel is the
// one the whole-frame extraction starts from, the centre is the whole-frame centre, bit for bit.
// A cross-section that touches the window's first or last row is Clipped: the stripe left the
// predicted rows (the frame loop flags the frame and acquires the stripe again).
#include <array>
#include <cstdint>
#include <span>

#include "slv/image/image_view.hpp"
#include "slv/stripe/column_centres.hpp"

namespace slv::stripe {

// Rows of a column's window: a stripe's cross-section with its fringe (at most 2 + 16 + 2 rows in
// practice; column_centres allows max_stripe_thickness) and the rows it may move by between frames.
inline constexpr std::uint16_t kWindowRows = 32;
inline constexpr std::uint16_t kNoWindow = 0xFFFF;  // a column without a window

enum class WindowStatus : std::uint8_t {
    Ok,
    NotStarted,   // add_row or finish before begin
    RowSkipped,   // a row came out of order or was missed: the windows of its columns are incomplete
    RowsMissing,  // finish before the frame's last row that a window needs
    BadGeometry,  // begin: width or height beyond the image limits, or fewer rows than a window
};
[[nodiscard]] const char* describe(WindowStatus status);

struct WindowCounts {
    std::uint16_t windows = 0;  // columns with a window
    std::uint16_t valid = 0;
    std::uint16_t clipped = 0;  // cross-section at the window's edge: the stripe left the predicted rows
    std::uint16_t thick = 0;
    std::uint16_t empty = 0;  // nothing above the threshold in the window
};

// finish()'s working memory, which several WindowedCentres (one a laser) can share.
struct WindowScratch {
    std::array<std::uint8_t, image::kMaxWidth> brightest_gray{};  // per window: its brightest pixel
    std::array<std::uint16_t, image::kMaxWidth> brightest_row{};  // and that pixel's row in the window
    ColumnScratch peaks{};                                        // the same, as centres_at_peaks takes it
    ColumnCentres window_centres{};                               // per window, rows counted from its top
};

class WindowedCentres {
public:
    // Starts a frame: tops[u] is the first row of column u's window (kNoWindow: none). A window is
    // moved inside the frame if it reaches beyond it (its kWindowRows rows are kept).
    WindowStatus begin(std::span<const std::uint16_t> tops, std::uint16_t width, std::uint16_t height);
    // Row v of the frame (`pixels`: width bytes). Rows come in order, 0 first.
    WindowStatus add_row(std::uint16_t v, const std::uint8_t* pixels);
    // The centres of the windows' columns (the others Empty) once the rows they need have come.
    WindowStatus finish(const CentreSettings& settings, WindowScratch& scratch, ColumnCentres& out, WindowCounts& counts);

private:
    void find_brightest(WindowScratch& scratch) const;

    bool started_ = false;
    bool skipped_ = false;
    std::uint16_t width_ = 0, height_ = 0;
    std::uint16_t next_row_ = 0;  // the row add_row expects
    std::uint16_t count_ = 0;     // columns with a window
    std::uint16_t stride_ = 0;    // bytes a row of the window image: count_ rounded up to a multiple of 8
    // Spans: runs of windows with one top over consecutive columns (a stripe's row changes every
    // few columns), ordered by top, then column. Window i of the image below belongs to the span
    // with first <= i < first + count. At row v the spans whose window holds v are those with top
    // in [v - kWindowRows + 1, v], one contiguous range, and each takes one contiguous piece of
    // the row: a copy of its columns, not a byte a window (10.7 M7 instructions a pixel that way).
    // Built in column order, then sorted by top (a counting sort of the spans, not of the
    // windows: 94 k -> about 30 k M7 instructions a laser on reference_pb).
    struct Span {
        std::uint16_t first = 0;   // index of its first window
        std::uint16_t count = 0;   // windows
        std::uint16_t column = 0;  // column of its first window
        std::uint16_t top = 0;
    };
    std::uint16_t max_top_ = 0;  // the lowest window's top
    std::array<Span, image::kMaxWidth> in_column_order_{};
    std::uint16_t span_count_ = 0;
    std::array<Span, image::kMaxWidth> spans_{};
    std::array<std::uint16_t, image::kMaxHeight + 1> first_span_of_top_{};  // first span with top >= v

    // The windows side by side as one image, count_ wide and kWindowRows high: row k of window i
    // at k * stride_ + i. The centres are column_centres' (centres_at_peaks) on that image.
    std::array<std::uint8_t, image::kMaxWidth * kWindowRows> pixels_{};
};

}  // namespace slv::stripe
