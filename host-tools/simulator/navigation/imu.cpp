#include "slv/sim/navigation/imu.hpp"

#include <cmath>

namespace slv::sim {

Eigen::Vector3d trueSpecificForce(const VehicleState& truth)
{
    const Eigen::Vector3d gravity_ned(0.0, 0.0, kStandardGravity);
    return truth.bodyAcceleration() - truth.nedFromBody().transpose() * gravity_ned;
}

ImuModel::ImuModel(const ImuParams& params, std::uint64_t seed)
    : params_(params), rng_(seed), period_us_(microsecondsFromSeconds(1.0 / params.rate_hz))
{
    gyro_bias_ = gaussianVector(params_.gyro_turn_on_bias_sigma);
    accel_bias_ = gaussianVector(params_.accel_turn_on_bias_sigma);
}

Eigen::Vector3d ImuModel::gaussianVector(double sigma)
{
    const double x = rng_.normal(0.0, sigma);
    const double y = rng_.normal(0.0, sigma);
    const double z = rng_.normal(0.0, sigma);
    return {x, y, z};
}

ImuSample ImuModel::sample(const VehicleState& truth)
{
    const double dt = secondsFromMicroseconds(period_us_);
    const double sqrt_rate = std::sqrt(params_.rate_hz);

    ImuSample out;
    out.time_us = truth.time_us;
    out.angular_rate = truth.body_angular_rate + gyro_bias_ + gaussianVector(params_.gyro_noise_density * sqrt_rate);
    out.specific_force =
        trueSpecificForce(truth) + accel_bias_ + gaussianVector(params_.accel_noise_density * sqrt_rate);

    gyro_bias_ += gaussianVector(params_.gyro_bias_random_walk * std::sqrt(dt));
    accel_bias_ += gaussianVector(params_.accel_bias_random_walk * std::sqrt(dt));
    return out;
}

} // namespace slv::sim
