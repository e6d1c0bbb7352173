#pragma once
// Water current: a constant velocity in the world frame plus an optional slow sinusoidal variation
// (tidal / eddy-like), acting on the vehicle through its velocity relative to the water.
#include <Eigen/Core>

namespace slv::sim {

struct WaterCurrentParams {
    Eigen::Vector3d mean_world = Eigen::Vector3d::Zero();      // W frame, m/s
    Eigen::Vector3d variation_world = Eigen::Vector3d::Zero(); // amplitude of the sinusoid, m/s
    double variation_period_s = 120.0;
};

class WaterCurrent {
public:
    explicit WaterCurrent(WaterCurrentParams params = {}) : params_(params) {}

    // Velocity of the water in W at time t (seconds since the start of the run).
    Eigen::Vector3d velocityWorld(double t_s) const;
    // Its time derivative in W (needed because added mass acts on the relative acceleration).
    Eigen::Vector3d accelerationWorld(double t_s) const;

private:
    WaterCurrentParams params_;
};

} // namespace slv::sim
