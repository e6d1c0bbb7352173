#include "slv/stripe/run_components.hpp"

namespace slv::stripe {

std::uint16_t RunComponents::find_root(std::uint16_t i) {
    while (root_[i] != i) {
        root_[i] = root_[root_[i]];  // path halving
        i = root_[i];
    }
    return i;
}

void RunComponents::join(std::uint16_t a, std::uint16_t b) {
    const std::uint16_t ra = find_root(a);
    const std::uint16_t rb = find_root(b);
    // The smaller index becomes the root, so labels do not depend on join order.
    if (ra < rb) {
        root_[rb] = ra;
    } else if (rb < ra) {
        root_[ra] = rb;
    }
}

bool RunComponents::label(const image::ImageView& image, RowRange rows, RunThresholds thresholds) {
    const std::uint8_t threshold = thresholds.low;
    high_ = thresholds.high;
    run_count_ = 0;
    components_ = 0;
    components_kept_ = 0;
    std::uint16_t previous_begin = 0;  // runs of the previous row: [previous_begin, previous_end)
    std::uint16_t previous_end = 0;
    for (std::uint32_t v = rows.top; v <= rows.bottom; ++v) {
        const std::uint8_t* row = image.row(static_cast<std::uint16_t>(v));
        const std::uint16_t row_begin = run_count_;
        std::uint16_t u = 0;
        while (u < image.width) {
            if (row[u] <= threshold) {
                ++u;
                continue;
            }
            const std::uint16_t first = u;
            std::uint8_t brightest = 0;
            while (u < image.width && row[u] > threshold) {
                brightest = row[u] > brightest ? row[u] : brightest;
                ++u;
            }
            if (run_count_ == kMaxRuns) {
                run_count_ = 0;
                return false;
            }
            const std::uint16_t index = run_count_++;
            runs_[index] = PixelRun{static_cast<std::uint16_t>(v), first, static_cast<std::uint16_t>(u - 1), brightest};
            root_[index] = index;
        }
        // 8-connectivity: runs of adjacent rows touch if their column spans, widened by one, overlap.
        // Both lists are sorted by column, so one merge pass finds every touching pair.
        std::uint16_t p = previous_begin;
        for (std::uint16_t c = row_begin; c < run_count_; ++c) {
            while (p < previous_end && runs_[p].last + 1 < runs_[c].first) {
                ++p;
            }
            for (std::uint16_t q = p; q < previous_end && runs_[q].first <= runs_[c].last + 1; ++q) {
                join(c, q);
            }
        }
        previous_begin = row_begin;
        previous_end = run_count_;
    }
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        area_[i] = 0;
        brightest_[i] = 0;
    }
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        root_[i] = find_root(i);
        if (root_[i] == i) {
            ++components_;
        }
        area_[root_[i]] += std::uint32_t{runs_[i].last} - runs_[i].first + 1U;
        if (runs_[i].brightest > brightest_[root_[i]]) {
            brightest_[root_[i]] = runs_[i].brightest;
        }
    }
    return true;
}

void RunComponents::filter_by_area(std::uint16_t min_area) {
    components_kept_ = 0;
    for (std::uint16_t i = 0; i < run_count_; ++i) {
        kept_[i] = area_[root_[i]] >= min_area && brightest_[root_[i]] > high_ ? 1 : 0;
        if (root_[i] == i && kept_[i] != 0) {
            ++components_kept_;
        }
    }
}

}  // namespace slv::stripe
