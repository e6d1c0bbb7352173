#include "slv/features/pipe_pose_exact.hpp"

#include <cmath>

namespace slv::features {

const char* describe(ExactPoseStatus status) {
    switch (status) {
        case ExactPoseStatus::Ok: return "ok";
        case ExactPoseStatus::NoPoint: return "a boundary pixel's ray does not meet its laser's sheet";
        case ExactPoseStatus::DegenerateHeading: return "the two stripes' midpoints coincide in x-y; heading undefined";
    }
    return "unknown exact pipe pose status";
}

ExactPoseResult exact_pipe_pose(const std::array<Eigen::Vector3d, 4>& points) {
    ExactPoseResult out;
    out.points = points;
    const Eigen::Vector3d mean = (points[0] + points[1] + points[2] + points[3]) / 4.0;
    out.pose.x_mm = mean.x();
    out.pose.y_mm = mean.y();
    out.pose.z_mm = mean.z();
    // Twice the midpoint difference, as the device forms it (the factor does not change atan2).
    const double dy = points[0].y() + points[1].y() - points[2].y() - points[3].y();
    const double dx = points[0].x() + points[1].x() - points[2].x() - points[3].x();
    if (dx == 0.0 && dy == 0.0) {
        out.status = ExactPoseStatus::DegenerateHeading;
        return out;
    }
    out.pose.heading_rad = std::atan2(dy, dx);
    out.status = ExactPoseStatus::Ok;
    return out;
}

ExactPoseResult exact_pipe_pose(const triangulation::ExactSheetModel& model, const BoundaryPoints& pixels) {
    const ImagePointQ8 image[4] = {pixels.p1l, pixels.p1r, pixels.p2l, pixels.p2r};
    std::array<Eigen::Vector3d, 4> points;
    for (int k = 0; k < 4; ++k) {
        const auto p = model.triangulate(k / 2, image[k].u_q8 / 256.0, image[k].v_q8 / 256.0);
        if (!p) {
            ExactPoseResult out;
            out.failed_point = k;
            return out;
        }
        points[static_cast<std::size_t>(k)] = p->point;
    }
    return exact_pipe_pose(points);
}

}  // namespace slv::features
