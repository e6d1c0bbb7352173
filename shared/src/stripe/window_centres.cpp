#include "slv/stripe/window_centres.hpp"

namespace slv::stripe {

const char* describe(WindowStatus status) {
    switch (status) {
        case WindowStatus::Ok: return "ok";
        case WindowStatus::NotStarted: return "no frame begun: call begin() with the windows first";
        case WindowStatus::RowSkipped: return "a row came out of order or was missed: this frame's windows are incomplete";
        case WindowStatus::RowsMissing: return "the frame ended before the last row a window needs";
        case WindowStatus::BadGeometry: return "frame size beyond the image limits, or fewer rows than a window";
    }
    return "unknown window status";
}

WindowStatus WindowedCentres::begin(std::span<const std::uint16_t> tops, std::uint16_t width, std::uint16_t height) {
    started_ = false;
    if (width == 0 || width > image::kMaxWidth || height < kWindowRows || height > image::kMaxHeight || tops.size() < width) {
        return WindowStatus::BadGeometry;
    }
    width_ = width;
    height_ = height;
    next_row_ = 0;
    skipped_ = false;
    const auto last_top = static_cast<std::uint16_t>(height - kWindowRows);
    const auto clamped = [&](std::uint16_t top) { return top > last_top ? last_top : top; };
    // Counting sort by top: first count the windows starting at each row (<= 1280 a row) ...
    for (std::uint32_t v = 0; v <= height; ++v) first_of_top_[v] = 0;
    for (std::uint16_t u = 0; u < width; ++u) {
        if (tops[u] != kNoWindow) ++first_of_top_[clamped(tops[u]) + 1U];
    }
    // ... then each row's first index is the windows starting above it.
    for (std::uint32_t v = 1; v <= height; ++v) {
        first_of_top_[v] = static_cast<std::uint16_t>(first_of_top_[v] + first_of_top_[v - 1]);
    }
    count_ = first_of_top_[height];
    // Placed by a running index per top: first_of_top_[top] moves on by one a window, ending at
    // the next row's start, so it is shifted back afterwards.
    for (std::uint16_t u = 0; u < width; ++u) {
        if (tops[u] == kNoWindow) continue;
        const std::uint16_t top = clamped(tops[u]);
        const std::uint16_t i = first_of_top_[top]++;
        column_[i] = u;
        top_[i] = top;
    }
    for (std::uint32_t v = height; v > 0; --v) first_of_top_[v] = first_of_top_[v - 1];
    first_of_top_[0] = 0;
    started_ = true;
    return WindowStatus::Ok;
}

WindowStatus WindowedCentres::add_row(std::uint16_t v, const std::uint8_t* pixels) {
    if (!started_) return WindowStatus::NotStarted;
    WindowStatus status = WindowStatus::Ok;
    if (v != next_row_ || v >= height_) {
        skipped_ = true;
        status = WindowStatus::RowSkipped;
        if (v >= height_) return status;
    }
    next_row_ = static_cast<std::uint16_t>(v + 1);
    // The windows holding row v: tops in [v - kWindowRows + 1, v].
    const std::uint16_t from = first_of_top_[v + 1U > kWindowRows ? v + 1U - kWindowRows : 0U];
    const std::uint16_t to = first_of_top_[v + 1U];
    for (std::uint32_t i = from; i < to; ++i) {
        pixels_[(v - top_[i]) * std::uint32_t{count_} + i] = pixels[column_[i]];
    }
    return status;
}

WindowStatus WindowedCentres::finish(const CentreSettings& settings, ColumnCentres& out, WindowCounts& counts) {
    counts = WindowCounts{};
    for (std::uint32_t u = 0; u < image::kMaxWidth; ++u) {
        out.state[u] = ColumnState::Empty;
        out.v_q8[u] = 0;
        out.peak[u] = 0;
    }
    if (!started_) return WindowStatus::NotStarted;
    if (skipped_) return WindowStatus::RowSkipped;  // stale bytes in some window: no centre from any
    // The last window ends kWindowRows - 1 rows below its top.
    if (count_ > 0 && top_[count_ - 1U] + kWindowRows > next_row_) return WindowStatus::RowsMissing;
    counts.windows = count_;
    if (count_ == 0) return WindowStatus::Ok;
    // Each window's brightest pixel, the upper one on ties (column_centres' rule within a
    // component); none where nothing is above the threshold.
    for (std::uint32_t i = 0; i < count_; ++i) {
        std::uint32_t brightest = 0;
        std::uint8_t gray = pixels_[i];
        for (std::uint32_t k = 1; k < kWindowRows; ++k) {
            const std::uint8_t g = pixels_[k * count_ + i];
            if (g > gray) {
                gray = g;
                brightest = k;
            }
        }
        peaks_.best_key[i] = gray > settings.threshold ? gray : 0U;
        peaks_.best_row[i] = static_cast<std::uint16_t>(brightest);
        window_centres_.state[i] = ColumnState::Empty;
        window_centres_.v_q8[i] = 0;
        window_centres_.peak[i] = 0;
    }
    const image::ImageView windows{pixels_.data(), count_, kWindowRows, count_};
    centres_at_peaks(windows, RowRange{0, kWindowRows - 1}, settings, peaks_, window_centres_);
    for (std::uint32_t i = 0; i < count_; ++i) {
        const std::uint16_t u = column_[i];
        const ColumnState state = window_centres_.state[i];
        out.state[u] = state;
        out.peak[u] = window_centres_.peak[i];
        // Rows from the window's top: + top * 256 (< 2^18) is the frame's row, Q23.8.
        out.v_q8[u] = state == ColumnState::Valid ? window_centres_.v_q8[i] + (std::int32_t{top_[i]} << 8) : 0;
        switch (state) {
            case ColumnState::Valid: ++counts.valid; break;
            case ColumnState::Clipped: ++counts.clipped; break;
            case ColumnState::Thick: ++counts.thick; break;
            case ColumnState::Empty: ++counts.empty; break;
        }
    }
    return WindowStatus::Ok;
}

}  // namespace slv::stripe
