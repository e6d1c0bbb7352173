#pragma once
// 8-connected components of the thresholded stripe region, found on horizontal runs of foreground
// pixels (a run table instead of a label image: bounded memory, no allocation), with the area
// filter that removes noise blobs. Two thresholds (hysteresis): components are grown over pixels
// above the low one and kept only if they hold a pixel above the high one (Otsu's), so the faint
// ends of a stripe on a steep pipe flank stay attached while dim noise is never seeded.
#include <array>
#include <cstdint>

#include "slv/image/image_view.hpp"
#include "slv/stripe/row_peaks.hpp"

namespace slv::stripe {

struct PixelRun {
    std::uint16_t row = 0;
    std::uint16_t first = 0;  // first column, inclusive
    std::uint16_t last = 0;   // last column, inclusive
    std::uint8_t brightest = 0;
};

struct RunThresholds {
    std::uint8_t low = 0;   // pixels > low belong to a run
    std::uint8_t high = 0;  // a component needs a pixel > high (low <= high)
};

class RunComponents {
public:
    static constexpr std::uint16_t kMaxRuns = 8192;

    // Finds the runs of pixels > thresholds.low in `rows` and joins 8-connected ones. Returns
    // false (and holds no runs) if the region has more runs than the table: too noisy to trust.
    bool label(const image::ImageView& image, RowRange rows, RunThresholds thresholds);

    // Keeps the components of at least min_area pixels that hold a pixel > thresholds.high.
    void filter_by_area(std::uint16_t min_area);

    [[nodiscard]] std::uint16_t run_count() const { return run_count_; }
    [[nodiscard]] const PixelRun& run(std::uint16_t i) const { return runs_[i]; }
    [[nodiscard]] bool kept(std::uint16_t i) const { return kept_[i] != 0; }
    // Pixel count of the component that run i belongs to (< 2^21).
    [[nodiscard]] std::uint32_t component_area(std::uint16_t i) const { return area_[root_[i]]; }
    [[nodiscard]] std::uint16_t components() const { return components_; }
    [[nodiscard]] std::uint16_t components_kept() const { return components_kept_; }

private:
    std::uint16_t find_root(std::uint16_t i);
    void join(std::uint16_t a, std::uint16_t b);

    std::array<PixelRun, kMaxRuns> runs_{};
    std::array<std::uint16_t, kMaxRuns> root_{};  // union-find parent, then the root
    std::array<std::uint32_t, kMaxRuns> area_{};  // valid at roots
    std::array<std::uint8_t, kMaxRuns> kept_{};
    std::array<std::uint8_t, kMaxRuns> brightest_{};  // brightest pixel of the component, at roots
    std::uint8_t high_ = 0;
    std::uint16_t run_count_ = 0;
    std::uint16_t components_ = 0;
    std::uint16_t components_kept_ = 0;
};

}  // namespace slv::stripe
