// The survey's reference trajectory: the path follower's commands steer a vehicle onto the pipe.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "slv/sim/survey/path_follower.hpp"

using namespace slv::sim;

namespace {

// A kinematic vehicle that does exactly what it is told (the dynamics are tested elsewhere).
VehicleState step(VehicleState s, const BodyVelocityCommand& c, double dt) {
    const Eigen::Vector2d forward(std::sin(s.heading_rad), std::cos(s.heading_rad));  // east, north
    const Eigen::Vector2d starboard(forward.y(), -forward.x());
    s.position_world.head<2>() += dt * (c.surge_mps * forward + c.sway_mps * starboard);
    s.position_world.z() -= dt * c.heave_mps;
    s.heading_rad += dt * c.yaw_rate_rps;  // FRD: positive turns clockwise, like the heading
    return s;
}

VehicleState at(double east, double north, double up, double heading) {
    VehicleState s;
    s.position_world = Eigen::Vector3d(east, north, up);
    s.heading_rad = heading;
    return s;
}

}  // namespace

TEST_CASE("path follower converges onto a straight pipe from an offset start", "[survey]") {
    // A pipe running east: heading pi/2.
    PathFollower follower({{0, 0, 0.0375}, {5, 0, 0.0375}}, PathFollowerSettings{});
    VehicleState s = at(0.0, 0.3, 0.7, std::numbers::pi / 2 - 0.3);
    PathProgress progress;
    for (int i = 0; i < 2000; ++i) {
        s = step(s, follower.command(s, &progress), 0.01);
    }
    REQUIRE(std::abs(s.position_world.y()) < 0.005);
    REQUIRE(std::abs(s.heading_rad - std::numbers::pi / 2) < 0.02);
    REQUIRE(std::abs(s.position_world.z() - (0.0375 + 0.525)) < 0.002);
    REQUIRE(progress.along_m > 2.5);
}

TEST_CASE("path follower takes a 45 degree bend and stops at the end", "[survey]") {
    const double c = std::cos(std::numbers::pi / 4);
    // North 0.6 m, then turn 45 deg to the east for 0.8 m.
    PathFollower follower({{0, 0, 0.0375}, {0, 0.6, 0.0375}, {0.8 * c, 0.6 + 0.8 * c, 0.0375}}, PathFollowerSettings{});
    REQUIRE(follower.length_m() == Approx(1.4));
    VehicleState s = at(0.0, 0.0, 0.5625, 0.0);
    PathProgress progress;
    double worst_after_bend = 0.0;
    for (int i = 0; i < 3000 && !progress.finished; ++i) {
        s = step(s, follower.command(s, &progress), 0.01);
        if (progress.along_m > 1.0) {
            worst_after_bend = std::max(worst_after_bend, std::abs(progress.cross_track_m));
        }
    }
    REQUIRE(progress.finished);
    REQUIRE(worst_after_bend < 0.06);
    REQUIRE(std::abs(s.heading_rad - std::numbers::pi / 4) < 0.15);
    REQUIRE(follower.command(s).surge_mps == 0.0);
}

TEST_CASE("path follower refuses a degenerate path", "[survey]") {
    REQUIRE_THROWS_AS(PathFollower({{0, 0, 0}}, {}), std::invalid_argument);
    REQUIRE_THROWS_AS(PathFollower({{0, 0, 0}, {0, 0, 0}}, {}), std::invalid_argument);
}
