// The IMU model: rate, white noise at the documented density, turn-on and random-walk bias
// statistics over seeds, gravity in the FRD frame, determinism; and the seeded Gaussian source.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "slv/random/deterministic_rng.hpp"
#include "slv/sim/navigation/imu.hpp"

namespace {

using namespace slv::sim;

struct Stats {
    double mean = 0.0;
    double sigma = 0.0;
};

Stats statsOf(const std::vector<double>& values)
{
    double sum = 0.0;
    for (const double v : values) {
        sum += v;
    }
    const double mean = sum / static_cast<double>(values.size());
    double squares = 0.0;
    for (const double v : values) {
        squares += (v - mean) * (v - mean);
    }
    return {mean, std::sqrt(squares / static_cast<double>(values.size() - 1))};
}

} // namespace

TEST_CASE("the Gaussian source is standard normal and reproducible", "[navigation]")
{
    slv::random::DeterministicRng rng(42);
    std::vector<double> values;
    for (int i = 0; i < 200'000; ++i) {
        values.push_back(rng.gaussian());
    }
    const Stats s = statsOf(values);
    CHECK(std::abs(s.mean) < 0.01);
    CHECK(s.sigma == Approx(1.0).epsilon(0.01));
    slv::random::DeterministicRng again(42);
    CHECK(again.gaussian() == values[0]);
    CHECK(again.gaussian() == values[1]);
}

TEST_CASE("a level IMU at rest measures gravity plus bias with the documented noise", "[navigation]")
{
    ImuParams params;
    ImuModel imu(params, 7);
    CHECK(imu.periodUs() == 5000);
    VehicleState rest;
    const Eigen::Vector3d turn_on_gyro_bias = imu.gyroBias();
    const Eigen::Vector3d turn_on_accel_bias = imu.accelBias();
    std::vector<double> gyro_x;
    std::vector<double> accel_z;
    const int samples = 200 * 60; // one simulated minute
    for (int i = 0; i < samples; ++i) {
        const ImuSample sample = imu.sample(rest);
        gyro_x.push_back(sample.angular_rate.x());
        accel_z.push_back(sample.specific_force.z());
        rest.time_us += imu.periodUs();
    }
    const Stats gyro = statsOf(gyro_x);
    const Stats accel = statsOf(accel_z);
    const double gyro_sigma = params.gyro_noise_density * std::sqrt(params.rate_hz);
    const double accel_sigma = params.accel_noise_density * std::sqrt(params.rate_hz);
    CHECK(gyro.sigma == Approx(gyro_sigma).epsilon(0.05));
    CHECK(accel.sigma == Approx(accel_sigma).epsilon(0.05));
    CHECK(gyro.mean == Approx(turn_on_gyro_bias.x()).margin(4.0 * gyro_sigma / std::sqrt(samples) + 5e-5));
    CHECK(accel.mean == Approx(-kStandardGravity + turn_on_accel_bias.z()).margin(4.0 * accel_sigma / std::sqrt(samples) + 5e-4));
}

TEST_CASE("IMU turn-on bias and bias random walk have the documented spread over seeds", "[navigation]")
{
    ImuParams params;
    std::vector<double> turn_on;
    std::vector<double> walked;
    const int steps = 200 * 100; // 100 s
    for (std::uint64_t seed = 1; seed <= 300; ++seed) {
        ImuModel imu(params, seed);
        const double start = imu.gyroBias().z();
        turn_on.push_back(start);
        VehicleState rest;
        for (int i = 0; i < steps; ++i) {
            imu.sample(rest);
        }
        walked.push_back(imu.gyroBias().z() - start);
    }
    CHECK(statsOf(turn_on).sigma == Approx(params.gyro_turn_on_bias_sigma).epsilon(0.15));
    CHECK(statsOf(walked).sigma == Approx(params.gyro_bias_random_walk * std::sqrt(100.0)).epsilon(0.15));
}

TEST_CASE("the IMU sees the body's acceleration and turn rate", "[navigation]")
{
    ImuParams quiet;
    quiet.gyro_noise_density = quiet.accel_noise_density = 0.0;
    quiet.gyro_bias_random_walk = quiet.accel_bias_random_walk = 0.0;
    quiet.gyro_turn_on_bias_sigma = quiet.accel_turn_on_bias_sigma = 0.0;
    ImuModel imu(quiet, 1);
    VehicleState turning;
    turning.body_velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
    turning.body_angular_rate = Eigen::Vector3d(0.0, 0.0, 0.2);
    turning.body_velocity_derivative = Eigen::Vector3d(0.3, 0.0, 0.0);
    const ImuSample sample = imu.sample(turning);
    // Surge acceleration plus the centripetal term r * u towards the turn (+y).
    CHECK(sample.specific_force.isApprox(Eigen::Vector3d(0.3, 0.2, -kStandardGravity)));
    CHECK(sample.angular_rate.isApprox(Eigen::Vector3d(0.0, 0.0, 0.2)));
}
