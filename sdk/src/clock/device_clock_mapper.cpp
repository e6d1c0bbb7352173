#include "slv/clock/device_clock_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slv::clock {
namespace {

struct Line {
    double mean_x = 0.0;
    double mean_y = 0.0;
    double slope = 1.0;
    double sxx = 0.0;
    double sigma = 0.0;  // residual standard deviation
};

// Least squares y = mean_y + slope (x - mean_x) over the chosen points; sxx 0 if they share one x.
template <class Points, class Chosen>
Line fit(const Points& points, const Chosen& chosen) {
    Line line;
    const double n = static_cast<double>(chosen.size());
    for (std::size_t i : chosen) {
        line.mean_x += points[i].device;
        line.mean_y += points[i].host;
    }
    line.mean_x /= n;
    line.mean_y /= n;
    double sxy = 0.0;
    for (std::size_t i : chosen) {
        const double dx = points[i].device - line.mean_x;
        line.sxx += dx * dx;
        sxy += dx * (points[i].host - line.mean_y);
    }
    line.slope = line.sxx > 0.0 ? sxy / line.sxx : 1.0;
    double ss = 0.0;
    for (std::size_t i : chosen) {
        const double r = points[i].host - (line.mean_y + line.slope * (points[i].device - line.mean_x));
        ss += r * r;
    }
    line.sigma = chosen.size() > 2 ? std::sqrt(ss / (n - 2.0)) : 0.0;
    return line;
}

}  // namespace

const char* describe(SyncResult result) {
    switch (result) {
        case SyncResult::Accepted: return "accepted";
        case SyncResult::BadExchange: return "times out of order (reply before receipt, arrival before sending or a negative round trip)";
        case SyncResult::DeviceReset: return "the device clock went backwards or jumped (a device reset): the mapping starts over";
    }
    return "unknown sync result";
}

void DeviceClockMapper::reset() {
    window_.clear();
    have_ref_ = false;
    fitted_ = false;
    estimate_ = ClockEstimate{};
}

SyncResult DeviceClockMapper::add(const SyncExchange& e) {
    const std::int64_t host_span = e.host_receive_us - e.host_send_us;
    if (host_span < 0 || e.device_reply_us < e.device_receive_us ||
        static_cast<double>(host_span) <
            static_cast<double>(e.device_reply_us - e.device_receive_us) * (1.0 - config_.max_abs_rate_error)) {
        ++rejected_;
        return SyncResult::BadExchange;
    }
    SyncResult result = SyncResult::Accepted;
    if (have_ref_) {
        bool jumped = e.device_receive_us < last_device_us_;
        if (!jumped && fitted_) {
            // Where the line puts this exchange's host midpoint, against where it was.
            const double device_mid = static_cast<double>(static_cast<std::int64_t>(e.device_receive_us - device_ref_)) +
                                      0.5 * static_cast<double>(e.device_reply_us - e.device_receive_us);
            const double host_mid = static_cast<double>(e.host_send_us - host_ref_) + 0.5 * static_cast<double>(host_span);
            jumped = std::abs(line_at(device_mid) - host_mid) > static_cast<double>(config_.reset_jump_us);
        }
        if (jumped) {
            reset();
            ++resets_;
            result = SyncResult::DeviceReset;
        }
    }
    if (!have_ref_) {
        have_ref_ = true;
        device_ref_ = e.device_receive_us;
        host_ref_ = e.host_send_us;
    }
    Point p;
    p.device = static_cast<double>(static_cast<std::int64_t>(e.device_receive_us - device_ref_)) +
               0.5 * static_cast<double>(e.device_reply_us - e.device_receive_us);
    p.host = static_cast<double>(e.host_send_us - host_ref_) + 0.5 * static_cast<double>(host_span);
    p.round_trip = static_cast<double>(host_span) - static_cast<double>(e.device_reply_us - e.device_receive_us);
    window_.push_back(p);
    if (window_.size() > config_.window) window_.erase(window_.begin());
    last_device_us_ = e.device_reply_us;
    newest_device_ = p.device;
    refit();
    return result;
}

