#include "scene_measures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "cloud_metrics.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace slv::evaluation {
namespace {

using nlohmann::json;

Eigen::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

double height_above(const PlaneFit& plane, const Eigen::Vector3d& p) { return plane.normal.dot(p) + plane.offset; }

// The seabed's plane from the cloud's points in a ring around an object (removes any bias of the
// poses from the heights).
std::optional<PlaneFit> local_seabed(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector2d& centre, double inner, double outer) {
    std::vector<Eigen::Vector3d> ring;
    for (const auto& p : points) {
        const double d = (p.head<2>() - centre).norm();
        if (d > inner && d < outer) ring.push_back(p);
    }
    return fit_plane(ring, 1.0);
}

json measure_plate(const json& o, const std::vector<Eigen::Vector3d>& points, const std::vector<std::uint64_t>& lines) {
    const Eigen::Vector3d size = vec3(o.at("size_mm"));
    const Eigen::Vector3d bottom = vec3(o.at("centre_bottom_mm"));
    const double yaw = o.value("yaw_deg", 0.0) * M_PI / 180.0;
    const Eigen::Vector2d centre = bottom.head<2>();
    const Eigen::Rotation2Dd to_plate(-yaw);
    json out = {{"object", o.value("name", "plate")}, {"type", "plate"}, {"true_size_mm", {size.x(), size.y()}}};
    const auto seabed = local_seabed(points, centre, 0.75 * size.head<2>().norm() + 10.0, 0.75 * size.head<2>().norm() + 60.0);
    if (!seabed) return out.update({{"error", "no seabed points around the plate"}}), out;
    std::vector<Eigen::Vector3d> interior, on_plate, near;
    std::vector<std::uint64_t> near_lines;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3d& p = points[i];
        const Eigen::Vector2d local = to_plate * (p.head<2>() - centre);
        if (std::abs(local.x()) < 0.5 * size.x() + 10.0 && std::abs(local.y()) < 0.5 * size.y() + 10.0) {
            near.push_back(p);
            near_lines.push_back(lines[i]);
        }
        if (std::abs(local.x()) < 0.5 * size.x() + 10.0 && std::abs(local.y()) < 0.5 * size.y() + 10.0 &&
            height_above(*seabed, p) > 1.5) {
            on_plate.push_back(p);
            // The plane fit leaves the outermost 3 mm out: the stripe's jump at the edge.
            if (std::abs(local.x()) < 0.5 * size.x() - 3.0 && std::abs(local.y()) < 0.5 * size.y() - 3.0) interior.push_back(p);
        }
    }
    const auto plane = fit_plane(interior, 1.0);
    if (!plane) return out.update({{"error", "too few points on the plate"}}), out;
    // Edge lengths: the plate's points in its own plane, the smallest rectangle around them.
    const Eigen::Vector3d n = plane->normal;
    const Eigen::Vector3d e1 = (Eigen::Vector3d::UnitX() - n.x() * n).normalized(), e2 = n.cross(e1);
    // The top face only: within 1 mm of its plane (not the side walls, not a stripe centre that
    // mixes the top with the seabed at an edge).
    std::vector<Eigen::Vector3d> top;
    for (const auto& p : on_plate)
        if (std::abs(plane->normal.dot(p) + plane->offset) < 1.0) top.push_back(p);
    top = remove_isolated(top, 2.0, 8);
    if (top.empty()) return out.update({{"error", "no points on the plate's top face: edge lengths not computed"}}), out;
    std::vector<Eigen::Vector2d> in_plane;
    for (const auto& p : top) in_plane.emplace_back(p.dot(e1), p.dot(e2));
    const Rectangle r = min_area_rectangle(in_plane);
    // Across the scan the stripes sample every column (0.2 mm); along it, only every scan line
    // (the vehicle's advance per frame). There the edges lie between the last line on the plate
    // and the first off it: take the midpoints, not the outermost lines (which fall short by a
    // line spacing on average).
    const double a = r.angle_deg * M_PI / 180.0;
    Eigen::Vector2d axis[2] = {{std::cos(a), std::sin(a)}, {-std::sin(a), std::cos(a)}};
    std::vector<Eigen::Vector2d> top_plane;
    for (const auto& p : top) top_plane.emplace_back(p.dot(e1), p.dot(e2));
    double sides[2] = {0.0, 0.0};
    std::string along_track = "none";
    for (int k = 0; k < 2; ++k) {
        double lo = 1e300, hi = -1e300;
        for (const auto& q : top_plane) { lo = std::min(lo, q.dot(axis[k])); hi = std::max(hi, q.dot(axis[k])); }
        sides[k] = hi - lo;
    }
    {
        // Per scan line: its mean position along each axis, its spread, whether it touches the top.
        struct Line {
            double sum[2] = {0, 0}, min[2] = {1e300, 1e300}, max[2] = {-1e300, -1e300};
            int n = 0, on_top = 0;
            std::vector<double> top_across[2];  // the top points' positions along each axis
        };
        std::map<std::uint64_t, Line> by_line;
        for (std::size_t i = 0; i < near.size(); ++i) {
            const Eigen::Vector2d q(near[i].dot(e1), near[i].dot(e2));
            Line& l = by_line[near_lines[i]];
            for (int k = 0; k < 2; ++k) {
                const double c = q.dot(axis[k]);
                l.sum[k] += c; l.min[k] = std::min(l.min[k], c); l.max[k] = std::max(l.max[k], c);
            }
            ++l.n;
            if (std::abs(plane->normal.dot(near[i]) + plane->offset) < 1.0) {
                ++l.on_top;
                for (int k = 0; k < 2; ++k) l.top_across[k].push_back(q.dot(axis[k]));
            }
        }
        // The along-track axis: the one across which the lines are narrow (a line is a stripe
        // across the plate; it is not quite perpendicular to the plate's side if the vehicle yaws).
        double median_spread[2] = {1e300, 1e300};
        for (int k = 0; k < 2; ++k) {
            std::vector<double> spreads;
            for (const auto& [id, l] : by_line) if (l.n > 20) spreads.push_back(l.max[k] - l.min[k]);
            if (spreads.empty()) continue;
            std::nth_element(spreads.begin(), spreads.begin() + static_cast<long>(spreads.size() / 2), spreads.end());
            median_spread[k] = spreads[spreads.size() / 2];
        }
        for (int k = 0; k < 2; ++k) {
            if (!(median_spread[k] < 0.2 * median_spread[1 - k])) continue;
            std::vector<std::pair<double, bool>> positions;
            // On the plate: a line with 20 or more points on its top (not a stray centre or two).
            for (const auto& [id, l] : by_line) if (l.n > 20) positions.emplace_back(l.sum[k] / l.n, l.on_top >= 20);
            std::sort(positions.begin(), positions.end());
            std::size_t first = positions.size(), last = 0;
            for (std::size_t i = 0; i < positions.size(); ++i) if (positions[i].second) { first = std::min(first, i); last = i; }
            if (first == positions.size() || first == 0 || last + 1 >= positions.size()) continue;
            sides[k] = 0.5 * (positions[last].first + positions[last + 1].first) - 0.5 * (positions[first - 1].first + positions[first].first);
            along_track = k == 0 ? "first" : "second";
            // Across the scan: each line's plate segment (its longest run of top points with gaps
            // under 1 mm: stray centres beside the plate do not extend it), the median length.
            std::vector<double> widths;
            for (auto& [id, l] : by_line) {
                if (l.on_top < 20) continue;
                auto& c = l.top_across[1 - k];
                std::sort(c.begin(), c.end());
                double best = 0.0, run_start = c.front();
                for (std::size_t i = 1; i <= c.size(); ++i) {
                    if (i == c.size() || c[i] - c[i - 1] > 1.0) {
                        best = std::max(best, c[i - 1] - run_start);
                        if (i < c.size()) run_start = c[i];
                    }
                }
                widths.push_back(best);
            }
            if (!widths.empty()) {
                std::nth_element(widths.begin(), widths.begin() + static_cast<long>(widths.size() / 2), widths.end());
                sides[1 - k] = widths[widths.size() / 2];
            }
        }
    }
    const double measured_long = std::max(sides[0], sides[1]), measured_short = std::min(sides[0], sides[1]);
    const double true_long = std::max(size.x(), size.y()), true_short = std::min(size.x(), size.y());
    out.update({{"points", interior.size()},
                {"plane_rmse_mm", plane->rmse_mm},
                {"measured_sides_mm", {measured_long, measured_short}},
                {"outermost_points_sides_mm", {r.long_side_mm, r.short_side_mm}},
                {"edge_length_errors_mm", {measured_long - true_long, measured_short - true_short}},
                {"edge_length_error_mm", std::max(std::abs(measured_long - true_long), std::abs(measured_short - true_short))},
                {"along_track_axis", along_track},
                {"height_above_seabed_mm", height_above(*seabed, interior.front())}});
    return out;
}

