#include "slv/sim/vehicle/water_current.hpp"

#include <cmath>

namespace slv::sim {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}

Eigen::Vector3d WaterCurrent::velocityWorld(double t_s) const
{
    const double phase = kTwoPi * t_s / params_.variation_period_s;
    return params_.mean_world + params_.variation_world * std::sin(phase);
}

Eigen::Vector3d WaterCurrent::accelerationWorld(double t_s) const
{
    const double omega = kTwoPi / params_.variation_period_s;
    return params_.variation_world * (omega * std::cos(omega * t_s));
}

} // namespace slv::sim
