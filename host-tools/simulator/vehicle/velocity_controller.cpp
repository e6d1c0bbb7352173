#include "slv/sim/vehicle/velocity_controller.hpp"

#include <algorithm>
#include <cmath>

namespace slv::sim {

namespace {
constexpr double kClosedLoopTimeConstantS = 0.3;
constexpr double kIntegralTimeS = 1.0;

AxisGains gainsFor(const AxisParams& axis, double max_acceleration)
{
    const double kp = axis.totalInertia() / kClosedLoopTimeConstantS;
    return {kp, kp / kIntegralTimeS, max_acceleration};
}

// Moves value towards goal by at most max_step.
double approach(double value, double goal, double max_step)
{
    return value + std::clamp(goal - value, -max_step, max_step);
}
} // namespace

VelocityControllerParams VelocityControllerParams::forVehicle(const VehicleParams& vehicle)
{
    // Acceleration limits: ArduSub's WPNAV_ACCEL default is 100 cm/s^2 (horizontal); about the
    // same vertically; yaw about 90 deg/s^2 (approximate).
    VelocityControllerParams p;
    p.surge = gainsFor(vehicle.surge, 1.0);
    p.sway = gainsFor(vehicle.sway, 1.0);
    p.heave = gainsFor(vehicle.heave, 1.0);
    p.yaw = gainsFor(vehicle.yaw, 1.57);
    return p;
}

double VelocityController::axisEffort(const AxisGains& gains, const AxisParams& axis, double target, double measured,
                                      double target_acceleration, AxisState& state) const
{
    const double error = target - measured;
    // Feed-forward: drag at the target speed and the inertia of the shaped acceleration.
    const double feed_forward = axis.drag(target) + axis.totalInertia() * target_acceleration;
    const double unclamped = feed_forward + gains.proportional * error + gains.integral * state.integral;
    const double limit = axis.max_effort;
    const double effort = std::clamp(unclamped, -limit, limit);
    state.pending_error = error;
    state.saturated_same_sign = (unclamped > limit && error > 0.0) || (unclamped < -limit && error < 0.0);
    return effort;
}

BodyWrench VelocityController::update(const VehicleState& state, double dt_s)
{
    const BodyVelocityCommand previous = target_;
    target_.surge_mps = approach(target_.surge_mps, command_.surge_mps, gains_.surge.max_acceleration * dt_s);
    target_.sway_mps = approach(target_.sway_mps, command_.sway_mps, gains_.sway.max_acceleration * dt_s);
    target_.heave_mps = approach(target_.heave_mps, command_.heave_mps, gains_.heave.max_acceleration * dt_s);
    target_.yaw_rate_rps = approach(target_.yaw_rate_rps, command_.yaw_rate_rps, gains_.yaw.max_acceleration * dt_s);

    BodyWrench wrench;
    wrench.surge_n = axisEffort(gains_.surge, vehicle_.surge, target_.surge_mps, state.body_velocity.x(),
                                (target_.surge_mps - previous.surge_mps) / dt_s, surge_);
    wrench.sway_n = axisEffort(gains_.sway, vehicle_.sway, target_.sway_mps, state.body_velocity.y(),
                               (target_.sway_mps - previous.sway_mps) / dt_s, sway_);
    // Heave: the integrator also learns the net buoyancy (ArduSub's depth loop does the same).
    wrench.heave_n = axisEffort(gains_.heave, vehicle_.heave, target_.heave_mps, state.body_velocity.z(),
                                (target_.heave_mps - previous.heave_mps) / dt_s, heave_);
    wrench.yaw_nm = axisEffort(gains_.yaw, vehicle_.yaw, target_.yaw_rate_rps, state.yawRate(),
                               (target_.yaw_rate_rps - previous.yaw_rate_rps) / dt_s, yaw_);

    // The four vectored horizontal thrusters share surge, sway and yaw: each thruster's share is
    // +-X/Xmax +-Y/Ymax +-N/Nmax of its limit, so when the sum exceeds one all three are scaled
    // down together (the direction of the horizontal demand is kept, as ArduSub's mixer does).
    const double horizontal_use = std::abs(wrench.surge_n) / vehicle_.surge.max_effort +
                                  std::abs(wrench.sway_n) / vehicle_.sway.max_effort +
                                  std::abs(wrench.yaw_nm) / vehicle_.yaw.max_effort;
    const bool horizontal_saturated = horizontal_use > 1.0;
    if (horizontal_saturated) {
        wrench.surge_n /= horizontal_use;
        wrench.sway_n /= horizontal_use;
        wrench.yaw_nm /= horizontal_use;
    }

    // Anti-windup: integrate only while the output is not pushing further into a limit.
    auto integrate = [dt_s](AxisState& axis, bool blocked) {
        if (!blocked && !axis.saturated_same_sign) {
            axis.integral += axis.pending_error * dt_s;
        }
    };
    integrate(surge_, horizontal_saturated);
    integrate(sway_, horizontal_saturated);
    integrate(heave_, false);
    integrate(yaw_, horizontal_saturated);
    return wrench;
}

} // namespace slv::sim
