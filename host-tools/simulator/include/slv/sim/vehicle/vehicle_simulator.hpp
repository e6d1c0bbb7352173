#pragma once
// The vehicle as the rest of the simulation sees it: dynamics + velocity controller on the one
// clock, stepped at a fixed 1 kHz (1000 us) so that every run is deterministic.
#include <functional>

#include "slv/sim/navigation/sim_clock.hpp"
#include "slv/sim/vehicle/velocity_controller.hpp"

namespace slv::sim {

struct VehicleSimulatorConfig {
    VehicleParams vehicle = VehicleParams::blueRov2Heavy();
    WaterCurrentParams current;
    SimTimeUs start_time_us = kDefaultSimEpochUs;
    Eigen::Vector3d start_position_world{0.0, 0.0, 2.0};
    double start_heading_rad = 0.0;
    SimTimeUs step_us = 1000;
};

class VehicleSimulator {
public:
    explicit VehicleSimulator(const VehicleSimulatorConfig& config = {});

    void setCommand(const BodyVelocityCommand& command) { controller_.setCommand(command); }
    void step();
    // Steps until at least duration_us has passed; calls on_step after every step (may be empty).
    void runFor(SimTimeUs duration_us, const std::function<void(const VehicleState&)>& on_step = {});

    const VehicleState& state() const { return state_; }
    VehicleState& mutableState() { return state_; }
    const BodyWrench& lastWrench() const { return last_wrench_; }
    const VehicleDynamics& dynamics() const { return dynamics_; }
    SimTimeUs nowUs() const { return state_.time_us; }
    SimTimeUs stepUs() const { return step_us_; }

private:
    VehicleDynamics dynamics_;
    VelocityController controller_;
    VehicleState state_;
    BodyWrench last_wrench_;
    SimTimeUs start_time_us_;
    SimTimeUs step_us_;
};

} // namespace slv::sim
