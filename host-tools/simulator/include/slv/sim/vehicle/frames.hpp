#pragma once
// Reference frames of the vehicle simulation.
//
// World frame W (the scene's frame): right-handed, x east, y north, z up (ENU-like), metres, the
// flat seabed at z = 0, so a vehicle's world z is its altitude over a flat seabed.
// Navigation frame N (ArduSub's local NED): x north, y east, z down, same origin as W.
//   p_N = (p_W.y, p_W.x, -p_W.z)   and back   p_W = (p_N.y, p_N.x, -p_N.z).
// Body frame B (ArduSub / Fossen FRD): x forward, y right (starboard), z down, origin at the
// vehicle's reference point (the DVL and IMU are modelled as sitting there).
// Attitude: ArduSub's Z-Y-X Euler angles of B relative to N: heading (yaw) psi measured clockwise
// from north seen from above, then pitch theta, then roll phi.  R_NB = Rz(psi) Ry(theta) Rx(phi).
#include <cmath>

#include <Eigen/Geometry>

namespace slv::sim {

inline Eigen::Vector3d nedFromWorld(const Eigen::Vector3d& world) { return {world.y(), world.x(), -world.z()}; }
inline Eigen::Vector3d worldFromNed(const Eigen::Vector3d& ned) { return {ned.y(), ned.x(), -ned.z()}; }

// The constant rotation taking N coordinates to W coordinates (a reflection-free axis swap).
inline Eigen::Matrix3d worldFromNedRotation()
{
    Eigen::Matrix3d r;
    r << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    return r;
}

inline Eigen::Matrix3d nedFromBodyRotation(double roll_rad, double pitch_rad, double heading_rad)
{
    return (Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

inline double wrapAngle(double angle_rad)
{
    constexpr double kPi = 3.14159265358979323846;
    return std::remainder(angle_rad, 2.0 * kPi);
}

} // namespace slv::sim
