// The accuracy measures on the independent reference frames agree with the same measures on this
// simulator's rendering of the same sensor and scene: extraction, exact-model triangulation, then
// point errors against the truth, the plate's plane fit, the pipe's diameter from a cylinder fit.
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "cloud_metrics.hpp"
#include "reference_frame.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/triangulation/sensor_triangulator.hpp"

namespace {

using namespace slv;

struct TruePoint {
    Eigen::Vector3d p_cam;
    std::string object_type;
};
using TruthByColumn = std::map<std::pair<int, int>, TruePoint>;  // (laser 0/1, column)

struct Measures {
    double point_rms_mm = 0.0;   // extracted + triangulated vs the true point of the same column
    std::size_t points = 0;
    double plane_rmse_mm = -1.0;  // plate
    double diameter_error_mm = 0.0;  // pipe
    bool has_diameter = false;
};

Measures measure(const io::GrayImage& image, const TruthByColumn& truth, const test::ReferenceFrame& frame,
                 const triangulation::SensorTriangulator& triangulator) {
    // From the frame's calibration alone: the extraction is never told where the seabed is.
    extraction::SensorExtractor extractor(frame.geometry);
    const auto& result = extractor.extract(image::ImageView{image.pixels.data(), static_cast<std::uint16_t>(image.width),
                                                             static_cast<std::uint16_t>(image.height),
                                                             static_cast<std::uint16_t>(image.width)});
    Measures m;
    double sum = 0.0;
    std::vector<Eigen::Vector3d> plate, pipe;
    for (int laser = 0; laser < 2; ++laser) {
        std::vector<triangulation::ProfilePoint> points;
        triangulator.triangulate_profile(laser, result.stripes[static_cast<std::size_t>(laser)], points);
        for (const auto& p : points) {
            const auto t = truth.find({laser, p.column});
            if (t == truth.end()) continue;
            const double e = (p.point_cam - t->second.p_cam).norm();
            if (e > 5.0) continue;  // a centre on another surface than the truth's (an edge)
            sum += e * e;
            ++m.points;
            if (t->second.object_type == "plate") plate.push_back(p.point_cam);
            if (t->second.object_type == "pipe") pipe.push_back(p.point_cam);
        }
    }
    m.point_rms_mm = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, m.points)));
    if (const auto fit = evaluation::fit_plane(plate, 1.0)) m.plane_rmse_mm = fit->rmse_mm;
    if (!frame.pipe_relative.empty() && pipe.size() > 100) {
        const auto& rel = frame.pipe_relative.front();
        evaluation::CylinderFit start;
        start.axis_point = Eigen::Vector3d(rel.axis_point_cam_mm[0], rel.axis_point_cam_mm[1], rel.axis_point_cam_mm[2]);
        start.axis_direction = Eigen::Vector3d(rel.axis_tangent_cam[0], rel.axis_tangent_cam[1], rel.axis_tangent_cam[2]);
        start.radius_mm = 37.5;
        if (const auto fit = evaluation::refine_cylinder(pipe, start, 3.0)) {
            m.diameter_error_mm = 2.0 * fit->radius_mm - 75.0;
            m.has_diameter = true;
        }
    }
    return m;
}

Eigen::Isometry3d pose_of(const test::ReferenceFrame& frame) {
    Eigen::Isometry3d pose;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = frame.T_world_cam[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    return pose;
}

}  // namespace

TEST_CASE("reference frames and this simulator give the same accuracy figures", "[sim][reference][accuracy]") {
    for (const char* name : {"d_plate_700", "pb_straight_pipe_parallel", "a_flat_seabed_450"}) {
        const auto frame = test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + name);
        calibration::SensorCalibration calibration = calibration::default_calibration();
        calibration.geometry = frame.geometry;
        const triangulation::SensorTriangulator triangulator(calibration, triangulation::SheetModelKind::Table);

        TruthByColumn reference_truth;
        for (const auto& g : frame.ground_truth) {
            reference_truth[{g.laser - 1, static_cast<int>(std::lround(g.u))}] = {
                Eigen::Vector3d(g.p_cam_mm[0], g.p_cam_mm[1], g.p_cam_mm[2]), g.object_type};
        }
        const Measures theirs = measure(frame.image, reference_truth, frame, triangulator);

        const sim::scene::Scene scene = sim::scene::scene_from_json(frame.document.at("scene"));
        const auto rendered = sim::render::render_frame(frame.geometry, scene, pose_of(frame),
                                                        sim::render::parameters_from_reference_json(frame.document), 1);
        TruthByColumn our_truth;
        for (const auto& g : rendered.ground_truth) {
            our_truth[{g.laser - 1, static_cast<int>(std::lround(g.u))}] = {
                g.p_cam, scene.primitives[static_cast<std::size_t>(g.primitive)]->label.object_type};
        }
        io::GrayImage ours;
        ours.width = rendered.image.width;
        ours.height = rendered.image.height;
        ours.pixels = rendered.image.pixels;
        const Measures mine = measure(ours, our_truth, frame, triangulator);

        CAPTURE(name, theirs.points, mine.points, theirs.point_rms_mm, mine.point_rms_mm, theirs.plane_rmse_mm, mine.plane_rmse_mm,
                theirs.diameter_error_mm, mine.diameter_error_mm);
        CHECK(theirs.points > 2000);
        CHECK(mine.points > 2000);
        // Same physics, independent noise: the figures agree to within their own scatter.
        CHECK(theirs.point_rms_mm < 0.5);
        CHECK(mine.point_rms_mm < 0.5);
        CHECK(std::abs(theirs.point_rms_mm - mine.point_rms_mm) < 0.5 * std::max(theirs.point_rms_mm, mine.point_rms_mm));
        if (std::string(name) == "d_plate_700") {
            REQUIRE(theirs.plane_rmse_mm > 0.0);
            REQUIRE(mine.plane_rmse_mm > 0.0);
            CHECK(theirs.plane_rmse_mm < 0.5);
            CHECK(std::abs(theirs.plane_rmse_mm - mine.plane_rmse_mm) < 0.5 * std::max(theirs.plane_rmse_mm, mine.plane_rmse_mm));
        }
        if (std::string(name) == "pb_straight_pipe_parallel") {
            REQUIRE(theirs.has_diameter);
            REQUIRE(mine.has_diameter);
            CHECK(std::abs(theirs.diameter_error_mm) < 1.0);
            CHECK(std::abs(mine.diameter_error_mm) < 1.0);
            CHECK(std::abs(theirs.diameter_error_mm - mine.diameter_error_mm) < 0.5);
        }
    }
}
