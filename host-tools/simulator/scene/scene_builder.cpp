#include "slv/sim/scene/scene_builder.hpp"

#include <cmath>
#include <stdexcept>

#include "scene_fields.hpp"

namespace slv::sim::scene {
namespace {

using nlohmann::json;

template <class T>
T& add(Scene& scene, std::unique_ptr<T> primitive, SurfaceLabel label, double albedo) {
    primitive->label = std::move(label);
    primitive->albedo = albedo;
    T& ref = *primitive;
    scene.primitives.push_back(std::move(primitive));
    return ref;
}

std::string object_type_label(const std::string& json_type) { return json_type == "pipeline" ? "pipe" : json_type; }

Eigen::Matrix3d yaw_axes(double yaw_deg) {
    return Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

namespace f = fields;

constexpr double kMaxAngleDeg = 360.0;

double albedo_of(const json& j, const std::string& path, const std::string& key, double fallback) {
    return f::number_or(j, key, path, fallback, 0.0, 1.0);
}

// A pipe's axis: at least two vertices, no two consecutive ones equal (a leg needs a direction).
std::vector<Eigen::Vector3d> axis_of(const json& o, const std::string& path) {
    const json& list = f::array(o, "axis_vertices_mm", path);
    const std::string where = f::join(path, "axis_vertices_mm");
    if (list.size() < 2) f::refuse(where, "must list at least two vertices (has " + std::to_string(list.size()) + ")");
    std::vector<Eigen::Vector3d> vertices;
    for (std::size_t i = 0; i < list.size(); ++i) {
        vertices.push_back(f::point(list[i], f::index(where, i)));
        if (i > 0 && (vertices[i] - vertices[i - 1]).norm() < 1e-6) {
            f::refuse(f::index(where, i), "repeats the vertex before it (a leg of zero length)");
        }
    }
    return vertices;
}

// One primitive listed explicitly (the reference frames' "primitives").
void add_listed_primitive(Scene& scene, const json& p, const std::string& path, const std::string& object, const std::string& object_type,
                          double default_albedo) {
    f::require_object(p, path);
    const std::string type = f::text(p, "type", path);
    SurfaceLabel label{f::text(p, "name", path), object, object_type};
    const double albedo = albedo_of(p, path, "albedo", default_albedo);
    if (type == "cylinder") {
        const Eigen::Vector3d p0 = f::point(p, "p0_mm", path), p1 = f::point(p, "p1_mm", path);
        if ((p1 - p0).norm() < 1e-6) f::refuse(f::join(path, "p1_mm"), "equals p0_mm (a cylinder of zero length)");
        add(scene, std::make_unique<Cylinder>(p0, p1, f::positive(p, "radius_mm", path)), label, albedo);
    } else if (type == "disc") {
        add(scene,
            std::make_unique<Disc>(f::point(p, "centre_mm", path), f::direction(p, "normal", path), f::positive(p, "radius_mm", path)),
            label, albedo);
    } else if (type == "box") {
        const json& rows = f::array(p, "axes", path);
        if (rows.size() != 3) f::refuse(f::join(path, "axes"), "must hold three rows");
        Eigen::Matrix3d axes;
        for (std::size_t i = 0; i < 3; ++i) {
            const std::string row = f::index(f::join(path, "axes"), i);
            const Eigen::Vector3d axis = f::point(rows[i], row);
            if (!(axis.norm() > 1e-9)) f::refuse(row, "must be a direction (not all zero)");
            axes.col(static_cast<Eigen::Index>(i)) = axis;
        }
        const Eigen::Vector3d half = f::point(p, "half_extents_mm", path);
        if (!(half.minCoeff() > 0.0)) f::refuse(f::join(path, "half_extents_mm"), "must be three positive numbers");
        add(scene, std::make_unique<Box>(f::point(p, "centre_mm", path), axes, half), label, albedo);
    } else if (type == "sphere") {
        add(scene, std::make_unique<Sphere>(f::point(p, "centre_mm", path), f::positive(p, "radius_mm", path)), label, albedo);
    } else {
        f::refuse(f::join(path, "type"), "is '" + type + "': not a primitive type (cylinder, disc, box, sphere)");
    }
}

void add_object(Scene& scene, const json& o, const std::string& path) {
    f::require_object(o, path);
    const std::string type = f::text(o, "type", path);
    const std::string name = f::text(o, "name", path);
    const std::string object_type = object_type_label(type);
    const double albedo = albedo_of(o, path, "albedo", 0.5);
    if (o.contains("primitives")) {
        const json& list = f::array(o, "primitives", path);
        for (std::size_t i = 0; i < list.size(); ++i) {
            add_listed_primitive(scene, list[i], f::index(f::join(path, "primitives"), i), name, object_type, albedo);
        }
        // The survey runner follows a pipeline's axis, listed primitives or not: check it here too.
        if (type == "pipeline" && o.contains("axis_vertices_mm")) static_cast<void>(axis_of(o, path));
        return;
    }
    if (type == "pipeline") {
        const std::vector<Eigen::Vector3d> vertices = axis_of(o, path);
        const double radius = f::positive(o, "radius_mm", path);
        add_pipeline(scene, name, vertices, radius, f::positive_or(o, "bend_radius_mm", path, 3.0 * radius), albedo,
                     f::flag_or(o, "end_caps", path, true));
    } else if (type == "plate" || type == "box") {
        // size: x, y, height above centre_bottom; sunk_mm: how far it extends below centre_bottom.
        const Eigen::Vector3d size = f::point(o, "size_mm", path);
        if (!(size.minCoeff() > 0.0)) f::refuse(f::join(path, "size_mm"), "must be three positive numbers");
        const double sunk = f::number_or(o, "sunk_mm", path, 0.0, 0.0, fields::kMaxLengthMm);
        const Eigen::Vector3d bottom = f::point(o, "centre_bottom_mm", path);
        const Eigen::Vector3d centre = bottom + Eigen::Vector3d(0, 0, 0.5 * (size.z() - sunk));
        const Eigen::Vector3d half(0.5 * size.x(), 0.5 * size.y(), 0.5 * (size.z() + sunk));
        add(scene, std::make_unique<Box>(centre, yaw_axes(f::number_or(o, "yaw_deg", path, 0.0, -kMaxAngleDeg, kMaxAngleDeg)), half),
            SurfaceLabel{name + "/box", name, object_type}, albedo);
    } else if (type == "sphere") {
        add(scene, std::make_unique<Sphere>(f::point(o, "centre_mm", path), f::positive(o, "radius_mm", path)),
            SurfaceLabel{name, name, object_type}, albedo);
    } else if (type == "starfish") {
        const double outer = f::positive_or(o, "outer_radius_mm", path, 60.0);
        const double inner = f::positive_or(o, "inner_radius_mm", path, 22.0);
        if (inner >= outer) f::refuse(f::join(path, "inner_radius_mm"), "must be smaller than outer_radius_mm");
        add_starfish(scene, name, f::point(o, "centre_bottom_mm", path), outer, inner, f::positive_or(o, "centre_height_mm", path, 14.0),
                     f::number_or(o, "tip_height_mm", path, 4.0, 0.0, fields::kMaxLengthMm),
                     f::number_or(o, "yaw_deg", path, 0.0, -kMaxAngleDeg, kMaxAngleDeg), albedo);
    } else {
        f::refuse(f::join(path, "type"), "is '" + type + "': not an object type (pipeline, plate, box, sphere, starfish)");
    }
}

}  // namespace

void add_pipeline(Scene& scene, const std::string& name, const std::vector<Eigen::Vector3d>& v, double radius,
                  double bend_radius, double albedo, bool end_caps) {
    if (v.size() < 2) throw std::runtime_error("scene: pipeline '" + name + "' needs two axis vertices");
    const std::size_t count = v.size();
    std::vector<Eigen::Vector3d> seg_start(count - 1), seg_end(count - 1);
    for (std::size_t i = 0; i + 1 < count; ++i) { seg_start[i] = v[i]; seg_end[i] = v[i + 1]; }
    int bend_index = 0;
    for (std::size_t i = 1; i + 1 < count; ++i) {
        const Eigen::Vector3d d_in = (v[i] - v[i - 1]).normalized(), d_out = (v[i + 1] - v[i]).normalized();
        const double turn = std::acos(std::clamp(d_in.dot(d_out), -1.0, 1.0));
        if (turn < 1e-9) continue;
        const double tangent = bend_radius * std::tan(0.5 * turn);
        seg_end[i - 1] = v[i] - tangent * d_in;
        seg_start[i] = v[i] + tangent * d_out;
        const Eigen::Vector3d axis = d_in.cross(d_out).normalized();
        const Eigen::Vector3d centre = seg_end[i - 1] + bend_radius * axis.cross(d_in);
        add(scene,
            std::make_unique<TorusSection>(centre, axis, seg_end[i - 1] - centre, bend_radius, radius, turn),
            SurfaceLabel{name + "/bend" + std::to_string(bend_index++), name, "pipe"}, albedo);
    }
    for (std::size_t i = 0; i + 1 < count; ++i)
        add(scene, std::make_unique<Cylinder>(seg_start[i], seg_end[i], radius),
            SurfaceLabel{name + "/seg" + std::to_string(i), name, "pipe"}, albedo);
    if (end_caps) {
        add(scene, std::make_unique<Disc>(v.front(), (v[0] - v[1]).normalized(), radius),
            SurfaceLabel{name + "/cap0", name, "pipe"}, albedo);
        add(scene, std::make_unique<Disc>(v.back(), (v[count - 1] - v[count - 2]).normalized(), radius),
            SurfaceLabel{name + "/cap1", name, "pipe"}, albedo);
    }
}

void add_starfish(Scene& scene, const std::string& name, const Eigen::Vector3d& centre_bottom, double outer_radius,
                  double inner_radius, double centre_height, double tip_height, double yaw_deg, double albedo) {
    // Outline: 5 tips and 5 notches, each edge split in 4 so the rounded top follows the arms.
    std::vector<Eigen::Vector2d> outline;
    const double yaw = yaw_deg * M_PI / 180.0;
    for (int k = 0; k < 10; ++k) {
        const double r0 = (k % 2 == 0) ? outer_radius : inner_radius, r1 = (k % 2 == 0) ? inner_radius : outer_radius;
        const double a0 = yaw + M_PI * k / 5.0, a1 = yaw + M_PI * (k + 1) / 5.0;
        const Eigen::Vector2d p0(r0 * std::cos(a0), r0 * std::sin(a0)), p1(r1 * std::cos(a1), r1 * std::sin(a1));
        for (int s = 0; s < 4; ++s) outline.push_back(p0 + (p1 - p0) * (s / 4.0));
    }
    // Height of the top: rounded (1 - f^2) from the centre to the rim, where f is the fraction of the
    // way to the outline along the spoke; the rim height falls from the notches to the tips.
    const auto rim_height = [&](const Eigen::Vector2d& p) {
        const double f = std::clamp((p.norm() - inner_radius) / (outer_radius - inner_radius), 0.0, 1.0);
        return tip_height + (0.6 * centre_height - tip_height) * (1.0 - f);
    };
    constexpr int rings = 5;
    const auto top_point = [&](const Eigen::Vector2d& rim, int ring) {
        const double f = static_cast<double>(ring) / rings;  // 0 = centre, 1 = rim
        const double h = rim_height(rim) + (centre_height - rim_height(rim)) * (1.0 - f * f);
        return Eigen::Vector3d(centre_bottom.x() + f * rim.x(), centre_bottom.y() + f * rim.y(), centre_bottom.z() + h);
    };
    std::vector<TriangleMesh::Triangle> tris;
    const auto push = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& outward_hint) {
        if ((b - a).cross(c - a).dot(outward_hint) >= 0.0) tris.push_back({a, b, c}); else tris.push_back({a, c, b});
    };
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const std::size_t n = outline.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& r0 = outline[i];
        const Eigen::Vector2d& r1 = outline[(i + 1) % n];
        for (int ring = 0; ring < rings; ++ring) {
            const Eigen::Vector3d a = top_point(r0, ring), b = top_point(r1, ring);
            const Eigen::Vector3d c = top_point(r0, ring + 1), d = top_point(r1, ring + 1);
            if (ring > 0) push(a, b, c, up);
            push(b, d, c, up);
        }
        // Side wall and bottom.
        const Eigen::Vector2d edge = r1 - r0;
        const Eigen::Vector3d out(edge.y(), -edge.x(), 0.0);
        const Eigen::Vector3d outward = (out.dot(Eigen::Vector3d(r0.x(), r0.y(), 0.0)) >= 0.0) ? out : Eigen::Vector3d(-out);
        const Eigen::Vector3d b0 = centre_bottom + Eigen::Vector3d(r0.x(), r0.y(), 0.0);
        const Eigen::Vector3d b1 = centre_bottom + Eigen::Vector3d(r1.x(), r1.y(), 0.0);
        const Eigen::Vector3d t0 = top_point(r0, rings), t1 = top_point(r1, rings);
        push(b0, b1, t1, outward);
        push(b0, t1, t0, outward);
        push(centre_bottom, b0, b1, -up);
    }
    add(scene, std::make_unique<TriangleMesh>(std::move(tris)), SurfaceLabel{name + "/body", name, "starfish"}, albedo);
}

