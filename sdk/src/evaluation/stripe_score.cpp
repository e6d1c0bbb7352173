#include "slv/evaluation/stripe_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slv::evaluation {

void StripeScore::add(const StripeScore& other) {
    visible += other.visible;
    found += other.found;
    far += other.far;
    wrong_sheet += other.wrong_sheet;
    sum_squared += other.sum_squared;
    worst = std::max(worst, other.worst);
}

double StripeScore::rms() const { return std::sqrt(sum_squared / std::max(1, found - far)); }

double StripeScore::found_percent() const { return 100.0 * found / std::max(1, visible); }

double distance_to_truth(const ColumnTruth& truth, std::size_t u, double v) {
    double best = std::numeric_limits<double>::infinity();
    if (u < truth.size()) {
        for (const double t : truth[u]) {
            best = std::min(best, std::abs(t - v));
        }
    }
    return best;
}

StripeScore score_stripe(const stripe::StripeProfile& profile, const ColumnTruth& truth) {
    StripeScore score;
    const std::size_t columns = std::min(truth.size(), profile.column_class.size());
    for (std::size_t u = 0; u < columns; ++u) {
        if (truth[u].empty()) {
            continue;
        }
        ++score.visible;
        if (profile.column_class[u] == stripe::ColumnClass::None) {
            continue;
        }
        ++score.found;
        const double error = distance_to_truth(truth, u, profile.centre_v_q8[u] / 256.0);
        if (error > kCentreMatchPx) {
            ++score.far;
        } else {
            score.sum_squared += error * error;
            score.worst = std::max(score.worst, error);
        }
    }
    return score;
}

StripeScore score_stripe(const stripe::StripeProfile& profile, const ColumnTruth& truth,
                         const ColumnTruth& other_laser_truth) {
    StripeScore score = score_stripe(profile, truth);
    for (std::size_t u = 0; u < profile.column_class.size(); ++u) {
        if (profile.column_class[u] == stripe::ColumnClass::None) {
            continue;
        }
        const double v = profile.centre_v_q8[u] / 256.0;
        if (distance_to_truth(other_laser_truth, u, v) <= kCentreMatchPx && distance_to_truth(truth, u, v) > kCentreMatchPx) {
            ++score.wrong_sheet;
        }
    }
    return score;
}

}  // namespace slv::evaluation
