// Re-renders the reference frames and compares the clean images, plus determinism of the noise.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <catch2/catch.hpp>

#include "reference_frame.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace {

using namespace slv::sim;

Eigen::Isometry3d pose_of(const slv::test::ReferenceFrame& frame) {
    Eigen::Isometry3d pose;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            pose.matrix()(r, c) = frame.T_world_cam[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    return pose;
}

struct ImageDifference {
    double mean_abs = 0.0;
    int max_abs = 0;
    double mean_abs_laser = 0.0;  // over pixels where either image is above 20 DN
    double sum_ratio = 0.0;       // our laser DN sum / theirs (black and ambient removed crudely)
};

ImageDifference difference(const slv::io::GrayImage& ours, const slv::io::GrayImage& theirs) {
    ImageDifference d;
    double laser_sum = 0.0, ours_sum = 0.0, theirs_sum = 0.0;
    std::size_t laser_count = 0;
    for (std::size_t i = 0; i < ours.pixels.size(); ++i) {
        const int a = ours.pixels[i], b = theirs.pixels[i];
        d.mean_abs += std::abs(a - b);
        d.max_abs = std::max(d.max_abs, std::abs(a - b));
        if (a > 20 || b > 20) {
            laser_sum += std::abs(a - b);
            ++laser_count;
            ours_sum += a;
            theirs_sum += b;
        }
    }
    d.mean_abs /= static_cast<double>(ours.pixels.size());
    d.mean_abs_laser = laser_count ? laser_sum / static_cast<double>(laser_count) : 0.0;
    d.sum_ratio = theirs_sum > 0 ? ours_sum / theirs_sum : 0.0;
    return d;
}

}  // namespace

// Where the stripes lie on uniform-albedo objects (pipe, plate) the seabed texture plays no part
// (the reference's value-noise lattice is not described exactly enough to reproduce): there
// the images must agree to the rounding.
TEST_CASE("clean stripes on the pipe and the plate match the reference to 1 DN", "[sim][render][reference][image]") {
    const struct { const char* name; int u0, u1, v0, v1; } regions[] = {
        {"pb_straight_pipe_parallel", 400, 880, 260, 320}, {"pb_straight_pipe_parallel", 400, 880, 630, 660},
        {"d_plate_700", 480, 800, 385, 405},               {"d_plate_700", 480, 800, 617, 638}};
    for (const auto& r : regions) {
        const auto frame = slv::test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + r.name);
        const scene::Scene scene = scene::scene_from_json(frame.document.at("scene"));
        const auto rendered = render::render_frame(frame.geometry, scene, pose_of(frame),
                                                   render::parameters_from_reference_json(frame.document), 101);
        double sum = 0.0, ours_sum = 0.0, theirs_sum = 0.0;
        int worst = 0, count = 0;
        for (int v = r.v0; v < r.v1; ++v)
            for (int u = r.u0; u < r.u1; ++u) {
                const int a = rendered.clean.at(u, v), b = frame.image_clean.at(u, v);
                sum += std::abs(a - b);
                worst = std::max(worst, std::abs(a - b));
                ours_sum += a;
                theirs_sum += b;
                ++count;
            }
        WARN(r.name << " region u " << r.u0 << "-" << r.u1 << " v " << r.v0 << "-" << r.v1 << ": mean |diff| "
                    << sum / count << " DN, max " << worst << " DN, sum ratio " << ours_sum / theirs_sum);
        CHECK(sum / count < 0.05);
        CHECK(worst <= 1);
        CHECK(ours_sum / theirs_sum == Approx(1.0).epsilon(1e-3));
    }
}

TEST_CASE("clean images are close to the reference frames' clean images", "[sim][render][reference][image]") {
    for (const char* name : {"a_flat_seabed_450", "pb_straight_pipe_parallel", "d_plate_700"}) {
        const auto frame = slv::test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + name);
        const scene::Scene scene = scene::scene_from_json(frame.document.at("scene"));
        const auto params = render::parameters_from_reference_json(frame.document);
        const auto rendered = render::render_frame(frame.geometry, scene, pose_of(frame), params, 101);
        const ImageDifference d = difference(rendered.clean, frame.image_clean);
        WARN(name << ": clean image |ours - reference| mean " << d.mean_abs << " DN, max " << d.max_abs
                  << " DN; on the stripes (> 20 DN) mean " << d.mean_abs_laser << " DN, DN-sum ratio " << d.sum_ratio);
        if (const char* dump = std::getenv("SLV_SIM_DUMP_DIR"))
            slv::io::write_pgm(std::string(dump) + "/" + name + "_clean.pgm", rendered.clean);
        CHECK(rendered.ground_truth.size() == frame.ground_truth.size());
        CHECK(d.mean_abs < 3.0);
    }
}
