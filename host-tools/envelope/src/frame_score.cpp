#include "slv/envelope/frame_score.hpp"

#include <cmath>

#include "slv/features/pipe_pose.hpp"

namespace slv::envelope {
namespace {

std::int32_t to_q16(double mm) { return static_cast<std::int32_t>(std::lround(mm * 65536.0)); }

Eigen::Vector2d image_point(const features::ImagePointQ8& p) { return {p.u_q8 / 256.0, p.v_q8 / 256.0}; }

}  // namespace

std::optional<double> LateralPosition::lateral_mm(const std::array<Eigen::Vector2d, 4>& image_points) const {
    std::array<features::Point3Q16, 4> q{};
    for (std::size_t i = 0; i < 4; ++i) {
        const int laser = i < 2 ? 0 : 1;
        const auto hit = model_.triangulate(laser, image_points[i].x(), image_points[i].y());
        if (!hit) return std::nullopt;
        const Eigen::Vector3d v = T_vehicle_camera_ * hit->point;
        if (std::abs(v.x()) >= 8191.0 || std::abs(v.y()) >= 8191.0 || std::abs(v.z()) >= 8191.0) return std::nullopt;
        q[i] = {to_q16(v.x()), to_q16(v.y()), to_q16(v.z())};
    }
    const features::PipePoseResult pose = features::compute_pipe_pose({q[0], q[1], q[2], q[3]});
    if (pose.status == features::PipePoseStatus::CoordinateOutOfRange) return std::nullopt;
    return pose.pose.y_mm_q16 / 65536.0;
}

ImageScore score_image(const stripe::FrameResult& result, const FrameTruth& truth, const LateralPosition* lateral) {
    ImageScore score;
    score.status = result.status;
    score.attribution = result.attribution;
    score.refusal = result.refusal;
    for (std::size_t l = 0; l < 2; ++l) {
        score.lasers[l] = evaluation::score_stripe(result.stripes[l], truth.rows[l], truth.rows[1 - l]);
    }
    if (!score.features_found() || truth.summary.truth_class != TruthClass::Expected) return score;
    const auto& b = result.boundary;
    const std::array<Eigen::Vector2d, 4> found = {image_point(b.p1l), image_point(b.p1r), image_point(b.p2l), image_point(b.p2r)};
    const auto end = [&](std::size_t laser, bool last) {
        const LaserTruth& t = truth.summary.lasers[laser];
        return last ? Eigen::Vector2d(static_cast<double>(t.last_column), t.last_row)
                    : Eigen::Vector2d(static_cast<double>(t.first_column), t.first_row);
    };
    const std::array<Eigen::Vector2d, 4> ends = {end(0, false), end(0, true), end(1, false), end(1, true)};
    BoundaryScore boundary;
    for (std::size_t i = 0; i < 4; ++i) boundary.error_columns[i] = found[i].x() - ends[i].x();
    if (lateral) {
        const auto from_found = lateral->lateral_mm(found);
        const auto from_truth = lateral->lateral_mm(ends);
        if (from_found && from_truth) boundary.lateral_effect_mm = *from_found - *from_truth;
    }
    score.boundary = boundary;
    return score;
}

}  // namespace slv::envelope
