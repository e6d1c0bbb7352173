#include "slv/sim/survey/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slv/sim/vehicle/frames.hpp"

namespace slv::sim {

PathFollower::PathFollower(std::vector<Eigen::Vector3d> path, PathFollowerSettings settings)
    : path_(std::move(path)), settings_(settings) {
    if (path_.size() < 2) {
        throw std::invalid_argument("path follower: the path needs at least two points");
    }
    cumulative_.push_back(0.0);
    for (std::size_t i = 1; i < path_.size(); ++i) {
        const double length = (path_[i] - path_[i - 1]).norm();
        if (length <= 0.0) {
            throw std::invalid_argument("path follower: two consecutive path points coincide");
        }
        cumulative_.push_back(cumulative_.back() + length);
    }
}

std::size_t PathFollower::segment_end(double along) const {
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), along);
    return std::clamp<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), 1, path_.size() - 1);
}

Eigen::Vector3d PathFollower::point_at(double along) const {
    along = std::clamp(along, 0.0, length_m());
    const std::size_t i = segment_end(along);
    const double t = (along - cumulative_[i - 1]) / (cumulative_[i] - cumulative_[i - 1]);
    return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

Eigen::Vector3d PathFollower::tangent_at(double along) const {
    const std::size_t i = segment_end(std::clamp(along, 0.0, length_m()));
    return (path_[i] - path_[i - 1]).normalized();
}

double PathFollower::closest_along(const Eigen::Vector3d& p) const {
    double best_distance = 1e300;
    double best_along = 0.0;
    for (std::size_t i = 1; i < path_.size(); ++i) {
        // Horizontal distance: the vehicle flies above the path.
        const Eigen::Vector2d a = path_[i - 1].head<2>();
        const Eigen::Vector2d ab = path_[i].head<2>() - a;
        const double t = ab.squaredNorm() > 0.0 ? std::clamp((p.head<2>() - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
        const double distance = (a + t * ab - p.head<2>()).norm();
        if (distance < best_distance) {
            best_distance = distance;
            best_along = cumulative_[i - 1] + t * (cumulative_[i] - cumulative_[i - 1]);
        }
    }
    return best_along;
}

BodyVelocityCommand PathFollower::command(const VehicleState& state, PathProgress* progress) const {
    const Eigen::Vector3d& p = state.position_world;
    const double along = closest_along(p);
    const Eigen::Vector3d on_path = point_at(along);
    const Eigen::Vector3d tangent = tangent_at(along);
    const Eigen::Vector2d to_carrot = point_at(along + settings_.lookahead_m).head<2>() - p.head<2>();
    // Headings are clockwise from north (world +y): atan2(east, north).
    const double desired_heading =
        to_carrot.norm() > 1e-9 ? std::atan2(to_carrot.x(), to_carrot.y()) : std::atan2(tangent.x(), tangent.y());
    const Eigen::Vector2d forward(std::sin(state.heading_rad), std::cos(state.heading_rad));
    const Eigen::Vector2d port(-forward.y(), forward.x());
    const double cross_track = (on_path.head<2>() - p.head<2>()).dot(port);
    const double height_error = on_path.z() + settings_.height_m - p.z();
    const bool finished = along + settings_.lookahead_m >= length_m();

    BodyVelocityCommand c;
    c.surge_mps = finished ? 0.0 : settings_.speed_mps;
    c.sway_mps = std::clamp(-settings_.cross_track_gain * cross_track, -settings_.max_sway_mps, settings_.max_sway_mps);
    c.heave_mps = -settings_.height_gain * height_error;  // FRD: down is positive
    c.yaw_rate_rps = std::clamp(settings_.heading_gain * wrapAngle(desired_heading - state.heading_rad),
                                -settings_.max_yaw_rate_rps, settings_.max_yaw_rate_rps);
    if (progress != nullptr) {
        *progress = PathProgress{along, cross_track, finished};
    }
    return c;
}

}  // namespace slv::sim
