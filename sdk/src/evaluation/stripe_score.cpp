#include "slv/evaluation/stripe_score.hpp"

#include <algorithm>
#include <cmath>

namespace slv::evaluation {

void StripeScore::add(const StripeScore& other) {
    visible += other.visible;
    found += other.found;
    far += other.far;
    sum_squared += other.sum_squared;
    worst = std::max(worst, other.worst);
}

double StripeScore::rms() const { return std::sqrt(sum_squared / std::max(1, found - far)); }

double StripeScore::found_percent() const { return 100.0 * found / std::max(1, visible); }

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
        const double v = profile.centre_v_q8[u] / 256.0;
        double error = 1e9;
        for (const double t : truth[u]) {
            error = std::min(error, std::abs(t - v));
        }
        if (error > 2.0) {
            ++score.far;
        } else {
            score.sum_squared += error * error;
            score.worst = std::max(score.worst, error);
        }
    }
    return score;
}

}  // namespace slv::evaluation
