#pragma once
// A MEMS IMU (accelerometer + gyro, body frame FRD) sampled at 200 Hz from the true vehicle state:
// output = truth + turn-on bias + random-walk bias + white noise, all seeded.
//
// Default densities are approximate values for a MEMS-grade unit of the Yost Labs TSS-NANO class
// (the IMU inside the DVL A50, paper Sec. IV-C); they are not datasheet-exact:
//   gyro white noise 0.01 deg/s/sqrt(Hz), bias random walk 0.0003 deg/s/sqrt(s), turn-on bias 0.1 deg/s
//   accel white noise 150 ug/sqrt(Hz), bias random walk 3e-5 m/s^2/sqrt(s), turn-on bias 0.02 m/s^2
// Discrete white-noise sigma per sample = density * sqrt(sample rate); a random-walk bias moves by
// sigma_rw * sqrt(dt) per sample.
#include <cstdint>

#include <Eigen/Core>

#include "slv/random/deterministic_rng.hpp"
#include "slv/sim/vehicle/vehicle_state.hpp"

namespace slv::sim {

inline constexpr double kStandardGravity = 9.80665; // m/s^2

struct ImuParams {
    double rate_hz = 200.0;
    double gyro_noise_density = 0.01 * 0.017453292519943295;          // rad/s/sqrt(Hz)
    double gyro_bias_random_walk = 0.0003 * 0.017453292519943295;      // rad/s/sqrt(s)
    double gyro_turn_on_bias_sigma = 0.1 * 0.017453292519943295;       // rad/s
    double accel_noise_density = 150e-6 * kStandardGravity;            // m/s^2/sqrt(Hz)
    double accel_bias_random_walk = 3e-5;                              // m/s^2/sqrt(s)
    double accel_turn_on_bias_sigma = 0.02;                            // m/s^2
};

struct ImuSample {
    SimTimeUs time_us = 0;
    Eigen::Vector3d specific_force = Eigen::Vector3d::Zero(); // m/s^2 in B (level at rest: (0, 0, -g))
    Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();   // rad/s in B
};

class ImuModel {
public:
    ImuModel(const ImuParams& params, std::uint64_t seed);

    SimTimeUs periodUs() const { return period_us_; }
    // One sample from the truth at its time; advances the bias random walks by one period.
    ImuSample sample(const VehicleState& truth);

    // The current true biases (ground truth, for tests and for the DVL's gyro calibration model).
    const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
    const Eigen::Vector3d& accelBias() const { return accel_bias_; }
    const ImuParams& params() const { return params_; }

private:
    Eigen::Vector3d gaussianVector(double sigma);

    ImuParams params_;
    slv::random::DeterministicRng rng_;
    SimTimeUs period_us_;
    Eigen::Vector3d gyro_bias_;
    Eigen::Vector3d accel_bias_;
};

// True specific force in B: inertial acceleration minus gravity, f = a - R_BN g_N.
Eigen::Vector3d trueSpecificForce(const VehicleState& truth);

} // namespace slv::sim