SurfaceSamples sample_mesh(const sim::scene::TriangleMesh& mesh, double per_mm2) {
    SurfaceSamples s;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (const auto& t : mesh.triangles()) {
        const Eigen::Vector3d normal = (t.b - t.a).cross(t.c - t.a);
        const double area = 0.5 * normal.norm();
        const int count = std::max(1, static_cast<int>(std::ceil(area * per_mm2)));
        for (int k = 0; k < count; ++k) {
            double a = uniform(rng), b = uniform(rng);
            if (a + b > 1.0) { a = 1.0 - a; b = 1.0 - b; }
            s.points.push_back(t.a + a * (t.b - t.a) + b * (t.c - t.a));
            s.normals.push_back(normal.normalized());
        }
    }
    return s;
}

json measure_starfish(const json& o, const sim::scene::Scene& scene, const std::vector<Eigen::Vector3d>& points) {
    const std::string name = o.value("name", "starfish");
    json out = {{"object", name}, {"type", "starfish"}};
    const sim::scene::TriangleMesh* mesh = nullptr;
    for (const auto& p : scene.primitives)
        if (p->label.object == name) mesh = dynamic_cast<const sim::scene::TriangleMesh*>(p.get());
    if (mesh == nullptr) return out.update({{"error", "no starfish mesh in the scene"}}), out;
    const Eigen::Vector3d bottom = vec3(o.at("centre_bottom_mm"));
    const double outer = o.value("outer_radius_mm", 60.0);
    const auto seabed = local_seabed(points, bottom.head<2>(), outer + 10.0, outer + 60.0);
    if (!seabed) return out.update({{"error", "no seabed points around the starfish"}}), out;
    std::vector<Eigen::Vector3d> on_body;
    for (const auto& p : points)
        if ((p.head<2>() - bottom.head<2>()).norm() < outer + 5.0 && height_above(*seabed, p) > 1.0) on_body.push_back(p);
    // ICP needs 10 points; with fewer its errors would read as zeros.
    if (on_body.size() < 10) {
        return out.update({{"error", "too few points on the starfish (" + std::to_string(on_body.size()) + ", ICP needs 10)"}}), out;
    }
    const SurfaceSamples surface = sample_mesh(*mesh, 25.0);
    const IcpResult icp = icp_to_surface(on_body, surface);
    out.update({{"points", on_body.size()},
                {"icp_rmse_mm", icp.after.rmse_mm},
                {"icp_mean_error_mm", icp.after.mean_mm},
                {"icp_max_error_mm", icp.after.max_mm},
                {"icp_correspondences", icp.after.points},
                {"icp_outliers", icp.after.outliers},
                {"correspondence_distance_mm", kCorrespondenceDistanceMm},
                {"before_icp_rmse_mm", icp.before.rmse_mm},
                {"before_icp_mean_error_mm", icp.before.mean_mm},
                {"icp_correction_mm", icp.correction_mm},
                {"icp_correction_deg", icp.correction_deg},
                {"icp_converged", icp.converged}});
    return out;
}

