#include "slv/sim/vehicle/vehicle_dynamics.hpp"

#include <cmath>

namespace slv::sim {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;

Eigen::Matrix3d headingRotation(double heading_rad)
{
    return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
} // namespace

VehicleDynamics::StateVector VehicleDynamics::derivative(const StateVector& x, const BodyWrench& wrench,
                                                         double t_s) const
{
    const double heading = x(3);
    const double u = x(4), v = x(5), w = x(6), r = x(7);
    const Eigen::Matrix3d ned_from_heading = headingRotation(heading);

    // Kinematics: roll and pitch are held near zero, so only the heading rotates the velocity.
    const Eigen::Vector3d ned_rate = ned_from_heading * Eigen::Vector3d(u, v, w);

    // The water's velocity and its rate of change, seen in the (rotating) body frame.
    const Eigen::Vector3d current_ned = nedFromWorld(current_.velocityWorld(t_s));
    const Eigen::Vector3d current_rate_ned = nedFromWorld(current_.accelerationWorld(t_s));
    const Eigen::Vector3d current_body = ned_from_heading.transpose() * current_ned;
    const Eigen::Vector3d current_rate_body = ned_from_heading.transpose() * current_rate_ned +
                                              Eigen::Vector3d(r * current_body.y(), -r * current_body.x(), 0.0);

    const double ur = u - current_body.x(), vr = v - current_body.y(), wr = w - current_body.z();
    const AxisParams& X = params_.surge;
    const AxisParams& Y = params_.sway;
    const AxisParams& Z = params_.heave;
    const AxisParams& N = params_.yaw;

    // Coriolis and centripetal terms of the rigid body (on nu) and of the added mass (on nu_r);
    // they exchange energy between axes and do no work. Added mass acts on the relative
    // acceleration, hence the + M_A * d(nu_current)/dt terms.
    const double surge_accel = (wrench.surge_n + X.rigid_inertia * v * r + Y.added_inertia * vr * r -
                                X.drag(ur) + X.added_inertia * current_rate_body.x()) /
                               X.totalInertia();
    const double sway_accel = (wrench.sway_n - Y.rigid_inertia * u * r - X.added_inertia * ur * r -
                               Y.drag(vr) + Y.added_inertia * current_rate_body.y()) /
                              Y.totalInertia();
    const double heave_accel = (wrench.heave_n - params_.net_buoyancy_n - Z.drag(wr) +
                                Z.added_inertia * current_rate_body.z()) /
                               Z.totalInertia();
    // Munk moment (Y_vdot - X_udot) u_r v_r from the added mass, then drag on the yaw rate.
    const double yaw_accel =
        (wrench.yaw_nm - (Y.added_inertia - X.added_inertia) * ur * vr - N.drag(r)) / N.totalInertia();

    StateVector dx;
    dx.head<3>() = worldFromNed(ned_rate);
    dx(3) = r;
    dx(4) = surge_accel;
    dx(5) = sway_accel;
    dx(6) = heave_accel;
    dx(7) = yaw_accel;
    return dx;
}

void VehicleDynamics::step(VehicleState& state, const BodyWrench& wrench, double elapsed_s, SimTimeUs dt_us) const
{
    const double dt = secondsFromMicroseconds(dt_us);
    StateVector x;
    x << state.position_world, state.heading_rad, state.body_velocity, state.yawRate();

    const StateVector k1 = derivative(x, wrench, elapsed_s);
    const StateVector k2 = derivative(x + 0.5 * dt * k1, wrench, elapsed_s + 0.5 * dt);
    const StateVector k3 = derivative(x + 0.5 * dt * k2, wrench, elapsed_s + 0.5 * dt);
    const StateVector k4 = derivative(x + dt * k3, wrench, elapsed_s + dt);
    x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

    const double t_end = elapsed_s + dt;
    state.time_us += dt_us;
    state.position_world = x.head<3>();
    state.heading_rad = wrapAngle(x(3));
    state.body_velocity = x.segment<3>(4);

    // Prescribed roll/pitch oscillation of the attitude hold (zero by default).
    const AttitudeOscillation& osc = params_.attitude_oscillation;
    const double roll_w = kTwoPi / osc.roll_period_s;
    const double pitch_w = kTwoPi / osc.pitch_period_s;
    state.roll_rad = osc.roll_amplitude_rad * std::sin(roll_w * t_end);
    state.pitch_rad = osc.pitch_amplitude_rad * std::sin(pitch_w * t_end);
    state.body_angular_rate = Eigen::Vector3d(osc.roll_amplitude_rad * roll_w * std::cos(roll_w * t_end),
                                              osc.pitch_amplitude_rad * pitch_w * std::cos(pitch_w * t_end), x(7));
    state.body_velocity_derivative = derivative(x, wrench, t_end).segment<3>(4);
}

double VehicleDynamics::kineticEnergy(const VehicleState& state) const
{
    const Eigen::Vector3d& nu = state.body_velocity;
    const double r = state.yawRate();
    return 0.5 * (params_.surge.totalInertia() * nu.x() * nu.x() + params_.sway.totalInertia() * nu.y() * nu.y() +
                  params_.heave.totalInertia() * nu.z() * nu.z() + params_.yaw.totalInertia() * r * r);
}

} // namespace slv::sim
