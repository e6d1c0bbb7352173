#include "slv/stripe/line_tracker.hpp"

#include "slv/stripe/otsu.hpp"

namespace slv::stripe {

const char* describe(TrackStatus status) {
    switch (status) {
        case TrackStatus::Tracked: return "tracked: the stripes stayed in their predicted rows";
        case TrackStatus::Lost: return "a stripe left its predicted rows: acquire the next frame again";
        case TrackStatus::NotTrackable: return "the previous frame gives no stripe to track: acquire";
        case TrackStatus::RowsIncomplete: return "a row was missed or the frame ended early: no result for this frame";
    }
    return "unknown track status";
}

namespace {

// The window tops for one laser's stripe (see the header). First each column's row: its centre's,
// gaps of up to max_gap columns bridged by linear interpolation (or each side's row up to the
// middle across a step), the ends carried kEndColumns further. Then the tops: a column keeps its
// left neighbour's top while its row stays 10-21 rows below it (10 rows of margin on either side
// of the centre in a 32-row window), else takes row - 14 rounded down to 4 rows. Neighbouring
// columns then share a top over long runs, and the rows go into the windows in long spans
// (WindowedCentres::add_row): with every column's own top, noisy centres cut the spans short
// (773 k M7 instructions a frame in add_row on no_pipe_snow, 516 k with exact tops on reference_pb).
void place_windows(const StripeProfile& profile, std::uint16_t width, std::uint16_t max_gap,
                   std::array<std::uint16_t, image::kMaxWidth>& tops) {
    for (std::uint16_t u = 0; u < width; ++u) tops[u] = kNoWindow;
    const auto row_of = [&](int u) { return static_cast<std::uint16_t>(profile.centre_v_q8[static_cast<std::size_t>(u)] >> 8); };
    int last = -1;  // the last column with a centre
    int first = -1;
    for (int u = 0; u < width; ++u) {
        if (profile.column_class[static_cast<std::size_t>(u)] == ColumnClass::None) continue;
        const std::int32_t row = row_of(u);
        tops[static_cast<std::size_t>(u)] = static_cast<std::uint16_t>(row);
        if (last >= 0 && u - last > 1 && u - last - 1 <= max_gap) {
            const std::int32_t row0 = row_of(last);
            // Across a step (a pipe's end, where the stripe jumps to the seabed) each side's row
            // is carried to the middle: a window between the two would hold neither.
            const bool step = row - row0 > kWindowRows / 4 || row0 - row > kWindowRows / 4;
            for (int k = last + 1; k < u; ++k) {  // rows < 2^10, gaps < 2^8: products < 2^18
                const std::int32_t r = step ? (2 * (k - last) <= u - last ? row0 : row) : row0 + (row - row0) * (k - last) / (u - last);
                tops[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(r);
            }
        }
        first = first < 0 ? u : first;
        last = u;
    }
    if (first < 0) return;
    for (int k = 1; k <= LineTracker::kEndColumns; ++k) {
        if (first - k >= 0) tops[static_cast<std::size_t>(first - k)] = tops[static_cast<std::size_t>(first)];
        if (last + k < width) tops[static_cast<std::size_t>(last + k)] = tops[static_cast<std::size_t>(last)];
    }
    // Rows to tops, in place.
    std::int32_t top = -1;  // the left neighbour's top (-1: no window there)
    for (std::uint16_t u = 0; u < width; ++u) {
        if (tops[u] == kNoWindow) {
            top = -1;
            continue;
        }
        const std::int32_t row = tops[u];
        if (top < 0 || row < top + 10 || row > top + 21) {
            const std::int32_t t = row - 14;
            top = t < 0 ? 0 : (t & ~3);
        }
        tops[u] = static_cast<std::uint16_t>(top);
    }
}

}  // namespace

TrackStatus LineTracker::begin(const FrameResult& previous, const ExtractionSettings& settings) {
    begun_ = false;
    if (!TrackingExtractor::trackable(previous)) return TrackStatus::NotTrackable;
    previous_ = &previous;
    width_ = settings.image_width;
    for (std::size_t laser = 0; laser < 2; ++laser) {
        const StripeProfile& profile = previous.stripes[laser];
        place_windows(profile, width_, settings.max_column_gap, tops_);
        if (windows_[laser].begin(tops_, width_, settings.image_height) != WindowStatus::Ok) return TrackStatus::RowsIncomplete;
        // The centres' threshold of extract(): the hysteresis' low one over the previous background.
        OtsuResult otsu;
        otsu.threshold = profile.threshold;
        otsu.background_mean = profile.background;
        centre_settings_[laser] = CentreSettings{hysteresis_thresholds(otsu, settings.low_threshold_q8, settings.min_contrast).low,
                                                 profile.background, settings.max_stripe_thickness, settings.centre_fringe};
    }
    begun_ = true;
    return TrackStatus::Tracked;
}

WindowStatus LineTracker::add_row(std::uint16_t v, const std::uint8_t* pixels) {
    if (!begun_) return WindowStatus::NotStarted;
    const WindowStatus a = windows_[0].add_row(v, pixels);
    const WindowStatus b = windows_[1].add_row(v, pixels);
    return a != WindowStatus::Ok ? a : b;
}

TrackStatus LineTracker::finish(TrackingExtractor& extractor, const FrameResult*& result, TrackCounts& counts) {
    result = nullptr;
    counts = TrackCounts{};
    if (!begun_) return TrackStatus::NotTrackable;
    begun_ = false;
    for (std::size_t laser = 0; laser < 2; ++laser) {
        counts.previous_valid[laser] = previous_->stripes[laser].valid_columns;
        if (windows_[laser].finish(centre_settings_[laser], scratch_, centres_[laser], counts.lasers[laser]) != WindowStatus::Ok) {
            return TrackStatus::RowsIncomplete;
        }
    }
    if (previous_ == &extractor.result()) return TrackStatus::NotTrackable;  // begin()'s rule: it would be rewritten
    result = &extractor.extract_tracked(*previous_, centres_[0], centres_[1], width_);
    // Left the predicted rows: a sixteenth of a stripe's windows clipped, or under 3/4 of the
    // centres it had (counts <= 1280: products < 2^15).
    for (std::size_t laser = 0; laser < 2; ++laser) {
        const WindowCounts& c = counts.lasers[laser];
        if (counts.previous_valid[laser] == 0) continue;
        if (c.clipped * 16U > c.windows || c.valid * 4U < counts.previous_valid[laser] * 3U) return TrackStatus::Lost;
    }
    return TrackStatus::Tracked;
}

}  // namespace slv::stripe
