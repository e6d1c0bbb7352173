#pragma once
// A body-velocity controller standing in for ArduSub in GUIDED with velocity targets
// (SET_POSITION_TARGET_LOCAL_NED in BODY_FRD / BODY_NED with velocity + yaw rate): the target is
// shaped by an acceleration limit (like WPNAV_ACCEL), then a PI loop with a drag feed-forward per
// axis turns it into thrust; the horizontal thrust is scaled down together, as ArduSub's motor mixer
// does, when the vectored thrusters saturate. The controller sees the true velocity (an ideal EKF).
#include "slv/sim/vehicle/vehicle_dynamics.hpp"

namespace slv::sim {

struct BodyVelocityCommand {
    double surge_mps = 0.0;
    double sway_mps = 0.0;
    double heave_mps = 0.0; // FRD: positive = down
    double yaw_rate_rps = 0.0;
};

struct AxisGains {
    double proportional = 0.0; // N per m/s
    double integral = 0.0;     // N per m
    double max_acceleration = 0.0; // target shaping limit, m/s^2 (rad/s^2 for yaw)
};

struct VelocityControllerParams {
    AxisGains surge;
    AxisGains sway;
    AxisGains heave;
    AxisGains yaw;

    // Gains from each axis' total inertia: closed loop of about 0.3 s, integral over about 1 s.
    static VelocityControllerParams forVehicle(const VehicleParams& vehicle);
};

class VelocityController {
public:
    VelocityController(VelocityControllerParams gains, VehicleParams vehicle) : gains_(gains), vehicle_(vehicle) {}

    void setCommand(const BodyVelocityCommand& command) { command_ = command; }
    const BodyVelocityCommand& command() const { return command_; }
    // One control update of dt_s; returns the thrust wrench within the thruster limits.
    BodyWrench update(const VehicleState& state, double dt_s);
    // The shaped target the loop is tracking (for tests and logs).
    const BodyVelocityCommand& shapedTarget() const { return target_; }

private:
    struct AxisState {
        double integral = 0.0;
        double pending_error = 0.0;
        bool saturated_same_sign = false;
    };
    double axisEffort(const AxisGains& gains, const AxisParams& axis, double target, double measured,
                      double target_acceleration, AxisState& state) const;

    VelocityControllerParams gains_;
    VehicleParams vehicle_;
    BodyVelocityCommand command_;
    BodyVelocityCommand target_;
    AxisState surge_;
    AxisState sway_;
    AxisState heave_;
    AxisState yaw_;
    BodyWrench last_wrench_;
};

} // namespace slv::sim