void DeviceClockMapper::refit() {
    fitted_ = false;
    estimate_ = ClockEstimate{};
    estimate_.exchanges = window_.size();
    if (window_.size() < config_.min_fit_points || window_.size() < 3) return;

    // The exchanges with the smallest round trips: their midpoints carry the least queueing.
    std::vector<std::size_t> order(window_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return window_[a].round_trip < window_[b].round_trip; });
    const double min_round_trip = window_[order.front()].round_trip;
    const auto kept =
        std::max<std::size_t>(std::max(config_.min_fit_points, config_.min_kept),
                              static_cast<std::size_t>(std::ceil(config_.kept_fraction * static_cast<double>(window_.size()))));
    order.resize(std::min(kept, order.size()));

    // Fit, reject points far off the line (a robust sigma from the median residual), fit again.
    Line line = fit(window_, order);
    std::vector<double> residuals;
    residuals.reserve(order.size());
    for (std::size_t i : order) {
        residuals.push_back(std::abs(window_[i].host - (line.mean_y + line.slope * (window_[i].device - line.mean_x))));
    }
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double robust_sigma = 1.4826 * sorted[sorted.size() / 2];
    const double limit = std::max(4.0 * robust_sigma, 2.0);
    std::vector<std::size_t> inliers;
    for (std::size_t k = 0; k < order.size(); ++k) {
        if (residuals[k] <= limit) inliers.push_back(order[k]);
    }
    if (inliers.size() >= config_.min_fit_points && inliers.size() >= 3) {
        line = fit(window_, inliers);
    } else {
        inliers = order;
    }
    if (line.sxx <= 0.0) return;

    fitted_ = true;
    mean_device_ = line.mean_x;
    intercept_ = line.mean_y;
    rate_ = line.slope;
    sxx_ = line.sxx;
    sigma_ = line.sigma;
    double excess = 0.0;
    double lo = std::numeric_limits<double>::max();
    double hi = std::numeric_limits<double>::lowest();
    for (std::size_t i : inliers) {
        excess += window_[i].round_trip - min_round_trip;
        lo = std::min(lo, window_[i].device);
        hi = std::max(hi, window_[i].device);
    }
    excess_ = 0.5 * excess / static_cast<double>(inliers.size());
    fitted_count_ = inliers.size();

    estimate_.rate = rate_;
    estimate_.device_drift_ppm = (1.0 / rate_ - 1.0) * 1e6;
    estimate_.min_round_trip_us = min_round_trip;
    estimate_.fitted = inliers.size();
    estimate_.uncertainty_us = uncertainty_at(device_ref_ + static_cast<std::uint64_t>(std::max(0.0, newest_device_)));
    estimate_.locked = hi - lo >= static_cast<double>(config_.min_span_us) && std::abs(rate_ - 1.0) <= config_.max_abs_rate_error &&
                       estimate_.uncertainty_us <= config_.max_uncertainty_us;
}

double DeviceClockMapper::uncertainty_at(std::uint64_t device_us) const {
    if (!fitted_) return std::numeric_limits<double>::infinity();
    const double x = static_cast<double>(static_cast<std::int64_t>(device_us - device_ref_));
    const double n = static_cast<double>(fitted_count_);
    const double dx = x - mean_device_;
    return 2.0 * sigma_ * std::sqrt(1.0 / n + dx * dx / sxx_) + excess_;
}

std::optional<std::int64_t> DeviceClockMapper::to_host_us(std::uint64_t device_us) const {
    if (!estimate_.locked) return std::nullopt;
    const double x = static_cast<double>(static_cast<std::int64_t>(device_us - device_ref_));
    return host_ref_ + static_cast<std::int64_t>(std::llround(line_at(x)));
}

}  // namespace slv::clock
