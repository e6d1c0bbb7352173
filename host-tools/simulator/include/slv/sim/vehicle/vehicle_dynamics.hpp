#pragma once
// 4-DOF rigid body + added mass + drag model of the vehicle in water (Fossen's model reduced to
// surge, sway, heave and yaw, diagonal inertia and damping, origin at the centre of gravity):
//   M_RB nu' + M_A nu_r' + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r = tau + g
// with nu_r = nu - nu_current the velocity relative to the water. Roll and pitch are not dynamic:
// the autopilot holds them (optionally a prescribed small oscillation). Integrated with classic RK4.
#include <Eigen/Core>

#include "slv/sim/vehicle/vehicle_params.hpp"
#include "slv/sim/vehicle/vehicle_state.hpp"
#include "slv/sim/vehicle/water_current.hpp"

namespace slv::sim {

// Generalised thrust applied in B: surge X, sway Y, heave Z (N, FRD) and yaw moment N (N m).
struct BodyWrench {
    double surge_n = 0.0;
    double sway_n = 0.0;
    double heave_n = 0.0;
    double yaw_nm = 0.0;
};

class VehicleDynamics {
public:
    VehicleDynamics(VehicleParams params, WaterCurrent current) : params_(params), current_(current) {}

    // Advances the state by dt_s with the wrench held constant; time_us advances by dt_us.
    // elapsed_s is the run time used for the current's variation and the attitude oscillation.
    void step(VehicleState& state, const BodyWrench& wrench, double elapsed_s, SimTimeUs dt_us) const;

    // Kinetic energy of body + entrained water relative to the ground: 1/2 sum M_i nu_i^2.
    double kineticEnergy(const VehicleState& state) const;

    const VehicleParams& params() const { return params_; }
    const WaterCurrent& current() const { return current_; }

private:
    // x = (x_W, y_W, z_W, heading, u, v, w, r)
    using StateVector = Eigen::Matrix<double, 8, 1>;
    StateVector derivative(const StateVector& x, const BodyWrench& wrench, double t_s) const;

    VehicleParams params_;
    WaterCurrent current_;
};

} // namespace slv::sim
