// Acceptance: re-render the reference frames' ground truth (sensor, scene and camera pose from
// their JSON) and compare it with theirs, point by point (same laser, column and surface).
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <catch2/catch.hpp>

#include "reference_frame.hpp"
#include "slv/sim/render/fan_tracer.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace {

using namespace slv::sim;

Eigen::Isometry3d pose_of(const slv::test::ReferenceFrame& frame) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = frame.T_world_cam[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    Eigen::Isometry3d pose;
    pose.matrix() = m;
    return pose;
}

struct Agreement {
    std::size_t reference_points = 0, ours = 0, matched = 0;
    double max_dv_px = 0.0, max_du_px = 0.0, max_dp_mm = 0.0;
};

Agreement compare_with_reference(const std::string& case_name) {
    const auto frame = slv::test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + case_name);
    const scene::Scene scene = scene::scene_from_json(frame.document.at("scene"));
    const render::LaserSetup setup{frame.geometry, scene, pose_of(frame)};
    const render::FanTraceSettings settings;
    // Ours, keyed by (laser, column, surface name).
    std::multimap<std::tuple<int, long, std::string>, render::GroundTruthPoint> ours;
    Agreement a;
    for (int laser = 0; laser < 2; ++laser) {
        const auto samples = render::sample_fan(setup, laser, settings);
        const auto pieces = render::assign_pieces(samples, settings);
        for (const auto& p : render::ground_truth(setup, laser, samples, pieces, settings)) {
            ours.emplace(std::make_tuple(p.laser, std::lround(p.u),
                                         scene.primitives[static_cast<std::size_t>(p.primitive)]->label.surface), p);
            ++a.ours;
        }
    }
    a.reference_points = frame.ground_truth.size();
    for (const auto& ref : frame.ground_truth) {
        const auto [lo, hi] = ours.equal_range(std::make_tuple(ref.laser, std::lround(ref.u), ref.surface));
        const render::GroundTruthPoint* best = nullptr;
        for (auto it = lo; it != hi; ++it)
            if (!best || std::abs(it->second.v - ref.v) < std::abs(best->v - ref.v)) best = &it->second;
        if (!best) continue;
        ++a.matched;
        const Eigen::Vector3d ref_cam(ref.p_cam_mm[0], ref.p_cam_mm[1], ref.p_cam_mm[2]);
        const Eigen::Vector3d ref_world(ref.p_world_mm[0], ref.p_world_mm[1], ref.p_world_mm[2]);
        a.max_du_px = std::max(a.max_du_px, std::abs(best->u - ref.u));
        a.max_dv_px = std::max(a.max_dv_px, std::abs(best->v - ref.v));
        a.max_dp_mm = std::max({a.max_dp_mm, (best->p_cam - ref_cam).norm(), (best->p_world - ref_world).norm()});
    }
    WARN(case_name << ": reference " << a.reference_points << " points, ours " << a.ours << ", matched " << a.matched
                   << "; max |du| " << a.max_du_px << " px, max |dv| " << a.max_dv_px << " px, max |dP| "
                   << a.max_dp_mm << " mm");
    return a;
}

}  // namespace

TEST_CASE("ground truth agrees with the reference frames", "[sim][render][reference]") {
    for (const char* name : {"a_flat_seabed_450", "pb_straight_pipe_parallel", "d_plate_700"}) {
        const Agreement a = compare_with_reference(name);
        CHECK(a.matched >= a.reference_points * 995 / 1000);
        CHECK(a.ours <= a.reference_points + a.reference_points / 200);
        CHECK(a.max_du_px < 0.05);
        CHECK(a.max_dv_px < 0.05);
        CHECK(a.max_dp_mm < 0.01);
    }
}
