#include "slv/evaluation/stripe_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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

std::array<ColumnTruth, 2> truth_stripe_rows(const nlohmann::json& truth_json, int width, const std::string& where_from) {
    const std::string where = where_from + ": ";
    const std::string what_to_do = " (the sidecar is damaged or not slv-sim's: regenerate it, or move it away to replay without scores)";
    if (!truth_json.is_object() || !truth_json.contains("points") || !truth_json["points"].is_object()) {
        throw std::runtime_error(where + "no \"points\" object" + what_to_do);
    }
    const nlohmann::json& points = truth_json["points"];
    for (const char* key : {"laser", "u", "v"}) {
        if (!points.contains(key) || !points[key].is_array()) {
            throw std::runtime_error(where + "points." + key + " is missing or not an array" + what_to_do);
        }
    }
    const std::size_t count = points["laser"].size();
    for (const char* key : {"u", "v"}) {
        if (points[key].size() != count) {
            throw std::runtime_error(where + "points." + key + " has " + std::to_string(points[key].size()) + " entries, points.laser " +
                                     std::to_string(count) + what_to_do);
        }
    }
    std::array<ColumnTruth, 2> truth;
    for (auto& rows : truth) {
        rows.resize(static_cast<std::size_t>(width));
    }
    for (std::size_t i = 0; i < count; ++i) {
        const nlohmann::json& laser = points["laser"][i];
        const nlohmann::json& u = points["u"][i];
        const nlohmann::json& v = points["v"][i];
        if (!laser.is_number_integer() || (laser.get<int>() != 1 && laser.get<int>() != 2)) {
            throw std::runtime_error(where + "points.laser[" + std::to_string(i) + "] is " + laser.dump() + ", not 1 or 2" + what_to_do);
        }
        for (const auto& [key, value] : {std::pair{"u", &u}, std::pair{"v", &v}}) {
            if (!value->is_number() || !std::isfinite(value->get<double>())) {
                throw std::runtime_error(where + "points." + key + "[" + std::to_string(i) + "] is " + value->dump() +
                                         ", not a finite number" + what_to_do);
            }
        }
        const long column = std::lround(u.get<double>());
        if (column >= 0 && column < width) {
            truth[static_cast<std::size_t>(laser.get<int>() - 1)][static_cast<std::size_t>(column)].push_back(v.get<double>());
        }
    }
    return truth;
}

}  // namespace slv::evaluation
