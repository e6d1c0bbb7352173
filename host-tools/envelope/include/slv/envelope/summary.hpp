#pragma once
// The per-frame records of a run and their sums per sweep and mounting: the table's numbers.
#include <map>
#include <string>
#include <vector>

#include "slv/envelope/frame_score.hpp"
#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

// Everything known about one frame after scoring (the truth rows are dropped: only their summary).
struct FrameRecord {
    std::string sweep;
    Mounting mounting = Mounting::Parallel;
    int index = 0;
    CaseParameters parameters;
    TruthSummary truth;
    ImageScore clean;
    ImageScore noisy;
    int saturated_pixels = 0;
    double dvl_hint_mm = 0.0;  // the modelled DVL hint both images were extracted with (0: none)
};

// A frame that breaks one of the per-frame bounds on either image: no features where expected,
// features where the pipe cannot be seen, a centre on the wrong sheet, a boundary point more than
// one column off. (The rates and RMS bounds hold over a sweep, not a frame.)
[[nodiscard]] bool breaks_frame_bounds(const FrameRecord& record);
// The reasons, comma-separated ("no features (pipe at image edge)", "wrong sheet 12", ...); empty if none.
[[nodiscard]] std::string frame_failures(const FrameRecord& record);

// Sums over the frames of one image kind (clean or noisy).
struct ImageSummary {
    int expected_found = 0;  // FeaturesFound on expected frames
    int edge_found = 0;      // FeaturesFound on edge frames (neither right nor wrong)
    int false_features = 0;  // FeaturesFound on not-visible frames
    int wrong_sheet = 0;
    std::array<evaluation::StripeScore, 2> lasers;
    int boundary_points = 0;    // of expected frames with features, four each
    int boundary_within_1 = 0;  // |error| <= 1 column
    double boundary_abs_sum = 0.0;
    double boundary_abs_max = 0.0;
    double boundary_inward_sum = 0.0;
    int lateral_frames = 0;  // eq. 5 effect computed
    double lateral_abs_sum = 0.0;
    double lateral_abs_max = 0.0;
    std::map<std::string, int> expected_statuses;     // status of each expected frame
    std::map<std::string, int> not_visible_statuses;  // status of each not-visible frame

    void add(const ImageScore& score, TruthClass truth_class);
    [[nodiscard]] evaluation::StripeScore centres() const;  // both lasers
    [[nodiscard]] double boundary_abs_mean() const;
    [[nodiscard]] double boundary_inward_mean() const;
    [[nodiscard]] double boundary_within_1_fraction() const;
    [[nodiscard]] double lateral_abs_mean() const;
};

struct SweepSummary {
    std::string sweep;
    Mounting mounting = Mounting::Parallel;
    int frames = 0;
    int expected = 0;
    int edge = 0;
    int not_visible = 0;
    ImageSummary clean;
    ImageSummary noisy;

    void add(const FrameRecord& record);
    // Features found on expected frames / expected frames (1 when none are expected).
    [[nodiscard]] double found_rate(const ImageSummary& image) const;
};

// One summary per (sweep, mounting), in the order they first appear in `records`.
[[nodiscard]] std::vector<SweepSummary> summarise(const std::vector<FrameRecord>& records);
// All of them together (sweep "all").
[[nodiscard]] SweepSummary total(const std::vector<SweepSummary>& summaries, Mounting mounting);

}  // namespace slv::envelope
