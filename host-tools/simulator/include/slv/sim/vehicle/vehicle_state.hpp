#pragma once
// The true (ground-truth) state of the simulated vehicle. Frames: see frames.hpp.
#include <Eigen/Geometry>

#include "slv/sim/navigation/sim_clock.hpp"
#include "slv/sim/vehicle/frames.hpp"

namespace slv::sim {

struct VehicleState {
    SimTimeUs time_us = kDefaultSimEpochUs;
    Eigen::Vector3d position_world = Eigen::Vector3d::Zero(); // W (ENU-like, z up, seabed z = 0), m
    double heading_rad = 0.0;                                 // yaw about N's down axis, from north
    double roll_rad = 0.0;                                    // prescribed by the attitude hold
    double pitch_rad = 0.0;
    Eigen::Vector3d body_velocity = Eigen::Vector3d::Zero();     // (u, v, w) in B, m/s over ground
    Eigen::Vector3d body_angular_rate = Eigen::Vector3d::Zero(); // (p, q, r) in B, rad/s
    // d(u, v, w)/dt in B (not including the omega x v term), m/s^2; kept for the IMU model.
    Eigen::Vector3d body_velocity_derivative = Eigen::Vector3d::Zero();

    double yawRate() const { return body_angular_rate.z(); }
    double altitudeOverFlatSeabed() const { return position_world.z(); }
    Eigen::Matrix3d nedFromBody() const { return nedFromBodyRotation(roll_rad, pitch_rad, heading_rad); }
    Eigen::Matrix3d worldFromBody() const { return worldFromNedRotation() * nedFromBody(); }
    // The pose of the body frame in the world frame (for the sensor renderer).
    Eigen::Isometry3d worldFromBodyPose() const
    {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = worldFromBody();
        pose.translation() = position_world;
        return pose;
    }
    // Inertial acceleration of the body origin expressed in B: dv/dt + omega x v.
    Eigen::Vector3d bodyAcceleration() const { return body_velocity_derivative + body_angular_rate.cross(body_velocity); }
};

} // namespace slv::sim
