// The simulator's forward optics: Snell's law at each port surface, and the exact round trip
// pixel -> ray in water -> point -> pixel across the whole image, with and without refraction.
#include <algorithm>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "slv/sim/optics/camera_projection.hpp"
#include "slv/sim/optics/refraction.hpp"

namespace {

using slv::optics::SensorGeometry;
using namespace slv::sim::optics;

SensorGeometry reference_like_sensor() { return SensorGeometry{}; }

SensorGeometry without_port_refraction() {
    SensorGeometry s;
    s.port.n_air = s.port.n_glass = s.port.n_water = 1.0;
    return s;
}

SensorGeometry distorted_tilted_sensor() {
    SensorGeometry s;
    s.camera.k1 = -0.12; s.camera.k2 = 0.05; s.camera.p1 = 3e-4; s.camera.p2 = -2e-4; s.camera.k3 = -0.01;
    s.port.normal = Eigen::Vector3d(0.03, -0.02, 1.0).normalized();
    s.port.n_water = 1.345;
    return s;
}

std::vector<Eigen::Vector2d> image_grid(const SensorGeometry& s) {
    std::vector<Eigen::Vector2d> grid;
    const double w = s.camera.width, h = s.camera.height;
    for (int i = 0; i <= 16; ++i)
        for (int j = 0; j <= 16; ++j) grid.emplace_back(-0.5 + (w) * i / 16.0, -0.5 + (h) * j / 16.0);
    grid.emplace_back(s.camera.u0, s.camera.v0);  // the axis itself
    return grid;
}

// Worst round-trip error (px) over the grid and several ranges; also the Newton iterations.
int most_iterations = 0;
double worst_round_trip(const SensorGeometry& s) {
    double worst = 0.0;
    for (const auto& uv : image_grid(s)) {
        const auto passage = pixel_to_water_ray(s, uv);
        REQUIRE(passage);
        for (double range : {1.0, 50.0, 450.0, 700.0, 3000.0}) {
            const Eigen::Vector3d point = passage->outer_point + range * passage->water_direction;
            const auto projected = project_water_point(s, point);
            REQUIRE(projected);
            worst = std::max(worst, (projected->uv - uv).norm());
            most_iterations = std::max(most_iterations, projected->iterations);
        }
    }
    return worst;
}

double sine_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.cross(b).norm(); }

}  // namespace

TEST_CASE("forward projection inverts the pixel ray to 1e-6 px across the image", "[sim][optics]") {
    const double with_port = worst_round_trip(reference_like_sensor());
    const double no_port = worst_round_trip(without_port_refraction());
    const double distorted = worst_round_trip(distorted_tilted_sensor());
    INFO("worst round trip: port " << with_port << " px, no refraction " << no_port << " px, distorted+tilted "
                                   << distorted << " px");
    CHECK(with_port < 1e-6);
    CHECK(no_port < 1e-6);
    CHECK(distorted < 1e-6);
    CHECK(most_iterations <= 12);
    WARN("round trip worst px: port " << with_port << ", no refraction " << no_port << ", distorted+tilted " << distorted
                                      << "; at most " << most_iterations << " Newton iterations");
}

TEST_CASE("undistort inverts distort", "[sim][optics]") {
    const auto s = distorted_tilted_sensor();
    for (const auto& uv : image_grid(s)) {
        const Eigen::Vector3d d = pixel_to_air_direction(s.camera, uv);
        CHECK((air_direction_to_pixel(s.camera, d) - uv).norm() < 1e-9);
    }
}

TEST_CASE("Snell's law holds at both port surfaces to 1e-12", "[sim][optics]") {
    for (const auto& s : {reference_like_sensor(), distorted_tilted_sensor()}) {
        const Eigen::Vector3d& n = s.port.normal;
        double worst_snell = 0.0, worst_coplanar = 0.0, worst_surface = 0.0;
        for (const auto& uv : image_grid(s)) {
            const Eigen::Vector3d air = pixel_to_air_direction(s.camera, uv);
            const auto p = pixel_to_water_ray(s, uv);
            REQUIRE(p);
            worst_snell = std::max({worst_snell,
                                    std::abs(s.port.n_air * sine_between(air, n) -
                                             s.port.n_glass * sine_between(p->glass_direction, n)),
                                    std::abs(s.port.n_glass * sine_between(p->glass_direction, n) -
                                             s.port.n_water * sine_between(p->water_direction, n))});
            worst_coplanar = std::max({worst_coplanar, std::abs(air.cross(n).dot(p->glass_direction)),
                                       std::abs(p->glass_direction.cross(n).dot(p->water_direction))});
            worst_surface = std::max({worst_surface, std::abs(n.dot(p->inner_point) - s.port.d0_mm),
                                      std::abs(n.dot(p->outer_point) - s.port.d0_mm - s.port.glass_thickness_mm)});
        }
        CHECK(worst_snell < 1e-12);
        CHECK(worst_coplanar < 1e-12);
        CHECK(worst_surface < 1e-12);
    }
}

TEST_CASE("refract reports total internal reflection", "[sim][optics]") {
    const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d grazing = Eigen::Vector3d(0.9, 0.0, 0.2).normalized();
    CHECK_FALSE(refract(grazing, n, 1.49, 1.0));
    const auto straight = refract(n, n, 1.0, 1.49);
    REQUIRE(straight);
    CHECK((*straight - n).norm() < 1e-15);
}
