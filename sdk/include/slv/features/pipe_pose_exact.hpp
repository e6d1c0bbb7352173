#pragma once
// Eq. 5 (the pipe pose from the four boundary points) in double precision on the host: the
// reference the device's fixed-point eq. 5 (shared/features/pipe_pose.hpp on the compact sheet
// tables) is measured against. The boundary pixels go through the exact refraction-aware sheet
// model (triangulation/exact_sheet_model.hpp), not through a table.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "slv/features/feature_check.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

namespace slv::features {

struct ExactPipePose {
    double x_mm = 0.0;  // mean of the four points, camera frame
    double y_mm = 0.0;
    double z_mm = 0.0;
    double heading_rad = 0.0;  // atan2 of stripe 1's midpoint minus stripe 2's, in x-y (as compute_pipe_pose)
};

enum class ExactPoseStatus : std::uint8_t {
    Ok,
    NoPoint,            // a boundary pixel's camera ray does not meet its laser's sheet: nothing computed
    DegenerateHeading,  // both midpoints coincide in x-y: the means are valid, heading_rad is 0
};
[[nodiscard]] const char* describe(ExactPoseStatus status);

struct ExactPoseResult {
    ExactPoseStatus status = ExactPoseStatus::NoPoint;
    ExactPipePose pose;
    int failed_point = -1;                  // NoPoint: which of p1l, p1r, p2l, p2r (0..3)
    std::array<Eigen::Vector3d, 4> points;  // the triangulated points p1l, p1r, p2l, p2r (mm)
};

// Eq. 5 of four camera-frame points (p1l, p1r on laser 1's stripe, p2l, p2r on laser 2's).
[[nodiscard]] ExactPoseResult exact_pipe_pose(const std::array<Eigen::Vector3d, 4>& points);

// Eq. 5 of the boundary pixels as the extraction reports them (Q23.8 px, the device's own
// inputs): p1l and p1r on laser 1's sheet, p2l and p2r on laser 2's.
[[nodiscard]] ExactPoseResult exact_pipe_pose(const triangulation::ExactSheetModel& model, const BoundaryPoints& pixels);

}  // namespace slv::features
