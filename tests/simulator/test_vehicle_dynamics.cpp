// The vehicle model: the velocity loop's step response, thrust saturation, drift in a current,
// energy bookkeeping of the Coriolis/added-mass terms, frame conventions and determinism.
#include <cmath>

#include <catch2/catch.hpp>

#include "slv/sim/vehicle/vehicle_simulator.hpp"

namespace {

using namespace slv::sim;

VehicleSimulatorConfig stillWaterConfig()
{
    VehicleSimulatorConfig config;
    config.start_position_world = Eigen::Vector3d(0.0, 0.0, 2.0);
    return config;
}

} // namespace

TEST_CASE("world and NED frames swap axes as documented", "[vehicle]")
{
    const Eigen::Vector3d world(1.0, 2.0, 3.0);
    CHECK(nedFromWorld(world).isApprox(Eigen::Vector3d(2.0, 1.0, -3.0)));
    CHECK(worldFromNed(nedFromWorld(world)).isApprox(world));
    CHECK((worldFromNedRotation() * nedFromWorld(world)).isApprox(world));

    // Heading 90 deg = east: surging forward moves the vehicle along world +x.
    VehicleSimulatorConfig config = stillWaterConfig();
    config.start_heading_rad = 0.5 * 3.14159265358979323846;
    VehicleSimulator sim(config);
    sim.setCommand({0.5, 0.0, 0.0, 0.0});
    sim.runFor(5'000'000);
    CHECK(sim.state().position_world.x() > 1.0);
    CHECK(std::abs(sim.state().position_world.y()) < 0.05);
    CHECK(sim.state().worldFromBody().col(0).isApprox(Eigen::Vector3d(1.0, 0.0, 0.0), 1e-6));
    // Body z (down) points to world -z.
    CHECK(sim.state().worldFromBody().col(2).isApprox(Eigen::Vector3d(0.0, 0.0, -1.0), 1e-6));
}

TEST_CASE("surge step response reaches the commanded speed", "[vehicle]")
{
    VehicleSimulator sim(stillWaterConfig());
    sim.setCommand({0.5, 0.0, 0.0, 0.0});
    double time_to_90_percent_s = -1.0;
    double peak = 0.0;
    sim.runFor(10'000'000, [&](const VehicleState& s) {
        const double t = secondsFromMicroseconds(s.time_us - kDefaultSimEpochUs);
        if (time_to_90_percent_s < 0.0 && s.body_velocity.x() >= 0.45) {
            time_to_90_percent_s = t;
        }
        peak = std::max(peak, s.body_velocity.x());
    });
    INFO("time to 90 %: " << time_to_90_percent_s << " s, peak " << peak);
    CHECK(time_to_90_percent_s > 0.3); // limited by the 1 m/s^2 target shaping
    CHECK(time_to_90_percent_s < 2.0);
    CHECK(peak < 0.55);                // less than 10 % overshoot
    CHECK(sim.state().body_velocity.x() == Approx(0.5).margin(0.005));
    CHECK(std::abs(sim.state().body_velocity.y()) < 0.005);
    // Heave held despite the positive buoyancy (the integrator learnt it).
    CHECK(std::abs(sim.state().body_velocity.z()) < 0.005);
    CHECK(sim.lastWrench().heave_n == Approx(sim.dynamics().params().net_buoyancy_n).margin(0.05));
}

TEST_CASE("yaw-rate and heave commands are tracked", "[vehicle]")
{
    VehicleSimulator sim(stillWaterConfig());
    sim.setCommand({0.0, 0.0, -0.2, 0.2});
    sim.runFor(8'000'000);
    CHECK(sim.state().yawRate() == Approx(0.2).margin(0.003));
    CHECK(sim.state().body_velocity.z() == Approx(-0.2).margin(0.003));
    CHECK(sim.state().position_world.z() > 2.0 + 1.0); // rose (FRD heave -0.2 = up)
}

TEST_CASE("thrust saturates at the thruster limits", "[vehicle]")
{
    VehicleSimulator sim(stillWaterConfig());
    const VehicleParams& p = sim.dynamics().params();
    sim.setCommand({5.0, 0.0, 0.0, 0.0});
    double max_surge_force = 0.0;
    sim.runFor(30'000'000, [&](const VehicleState&) { max_surge_force = std::max(max_surge_force, std::abs(sim.lastWrench().surge_n)); });
    CHECK(max_surge_force <= p.surge.max_effort + 1e-9);
    // Terminal speed where full thrust equals drag: 4.03 u + 18.18 u^2 = 90 N -> about 2.12 m/s.
    const double a = p.surge.quadratic_drag, b = p.surge.linear_drag, c = -p.surge.max_effort;
    const double terminal = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
    CHECK(sim.state().body_velocity.x() == Approx(terminal).margin(0.01));

    // Surge and yaw share the vectored thrusters: their combined use never exceeds one.
    sim.setCommand({5.0, 2.0, 0.0, 3.0});
    double max_use = 0.0;
    sim.runFor(5'000'000, [&](const VehicleState&) {
        const BodyWrench& w = sim.lastWrench();
        max_use = std::max(max_use, std::abs(w.surge_n) / p.surge.max_effort + std::abs(w.sway_n) / p.sway.max_effort +
                                        std::abs(w.yaw_nm) / p.yaw.max_effort);
    });
    CHECK(max_use <= 1.0 + 1e-9);
    CHECK(max_use > 0.99);
}

