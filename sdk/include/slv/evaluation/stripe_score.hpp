#pragma once
// How well an extracted stripe profile matches the ground truth: the columns found, those more
// than 2 px from every true centre of their column, and the RMS error of the rest. With the other
// laser's truth too: the centres that lie on the other laser's sheet instead (wrong attribution).
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/stripe/result.hpp"

namespace slv::evaluation {

// The true stripe-centre rows of one laser, per image column (several pieces may cross a column).
using ColumnTruth = std::vector<std::vector<double>>;

// A centre this close to a true row is on it; farther from every true row it is "far".
inline constexpr double kCentreMatchPx = 2.0;

struct StripeScore {
    int visible = 0;  // columns with a ground-truth point
    int found = 0;    // of those, columns with a centre
    int far = 0;      // found more than 2 px from every ground-truth point of the column
    // Centres (in any column) within 2 px of the other laser's truth and more than 2 px from every
    // true row of their own laser: on the wrong sheet. Counted only when the other truth is given.
    int wrong_sheet = 0;
    double sum_squared = 0.0;
    double worst = 0.0;  // largest error of the columns not far

    void add(const StripeScore& other);
    [[nodiscard]] double rms() const;
    [[nodiscard]] double found_percent() const;
};

[[nodiscard]] StripeScore score_stripe(const stripe::StripeProfile& profile, const ColumnTruth& truth);
// The same, and wrong_sheet against `other_laser_truth` (the other laser's rows, per column).
[[nodiscard]] StripeScore score_stripe(const stripe::StripeProfile& profile, const ColumnTruth& truth,
                                       const ColumnTruth& other_laser_truth);

// Both lasers' true rows per column (laser 1 first) from a ground-truth record's "points" (the
// simulator's sidecar, docs/recording.md): columns 0..width-1, points of other columns ignored.
// Throws std::runtime_error starting with `where` (the sidecar and the frame) unless "points" holds
// arrays "laser" (1 or 2), "u" and "v" (finite numbers) of one length.
[[nodiscard]] std::array<ColumnTruth, 2> truth_stripe_rows(const nlohmann::json& truth, int width, const std::string& where);

// The rows of `truth` nearest to v in column u: |v - row|, or infinity without a row there.
[[nodiscard]] double distance_to_truth(const ColumnTruth& truth, std::size_t u, double v);

}  // namespace slv::evaluation
