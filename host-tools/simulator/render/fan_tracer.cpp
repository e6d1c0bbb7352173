#include "slv/sim/render/fan_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slv/sim/optics/camera_projection.hpp"
#include "slv/sim/optics/refraction.hpp"

namespace slv::sim::render {
namespace {

bool inside_image(const slv::optics::CameraIntrinsics& camera, const Eigen::Vector2d& uv, double margin) {
    // Pixel (i, j) covers [i - 0.5, i + 0.5]: the image spans [-0.5, width - 0.5].
    const double lo = -0.5 - margin;
    return uv.x() >= lo && uv.x() <= camera.width - 0.5 + margin && uv.y() >= lo && uv.y() <= camera.height - 0.5 + margin;
}

class FanRefiner {
public:
    FanRefiner(const LaserSetup& setup, int laser, const FanTraceSettings& settings, std::vector<FanSample>& out)
        : setup_(setup), laser_(laser), settings_(settings), out_(out) {}

    // Appends the samples strictly between a and b (not a, not b).
    void refine(const FanSample& a, const FanSample& b, int depth) {
        bool split = false;
        if (a.piece_class() != b.piece_class() || a.draw_class() != b.draw_class())
            split = b.fan_angle - a.fan_angle > settings_.boundary_tol_rad && depth < 80;
        else if (a.drawn)
            split = (a.uv - b.uv).norm() > settings_.fan_step_px && depth < 40;
        if (!split) return;
        const FanSample mid = trace_fan_ray(setup_, laser_, 0.5 * (a.fan_angle + b.fan_angle), 0.0,
                                            settings_.visibility_eps_mm, settings_.image_margin_px);
        refine(a, mid, depth + 1);
        out_.push_back(mid);
        refine(mid, b, depth + 1);
    }

private:
    const LaserSetup& setup_;
    int laser_;
    const FanTraceSettings& settings_;
    std::vector<FanSample>& out_;
};

// Fan angle in [a0, a1] where the sample's u equals `column` (Illinois regula falsi, bisection guard).
std::optional<FanSample> solve_column(const LaserSetup& setup, int laser, const FanSample& s0, const FanSample& s1,
                                      double column, const FanTraceSettings& settings) {
    double a0 = s0.fan_angle, a1 = s1.fan_angle;
    double g0 = s0.uv.x() - column, g1 = s1.uv.x() - column;
    if (g0 == 0.0) return s0;
    if (g1 == 0.0) return s1;
    int side = 0;
    for (int i = 0; i < 200; ++i) {
        double a = (a0 * g1 - a1 * g0) / (g1 - g0);
        if (!(a > a0 && a < a1) || i % 8 == 7) a = 0.5 * (a0 + a1);  // periodic bisection bounds the worst case
        const FanSample s = trace_fan_ray(setup, laser, a, 0.0, settings.visibility_eps_mm);
        if (!s.visible) return std::nullopt;
        const double g = s.uv.x() - column;
        if (std::abs(g) <= settings.gt_tol_px || a1 - a0 <= 4.0 * std::numeric_limits<double>::epsilon()) return s;
        if ((g > 0.0) == (g0 > 0.0)) {
            a0 = a; g0 = g;
            if (side == -1) g1 *= 0.5;
            side = -1;
        } else {
            a1 = a; g1 = g;
            if (side == 1) g0 *= 0.5;
            side = 1;
        }
    }
    return std::nullopt;
}

}  // namespace

FanSample trace_fan_ray(const LaserSetup& setup, int laser_index, double fan_angle, double sheet_offset_mm,
                        double visibility_eps_mm, double image_margin_px, bool check_visibility) {
    const auto& laser = setup.sensor.lasers[static_cast<std::size_t>(laser_index)];
    const Eigen::Vector3d c = laser.central_dir.normalized();
    const Eigen::Vector3d f = laser.fan_dir.normalized();
    const Eigen::Vector3d thickness_dir = c.cross(f).normalized();
    FanSample sample;
    sample.fan_angle = fan_angle;
    const optics::Ray air{laser.origin_mm + sheet_offset_mm * thickness_dir,
                          (std::cos(fan_angle) * c + std::sin(fan_angle) * f).normalized()};
    const auto passage = optics::trace_through_port(setup.sensor.port, air);
    if (!passage) return sample;
    sample.laser_air_glass_cos = air.direction.dot(setup.sensor.port.normal);
    const optics::Ray water{setup.T_world_cam * passage->outer_point, setup.T_world_cam.linear() * passage->water_direction};
    const auto hit = setup.scene.first_hit(water, visibility_eps_mm, std::numeric_limits<double>::infinity());
    if (!hit) return sample;
    sample.hit = true;
    sample.primitive = hit->primitive;
    sample.p_world = hit->point;
    sample.normal_world = hit->normal;
    sample.laser_dir_world = water.direction;
    sample.laser_water_path_mm = hit->t;
    sample.p_cam = setup.T_world_cam.inverse() * hit->point;

    const auto seen = optics::project_water_point(setup.sensor, sample.p_cam);
    if (!seen) return sample;
    sample.uv = seen->uv;
    sample.camera_air_dir = seen->air_direction;
    sample.camera_air_glass_cos = seen->air_direction.dot(setup.sensor.port.normal);
    sample.camera_water_path_mm = seen->water_path_mm;
    if (!check_visibility || !inside_image(setup.sensor.camera, seen->uv, image_margin_px)) return sample;
    const Eigen::Vector3d to_port = setup.T_world_cam * seen->outer_point - hit->point;
    if (hit->normal.dot(to_port) <= 0.0) return sample;  // facing away from the camera
    const double length = to_port.norm();
    const optics::Ray back{hit->point, to_port / length};
    sample.drawn = !setup.scene.blocked(back, visibility_eps_mm, length - visibility_eps_mm);
    sample.visible = sample.drawn && inside_image(setup.sensor.camera, seen->uv, 0.0);
    return sample;
}

std::vector<FanSample> sample_fan(const LaserSetup& setup, int laser_index, const FanTraceSettings& settings) {
    const auto& laser = setup.sensor.lasers[static_cast<std::size_t>(laser_index)];
    const double half = laser.fan_half_angle_deg * M_PI / 180.0;
    const int n = std::max(2, settings.coarse_rays);
    std::vector<FanSample> samples;
    samples.reserve(static_cast<std::size_t>(4 * n));
    FanRefiner refiner(setup, laser_index, settings, samples);
    FanSample previous = trace_fan_ray(setup, laser_index, -half, 0.0, settings.visibility_eps_mm, settings.image_margin_px);
    samples.push_back(previous);
    for (int i = 1; i < n; ++i) {
        const double a = -half + 2.0 * half * i / (n - 1);
        FanSample next = trace_fan_ray(setup, laser_index, a, 0.0, settings.visibility_eps_mm, settings.image_margin_px);
        refiner.refine(previous, next, 0);
        samples.push_back(next);
        previous = std::move(next);
    }
    return samples;
}

std::vector<int> assign_pieces(const std::vector<FanSample>& samples, const FanTraceSettings& settings,
                               bool for_drawing) {
    std::vector<int> pieces(samples.size(), -1);
    int count = -1;
    const auto member = [for_drawing](const FanSample& s) { return for_drawing ? s.drawn : s.visible; };
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (!member(samples[i])) continue;
        const bool continues = i > 0 && member(samples[i - 1]) &&
                               samples[i - 1].primitive == samples[i].primitive &&
                               (samples[i - 1].uv - samples[i].uv).norm() <= settings.gt_max_gap_px;
        if (!continues) ++count;
        pieces[i] = count;
    }
    return pieces;
}

