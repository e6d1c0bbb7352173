#pragma once
// The sensor's geometry as the optics need it: pinhole camera with OpenCV distortion, a flat port,
// and two line lasers. Millimetres; camera frame x right (u), y down (v), z along the optical axis.
#include <array>

#include <Eigen/Core>

namespace slv::optics {

struct CameraIntrinsics {
    double fx = 2500.0;
    double fy = 2500.0;
    double u0 = 639.5;  // integer (u, v) is a pixel centre
    double v0 = 511.5;
    // OpenCV (k1, k2, p1, p2, k3) on normalised air-side coordinates.
    double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
    int width = 1280;
    int height = 1024;
};

struct FlatPort {
    Eigen::Vector3d normal{0.0, 0.0, 1.0};  // unit, from the camera into the water
    double d0_mm = 10.0;                    // optical centre to the inner glass surface along normal
    double glass_thickness_mm = 3.0;
    double n_air = 1.0;
    double n_glass = 1.49;
    double n_water = 1.337;
};

struct LineLaser {
    Eigen::Vector3d origin_mm{0.0, 0.0, 0.0};  // in air, camera frame
    Eigen::Vector3d central_dir{0.0, 0.0, 1.0};
    Eigen::Vector3d fan_dir{1.0, 0.0, 0.0};    // rays d(a) = cos(a) c + sin(a) f, |a| <= fan half-angle
    double fan_half_angle_deg = 30.0;
};

struct SensorGeometry {
    CameraIntrinsics camera;
    FlatPort port;
    std::array<LineLaser, 2> lasers;  // [0] laser 1, [1] laser 2
};

}  // namespace slv::optics