TEST_CASE("a water current drifts a vehicle without thrust and is rejected by the velocity loop", "[vehicle]")
{
    VehicleParams params = VehicleParams::blueRov2Heavy();
    params.net_buoyancy_n = 0.0;
    WaterCurrentParams current;
    current.mean_world = Eigen::Vector3d(0.2, 0.0, 0.0); // 0.2 m/s towards east
    const VehicleDynamics passive(params, WaterCurrent(current));
    VehicleState state;
    for (int i = 0; i < 60'000; ++i) {
        passive.step(state, BodyWrench{}, i * 1e-3, 1000);
    }
    const Eigen::Vector3d ground_velocity = state.worldFromBody() * state.body_velocity;
    CHECK(ground_velocity.x() == Approx(0.2).margin(0.002));
    CHECK(std::abs(ground_velocity.y()) < 0.002);
    CHECK(state.position_world.x() > 9.0);

    // Commanded to zero (ArduSub holding zero body velocity over ground): the vehicle moves a little
    // while the integrator learns the current's drag, then stands still.
    VehicleSimulatorConfig config = stillWaterConfig();
    config.current = current;
    VehicleSimulator sim(config);
    sim.setCommand({});
    sim.runFor(30'000'000);
    const Eigen::Vector3d held = sim.state().worldFromBody() * sim.state().body_velocity;
    CHECK(held.norm() < 0.005);
    CHECK(sim.state().position_world.x() > 0.01);
    CHECK(sim.state().position_world.x() < 1.0);
    // Heading north, current from the west: the thrusters push to the left (-sway) with the drag at 0.2 m/s.
    CHECK(sim.lastWrench().sway_n == Approx(-params.sway.drag(0.2)).margin(0.05));
}

TEST_CASE("without thrust, drag only dissipates and the Coriolis terms do no work", "[vehicle]")
{
    VehicleParams params = VehicleParams::blueRov2Heavy();
    params.net_buoyancy_n = 0.0;
    VehicleState initial;
    initial.body_velocity = Eigen::Vector3d(1.0, 0.5, 0.3);
    initial.body_angular_rate = Eigen::Vector3d(0.0, 0.0, 0.5);

    const VehicleDynamics damped(params, WaterCurrent{});
    VehicleState state = initial;
    double energy = damped.kineticEnergy(state);
    const double initial_energy = energy;
    bool monotonic = true;
    for (int i = 0; i < 10'000; ++i) {
        damped.step(state, BodyWrench{}, i * 1e-3, 1000);
        const double next = damped.kineticEnergy(state);
        monotonic = monotonic && next <= energy + 1e-12;
        energy = next;
    }
    CHECK(monotonic);
    CHECK(energy < 0.05 * initial_energy);

    VehicleParams frictionless = params;
    for (AxisParams* axis : {&frictionless.surge, &frictionless.sway, &frictionless.heave, &frictionless.yaw}) {
        axis->linear_drag = 0.0;
        axis->quadratic_drag = 0.0;
    }
    const VehicleDynamics conservative(frictionless, WaterCurrent{});
    state = initial;
    for (int i = 0; i < 10'000; ++i) {
        conservative.step(state, BodyWrench{}, i * 1e-3, 1000);
    }
    CHECK(conservative.kineticEnergy(state) == Approx(initial_energy).epsilon(1e-6));
}

TEST_CASE("the vehicle simulation is deterministic", "[vehicle]")
{
    VehicleSimulatorConfig config = stillWaterConfig();
    config.current.mean_world = Eigen::Vector3d(0.05, -0.1, 0.0);
    config.current.variation_world = Eigen::Vector3d(0.05, 0.05, 0.01);
    config.vehicle.attitude_oscillation.roll_amplitude_rad = 0.01;
    auto run = [&config] {
        VehicleSimulator sim(config);
        sim.setCommand({0.4, 0.1, 0.0, 0.05});
        sim.runFor(7'000'000);
        sim.setCommand({-0.2, 0.0, 0.1, -0.1});
        sim.runFor(3'000'000);
        return sim.state();
    };
    const VehicleState a = run();
    const VehicleState b = run();
    CHECK(a.time_us == b.time_us);
    CHECK(a.time_us == kDefaultSimEpochUs + 10'000'000);
    CHECK(a.position_world == b.position_world);
    CHECK(a.body_velocity == b.body_velocity);
    CHECK(a.heading_rad == b.heading_rad);
    CHECK(a.roll_rad == b.roll_rad);
}