std::vector<GroundTruthPoint> ground_truth(const LaserSetup& setup, int laser_index,
                                           const std::vector<FanSample>& samples, const std::vector<int>& pieces,
                                           const FanTraceSettings& settings) {
    std::vector<GroundTruthPoint> points;
    const auto emit = [&](const FanSample& s, int piece) {
        GroundTruthPoint p;
        p.laser = laser_index + 1;
        p.piece = piece;
        p.u = s.uv.x();
        p.v = s.uv.y();
        p.primitive = s.primitive;
        p.fan_angle = s.fan_angle;
        p.p_cam = s.p_cam;
        p.p_world = s.p_world;
        p.normal_world = s.normal_world;
        p.incidence_deg = std::acos(std::clamp(-s.laser_dir_world.dot(s.normal_world), -1.0, 1.0)) * 180.0 / M_PI;
        p.laser_water_path_mm = s.laser_water_path_mm;
        points.push_back(p);
    };
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (pieces[i] < 0) continue;
        const FanSample& s0 = samples[i];
        if ((i == 0 || pieces[i - 1] != pieces[i]) && s0.uv.x() == std::floor(s0.uv.x())) emit(s0, pieces[i]);
        if (i + 1 >= samples.size() || pieces[i + 1] != pieces[i]) continue;
        const FanSample& s1 = samples[i + 1];
        const double u0 = s0.uv.x(), u1 = s1.uv.x();
        // Columns k with u0 < k <= u1 (or u1 <= k < u0): each crossing once.
        if (u1 > u0) {
            for (double k = std::floor(u0) + 1.0; k <= u1; k += 1.0)
                if (auto root = solve_column(setup, laser_index, s0, s1, k, settings)) emit(*root, pieces[i]);
        } else if (u1 < u0) {
            for (double k = std::ceil(u0) - 1.0; k >= u1; k -= 1.0)
                if (auto root = solve_column(setup, laser_index, s0, s1, k, settings)) emit(*root, pieces[i]);
        }
    }
    return points;
}

}  // namespace slv::sim::render
