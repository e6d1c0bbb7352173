#pragma once
// Steers the simulated vehicle along a pipeline's centre line, as a pilot or a mission planner
// that knows where the pipe is would: the survey's reference trajectory. (Tracking from the
// sensor's own features is the tracking issue's job, not the simulator's.)
// Frames as in vehicle/frames.hpp: world x east, y north, z up, metres; heading clockwise from
// north; commands in the body frame FRD.
#include <vector>

#include <Eigen/Core>

#include "slv/sim/vehicle/vehicle_state.hpp"
#include "slv/sim/vehicle/velocity_controller.hpp"

namespace slv::sim {

struct PathFollowerSettings {
    double speed_mps = 0.15;        // along the pipe
    double lookahead_m = 0.4;       // carrot distance along the path
    double height_m = 0.525;        // vehicle reference point above the path's points
    double cross_track_gain = 0.8;  // 1/s: sideways speed per metre of cross-track error
    double height_gain = 0.8;       // 1/s
    double heading_gain = 1.2;      // 1/s: yaw rate per rad of heading error
    double max_sway_mps = 0.15;
    double max_yaw_rate_rps = 0.35;
};

struct PathProgress {
    double along_m = 0.0;        // arc length of the closest point on the path
    double cross_track_m = 0.0;  // signed: positive = the path lies to port (left) of the vehicle
    bool finished = false;       // within one lookahead of the end
};

class PathFollower {
public:
    // path: the centre line's vertices (at least two, distinct), world frame, metres.
    PathFollower(std::vector<Eigen::Vector3d> path, PathFollowerSettings settings);

    [[nodiscard]] BodyVelocityCommand command(const VehicleState& state, PathProgress* progress = nullptr) const;
    [[nodiscard]] double length_m() const { return cumulative_.back(); }
    // The point at arc length s (clamped to the path) and the unit tangent there.
    [[nodiscard]] Eigen::Vector3d point_at(double along_m) const;
    [[nodiscard]] Eigen::Vector3d tangent_at(double along_m) const;

private:
    [[nodiscard]] double closest_along(const Eigen::Vector3d& p) const;
    [[nodiscard]] std::size_t segment_end(double along_m) const;

    std::vector<Eigen::Vector3d> path_;
    std::vector<double> cumulative_;  // arc length at each vertex
    PathFollowerSettings settings_;
};

}  // namespace slv::sim
