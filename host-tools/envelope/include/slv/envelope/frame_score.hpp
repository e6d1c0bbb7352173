#pragma once
// One extracted image scored against its frame's truth: the status, the centres of both lasers
// (error, columns off, columns found, centres on the wrong sheet), and on an expected frame with
// features the four boundary points and what their error does to eq. 5's lateral position.
#include <array>
#include <optional>

#include <Eigen/Geometry>

#include "slv/envelope/truth.hpp"
#include "slv/stripe/result.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

namespace slv::envelope {

// Eq. 5's lateral position from four image points (p1l, p1r, p2l, p2r): each triangulated on its
// laser's sheet with the exact model, taken to the vehicle frame, their mean (features::pipe_pose,
// Q15.16) across the track (vehicle y, starboard). Empty if a point does not triangulate.
class LateralPosition {
public:
    LateralPosition(const optics::SensorGeometry& sensor, const Eigen::Isometry3d& T_vehicle_camera)
        : model_(sensor), T_vehicle_camera_(T_vehicle_camera) {}
    [[nodiscard]] std::optional<double> lateral_mm(const std::array<Eigen::Vector2d, 4>& image_points) const;

private:
    triangulation::ExactSheetModel model_;
    Eigen::Isometry3d T_vehicle_camera_;
};

struct BoundaryScore {
    // Extracted - true column of p1l, p1r, p2l, p2r (laser 1 left/right, laser 2 left/right).
    std::array<double, 4> error_columns{};
    // Eq. 5 lateral from the extracted points - from the true ends; empty if either failed.
    std::optional<double> lateral_effect_mm;
    // Inwards is positive: the found segment is shorter than the pipe's silhouette.
    [[nodiscard]] double inward_columns(std::size_t point) const {
        return point % 2 == 0 ? error_columns[point] : -error_columns[point];
    }
};

struct ImageScore {
    stripe::FrameStatus status = stripe::FrameStatus::NotConfigured;
    stripe::Attribution attribution = stripe::Attribution::NoPeaks;
    stripe::ReadingRefusal refusal = stripe::ReadingRefusal::None;  // why the extractor refused a reading, if it did
    std::array<evaluation::StripeScore, 2> lasers;  // centres against the truth, wrong_sheet filled
    std::optional<BoundaryScore> boundary;          // FeaturesFound on an expected frame
    [[nodiscard]] bool features_found() const { return status == stripe::FrameStatus::FeaturesFound; }
    [[nodiscard]] int wrong_sheet() const { return lasers[0].wrong_sheet + lasers[1].wrong_sheet; }
};

// lateral may be null (no eq. 5 effect computed).
[[nodiscard]] ImageScore score_image(const stripe::FrameResult& result, const FrameTruth& truth,
                                     const LateralPosition* lateral);

}  // namespace slv::envelope