Scene scene_from_json(const json& j) {
    f::require_object(j, "(scene)");
    Scene scene;
    scene.name = f::text_or(j, "name", "", "");
    if (j.contains("seabed")) {
        const json& s = f::object(j, "seabed", "");
        const Eigen::Vector3d normal = s.contains("normal") ? f::direction(s, "normal", "seabed") : Eigen::Vector3d::UnitZ();
        auto plane = std::make_unique<Plane>(normal, f::number_or(s, "z_mm", "seabed", 0.0, -f::kMaxLengthMm, f::kMaxLengthMm));
        if (s.contains("texture")) {
            const json& t = f::object(s, "texture", "seabed");
            Plane::Texture texture;
            texture.amplitude = f::number_or(t, "amplitude", "seabed.texture", 0.0, 0.0, 10.0);
            texture.scales_mm = f::numbers_or(t, "scales_mm", "seabed.texture", 1e-3, f::kMaxLengthMm);
            texture.weights = f::numbers_or(t, "weights", "seabed.texture", -10.0, 10.0);
            if (texture.weights.size() != texture.scales_mm.size()) {
                f::refuse("seabed.texture.weights", "must hold one weight per entry of scales_mm");
            }
            texture.seed = f::count_or(t, "seed", "seabed.texture", 1);
            plane->set_texture(texture);
        }
        const std::string name = f::text_or(s, "name", "seabed", "seabed");
        add(scene, std::move(plane), SurfaceLabel{name, name, "seabed"}, albedo_of(s, "seabed", "albedo_mean", 0.3));
    }
    if (j.contains("objects")) {
        const json& list = f::array(j, "objects", "");
        for (std::size_t i = 0; i < list.size(); ++i) add_object(scene, list[i], f::index("objects", i));
    }
    if (j.contains("water")) {
        const json& w = f::object(j, "water", "");
        scene.water.attenuation_per_m = f::number_or(w, "attenuation_per_m", "water", 0.2, 0.0, 100.0);
        scene.water.backscatter_per_m = f::number_or(w, "backscatter_per_m", "water", 0.0, 0.0, 100.0);
        if (w.contains("current_mm_s")) {
            const Eigen::Vector3d c = f::point(w, "current_mm_s", "water");
            if (c.norm() > 10'000.0) f::refuse("water.current_mm_s", "is faster than 10 m/s");
            for (int i = 0; i < 3; ++i) scene.water.current_mm_s[i] = c[i];
        }
    }
    if (j.contains("ambient")) {
        scene.ambient.downwelling_irradiance_W_m2 =
            f::number_or(f::object(j, "ambient", ""), "downwelling_irradiance_W_m2", "ambient", 20.0, 0.0, 1e4);
    }
    return scene;
}

std::vector<Eigen::Vector3d> pipeline_axis_vertices(const json& object, const std::string& path) {
    f::require_object(object, path);
    return axis_of(object, path);
}

std::vector<std::string> preset_names() {
    return {"square-plate", "starfish",      "straight-pipe", "curved-pipe", "spatial-pipe",
            "turbid-water", "long-pipeline", "buried-pipe",   "cross-current"};
}

json preset_scene_json(const std::string& name) {
    const json seabed = {{"type", "plane"},
                         {"name", "seabed"},
                         {"z_mm", 0.0},
                         {"albedo_mean", 0.3},
                         {"texture",
                          {{"amplitude", 0.15},
                           {"scales_mm", {60.0, 17.0, 5.0, 1.5}},
                           {"weights", {0.4, 0.3, 0.2, 0.1}},
                           {"seed", 1}}}};
    const double r = 37.5;  // 75 mm pipe
    const auto pipe = [&](json vertices, double z_axis, double bend_radius) {
        for (auto& v : vertices) v[2] = v[2].get<double>() + z_axis;
        return json{{"type", "pipeline"}, {"name", "pipe0"},       {"axis_vertices_mm", vertices},
                    {"radius_mm", r},     {"bend_radius_mm", bend_radius}, {"albedo", 0.5}, {"end_caps", true}};
    };
    json scene = {{"name", name}, {"seabed", seabed}, {"objects", json::array()},
                  {"water", {{"attenuation_per_m", 0.2}}}, {"ambient", {{"downwelling_irradiance_W_m2", 20.0}}}};
    auto& objects = scene["objects"];
    const double c45 = std::cos(M_PI / 4.0);
    if (name == "square-plate") {
        objects.push_back({{"type", "plate"}, {"name", "plate0"}, {"size_mm", {70.0, 70.0, 3.0}},
                           {"centre_bottom_mm", {0.0, 0.0, 0.0}}, {"yaw_deg", 0.0}, {"albedo", 0.6}, {"sunk_mm", 1.0}});
    } else if (name == "starfish") {
        objects.push_back({{"type", "starfish"}, {"name", "starfish0"}, {"centre_bottom_mm", {0.0, 0.0, 0.0}},
                           {"outer_radius_mm", 60.0}, {"inner_radius_mm", 22.0}, {"centre_height_mm", 14.0},
                           {"tip_height_mm", 4.0}, {"yaw_deg", 18.0}, {"albedo", 0.55}});
    } else if (name == "straight-pipe" || name == "turbid-water" || name == "cross-current") {
        objects.push_back(pipe(json::array({{-700.0, 0.0, 0.0}, {700.0, 0.0, 0.0}}), r, 3.0 * r));
        if (name == "turbid-water") scene["water"] = {{"attenuation_per_m", 1.2}, {"backscatter_per_m", 0.15}};
        if (name == "cross-current") scene["water"]["current_mm_s"] = {0.0, 250.0, 0.0};
    } else if (name == "curved-pipe") {
        objects.push_back(pipe(json::array({{-600.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {800.0 * c45, 800.0 * c45, 0.0}}), r, 300.0));
    } else if (name == "spatial-pipe") {
        // Second leg turns 30 deg in plan and rises 250 mm over 800 mm.
        const double run = std::sqrt(800.0 * 800.0 - 250.0 * 250.0);
        objects.push_back(pipe(json::array({{-600.0, 0.0, 0.0}, {0.0, 0.0, 0.0},
                                            {run * std::cos(M_PI / 6.0), run * std::sin(M_PI / 6.0), 250.0}}),
                               r, 300.0));
    } else if (name == "long-pipeline") {
        objects.push_back(pipe(json::array({{0.0, 0.0, 0.0}, {12000.0, 0.0, 0.0}, {20000.0, 4000.0, 0.0},
                                            {32000.0, 4000.0, 0.0}, {42000.0, -2000.0, 0.0}, {56000.0, -2000.0, 0.0}}),
                               r, 1500.0));
    } else if (name == "buried-pipe") {
        // Axis 15 mm below the seabed: a 30 mm high crown shows above the sand.
        objects.push_back(pipe(json::array({{-700.0, 0.0, 0.0}, {700.0, 0.0, 0.0}}), -15.0, 3.0 * r));
    } else {
        throw std::invalid_argument("scene: unknown preset '" + name + "'");
    }
    return scene;
}

}  // namespace slv::sim::scene
