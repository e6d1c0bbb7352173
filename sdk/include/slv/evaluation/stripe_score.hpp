#pragma once
// How well an extracted stripe profile matches the ground truth: the columns found, those more
// than 2 px from every true centre of their column, and the RMS error of the rest.
#include <vector>

#include "slv/stripe/result.hpp"

namespace slv::evaluation {

// The true stripe-centre rows of one laser, per image column (several pieces may cross a column).
using ColumnTruth = std::vector<std::vector<double>>;

struct StripeScore {
    int visible = 0;  // columns with a ground-truth point
    int found = 0;    // of those, columns with a centre
    int far = 0;      // found more than 2 px from every ground-truth point of the column
    double sum_squared = 0.0;
    double worst = 0.0;  // largest error of the columns not far

    void add(const StripeScore& other);
    [[nodiscard]] double rms() const;
    [[nodiscard]] double found_percent() const;
};

[[nodiscard]] StripeScore score_stripe(const stripe::StripeProfile& profile, const ColumnTruth& truth);

}  // namespace slv::evaluation
