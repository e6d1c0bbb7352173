#include "slv/sim/vehicle/vehicle_simulator.hpp"

namespace slv::sim {

VehicleSimulator::VehicleSimulator(const VehicleSimulatorConfig& config)
    : dynamics_(config.vehicle, WaterCurrent(config.current)),
      controller_(VelocityControllerParams::forVehicle(config.vehicle), config.vehicle),
      start_time_us_(config.start_time_us), step_us_(config.step_us)
{
    state_.time_us = config.start_time_us;
    state_.position_world = config.start_position_world;
    state_.heading_rad = config.start_heading_rad;
}

void VehicleSimulator::step()
{
    const double dt_s = secondsFromMicroseconds(step_us_);
    last_wrench_ = controller_.update(state_, dt_s);
    dynamics_.step(state_, last_wrench_, secondsFromMicroseconds(state_.time_us - start_time_us_), step_us_);
}

void VehicleSimulator::runFor(SimTimeUs duration_us, const std::function<void(const VehicleState&)>& on_step)
{
    const SimTimeUs end_us = state_.time_us + duration_us;
    while (state_.time_us < end_us) {
        step();
        if (on_step) {
            on_step(state_);
        }
    }
}

} // namespace slv::sim