struct Leg {
    Eigen::Vector3d start, end;  // the straight part, without the bends
};

json measure_pipeline(const json& o, const std::vector<Eigen::Vector3d>& points) {
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : o.at("axis_vertices_mm")) v.push_back(vec3(p));
    const double r = o.at("radius_mm").get<double>();
    const double bend_radius = o.value("bend_radius_mm", 3.0 * r);
    json out = {{"object", o.value("name", "pipe")}, {"type", "pipeline"}, {"true_diameter_mm", 2.0 * r}};
    // Each straight leg loses the bend's tangent length at an inner vertex, and a margin.
    constexpr double margin = 60.0;
    std::vector<double> cut(v.size(), margin);
    for (std::size_t k = 1; k + 1 < v.size(); ++k) {
        const Eigen::Vector3d a = (v[k] - v[k - 1]).normalized(), b = (v[k + 1] - v[k]).normalized();
        cut[k] = bend_radius * std::tan(0.5 * std::acos(std::clamp(a.dot(b), -1.0, 1.0))) + margin;
    }
    std::vector<Leg> legs;
    for (std::size_t k = 0; k + 1 < v.size(); ++k) {
        const Eigen::Vector3d d = (v[k + 1] - v[k]).normalized();
        legs.push_back({v[k] + cut[k] * d, v[k + 1] - cut[k + 1] * d});
    }
    json stations = json::array(), leg_fits = json::array();
    json not_computed = json::array();  // {"measure", "reason"} of each measure that could not be computed
    std::vector<double> diameter_errors;
    std::vector<Eigen::Vector3d> leg_axes;
    for (std::size_t k = 0; k < legs.size(); ++k) {
        const Eigen::Vector3d d = legs[k].end - legs[k].start;
        const double length = d.norm();
        const Eigen::Vector3d u = d / length;
        std::vector<Eigen::Vector3d> leg_points;
        std::vector<double> along;
        for (const auto& p : points) {
            const Eigen::Vector3d rel = p - legs[k].start;
            const double s = rel.dot(u);
            if (s < 0.0 || s > length) continue;
            if ((rel - s * u).norm() > r + 8.0) continue;
            // On the pipe, not the seabed beside it: above the axis' lowest visible line.
            if (p.z() < legs[k].start.z() + s * u.z() - 0.5 * r) continue;
            leg_points.push_back(p);
            along.push_back(s);
        }
        // RANSAC's model, then least squares over the points near it, widening as it settles: the
        // RANSAC model alone depends on which samples it drew (a centre moved by a fraction of a
        // pixel in some frames once made it 2 deg off the axis and every station wrong).
        auto whole = fit_cylinder(leg_points, 0.5 * r, 1.5 * r, 1.0);
        for (const double band_mm : {0.5 * r, 0.25 * r, 2.0}) {
            if (!whole) break;
            if (const auto refined = refine_cylinder(leg_points, *whole, band_mm)) whole = refined;
        }
        // Stations every 100 mm, 100 mm long: each a least-squares cylinder started from the
        // leg's fitted one (not the truth).
        // Stations every 100 mm, 100 mm long.
        for (double s0 = 0.0; s0 + 100.0 <= length + 1e-9; s0 += 100.0) {
            std::vector<Eigen::Vector3d> window;
            for (std::size_t i = 0; i < leg_points.size(); ++i)
                if (along[i] >= s0 && along[i] < s0 + 100.0) window.push_back(leg_points[i]);
            if (!whole) continue;
            const auto fit = refine_cylinder(window, *whole, 2.0);
            if (!fit) continue;
            const double error = 2.0 * fit->radius_mm - 2.0 * r;
            diameter_errors.push_back(error);
            stations.push_back({{"leg", k}, {"from_mm", s0}, {"points", window.size()}, {"diameter_mm", 2.0 * fit->radius_mm},
                                {"diameter_error_mm", error}, {"rmse_mm", fit->rmse_mm}});
        }

        if (whole) {
            Eigen::Vector3d axis = whole->axis_direction;
            if (axis.dot(u) < 0.0) axis = -axis;
            leg_axes.push_back(axis);
            const double true_elevation = std::asin(std::clamp(u.z(), -1.0, 1.0)) * 180.0 / M_PI;
            const double elevation = std::asin(std::clamp(axis.z(), -1.0, 1.0)) * 180.0 / M_PI;
            const Eigen::Vector3d full = v[k + 1] - v[k];
            const double run = full.head<2>().norm();
            // Rise over the whole leg as the fitted axis' slope gives it, against the true rise.
            const double rise = run * axis.z() / axis.head<2>().norm();
            leg_fits.push_back({{"leg", k}, {"points", leg_points.size()}, {"diameter_error_mm", 2.0 * whole->radius_mm - 2.0 * r},
                                {"elevation_deg", elevation}, {"true_elevation_deg", true_elevation},
                                {"rise_mm", rise}, {"true_rise_mm", full.z()}, {"rise_error_mm", rise - full.z()},
                                {"axis_angle_to_truth_deg", std::acos(std::clamp(axis.dot(u), -1.0, 1.0)) * 180.0 / M_PI}});
        } else {
            leg_axes.emplace_back(Eigen::Vector3d::Zero());
            const std::string why = "no cylinder could be fitted to the leg's " + std::to_string(leg_points.size()) + " points";
            const double true_rise = (v[k + 1] - v[k]).z();
            leg_fits.push_back(
                {{"leg", k}, {"points", leg_points.size()}, {"rise_mm", nullptr}, {"true_rise_mm", true_rise}, {"not_computed", why}});
            if (std::abs(true_rise) > 1.0) not_computed.push_back({{"measure", "leg " + std::to_string(k) + " rise"}, {"reason", why}});
        }
    }
    json bends = json::array();
    for (std::size_t k = 0; k + 1 < legs.size(); ++k) {
        if (leg_axes[k].isZero() || leg_axes[k + 1].isZero()) {
            const std::string why = "leg " + std::to_string(leg_axes[k].isZero() ? k : k + 1) + " could not be fitted";
            bends.push_back({{"vertex", k + 1}, {"measured_angle_deg", nullptr}, {"not_computed", why}});
            not_computed.push_back({{"measure", "bend at vertex " + std::to_string(k + 1)}, {"reason", why}});
            continue;
        }
        const Eigen::Vector3d a = (v[k + 1] - v[k]).normalized(), b = (v[k + 2] - v[k + 1]).normalized();
        const double truth = std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
        const double measured = std::acos(std::clamp(leg_axes[k].dot(leg_axes[k + 1]), -1.0, 1.0)) * 180.0 / M_PI;
        bends.push_back({{"vertex", k + 1}, {"true_angle_deg", truth}, {"measured_angle_deg", measured}, {"angle_error_deg", measured - truth}});
    }
    double mean_abs = 0.0, worst = 0.0;
    for (const double e : diameter_errors) {
        mean_abs += std::abs(e);
        worst = std::max(worst, std::abs(e));
    }
    out.update({{"stations", stations}, {"station_count", diameter_errors.size()}, {"legs", leg_fits}, {"bends", bends}});
    if (diameter_errors.empty()) {
        // Not a zero error: there is no error to report.
        out.update({{"diameter_error_mean_abs_mm", nullptr}, {"diameter_error_max_abs_mm", nullptr}});
        not_computed.insert(not_computed.begin(), json{{"measure", "diameter error"}, {"reason", "no station could be fitted"}});
    } else {
        mean_abs /= static_cast<double>(diameter_errors.size());
        out.update({{"diameter_error_mean_abs_mm", mean_abs}, {"diameter_error_max_abs_mm", worst}});
    }
    if (!not_computed.empty()) out["not_computed"] = not_computed;
    return out;
}

}  // namespace

json measure_scene(const json& scene_json, const std::vector<Eigen::Vector3d>& points_mm, const std::vector<std::uint64_t>& scan_lines) {
    const sim::scene::Scene scene = sim::scene::scene_from_json(scene_json);
    json results = json::array();
    for (const auto& o : scene_json.at("objects")) {
        const std::string type = o.at("type");
        if (type == "plate") results.push_back(measure_plate(o, points_mm, scan_lines));
        else if (type == "starfish") results.push_back(measure_starfish(o, scene, points_mm));
        else if (type == "pipeline") results.push_back(measure_pipeline(o, points_mm));
    }
    return results;
}

}  // namespace slv::evaluation
