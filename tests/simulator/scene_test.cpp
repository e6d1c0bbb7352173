// Scene primitives (exact hits, normals, first hit), pipelines with torus bends, the starfish mesh,
// the presets and the scene JSON.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "slv/random/deterministic_rng.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace {

using namespace slv::sim::scene;

Ray down_from(double x, double y, double z = 1000.0) { return {{x, y, z}, -Eigen::Vector3d::UnitZ()}; }

}  // namespace

TEST_CASE("cylinder, disc, sphere and box report exact first hits and outward normals", "[sim][scene]") {
    const Cylinder cylinder({-100, 0, 50}, {100, 0, 50}, 20.0);
    auto hit = cylinder.intersect(down_from(0, 10), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(1000.0 - 50.0 - std::sqrt(400.0 - 100.0)).epsilon(1e-14));
    CHECK((hit->normal - Eigen::Vector3d(0, 10, std::sqrt(300.0)) / 20.0).norm() < 1e-12);
    CHECK_FALSE(cylinder.intersect(down_from(150, 0), 1e-4, 1e9));  // beyond the end
    // From inside the tube the far wall is hit.
    hit = cylinder.intersect({{0, 0, 50}, Eigen::Vector3d::UnitZ()}, 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(20.0));

    const Disc cap({100, 0, 50}, {1, 0, 0}, 20.0);
    hit = cap.intersect({{200, 5, 50}, -Eigen::Vector3d::UnitX()}, 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(100.0));
    CHECK_FALSE(cap.intersect({{200, 25, 50}, -Eigen::Vector3d::UnitX()}, 1e-4, 1e9));

    const Sphere sphere({0, 0, 0}, 10.0);
    hit = sphere.intersect(down_from(0, 0, 100), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(90.0));
    CHECK((hit->normal - Eigen::Vector3d::UnitZ()).norm() < 1e-14);

    const Box plate({0, 0, 1}, Eigen::Matrix3d::Identity(), {35, 35, 2});
    hit = plate.intersect(down_from(10, 10), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(997.0));
    CHECK((hit->normal - Eigen::Vector3d::UnitZ()).norm() < 1e-14);
    hit = plate.intersect({{100, 0, 1}, -Eigen::Vector3d::UnitX()}, 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(65.0));
    CHECK((hit->normal - Eigen::Vector3d::UnitX()).norm() < 1e-14);
}

TEST_CASE("a torus bend joins its straight legs smoothly", "[sim][scene]") {
    // 90 deg bend of radius 100 in the xy plane, tube radius 10.
    const TorusSection bend({0, 100, 0}, {0, 0, 1}, {0, -1, 0}, 100.0, 10.0, M_PI / 2.0);
    // Straight down onto the tube crown halfway round the bend (45 deg).
    const double c = std::cos(M_PI / 4.0);
    auto hit = bend.intersect(down_from(100 * c, 100 - 100 * c), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->t == Approx(990.0).epsilon(1e-12));
    CHECK((hit->normal - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
    // Outside the sweep: nothing.
    CHECK_FALSE(bend.intersect(down_from(-100 * c, 100 - 100 * c), 1e-4, 1e9));
}

TEST_CASE("pipelines: legs, bends and caps named and continuous", "[sim][scene]") {
    const Scene scene = preset_scene("curved-pipe");
    CHECK(scene.find("pipe0/seg0") >= 0);
    CHECK(scene.find("pipe0/seg1") >= 0);
    CHECK(scene.find("pipe0/bend0") >= 0);
    CHECK(scene.find("pipe0/cap0") >= 0);
    // The crown height is the same along the whole centreline (bend included): no steps.
    for (double s : {-500.0, -100.0, 0.0, 60.0, 120.0, 400.0}) {
        // Points along the polyline offset into the bend near the vertex are still on the crown.
        const double c45 = std::cos(M_PI / 4.0);
        Eigen::Vector2d xy = s < 0 ? Eigen::Vector2d(s, 0) : Eigen::Vector2d(s * c45, s * c45);
        if (std::abs(s) < 150.0) continue;  // near the vertex the bend cuts the corner
        const auto hit = scene.first_hit(down_from(xy.x(), xy.y()), 1e-4, 1e9);
        REQUIRE(hit);
        CHECK(hit->point.z() == Approx(75.0).epsilon(1e-9));
    }
    // On the bend's own centreline.
    const double R = 300.0, tangent = R * std::tan(M_PI / 8.0);
    const Eigen::Vector3d centre(-tangent, R, 0.0);
    const Eigen::Vector3d mid = centre + R * Eigen::Vector3d(std::cos(-M_PI / 2 + M_PI / 8), std::sin(-M_PI / 2 + M_PI / 8), 0);
    const auto hit = scene.first_hit(down_from(mid.x(), mid.y()), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(scene.primitives[static_cast<std::size_t>(hit->primitive)]->label.surface == "pipe0/bend0");
    CHECK(hit->point.z() == Approx(75.0).epsilon(1e-9));
}

TEST_CASE("the starfish is a closed mesh with outward normals", "[sim][scene]") {
    const Scene scene = preset_scene("starfish");
    const int body = scene.find("starfish0/body");
    REQUIRE(body >= 0);
    // From above at the centre: the top, normal up, at the centre height.
    auto hit = scene.first_hit(down_from(0, 0), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(hit->primitive == body);
    CHECK(hit->point.z() == Approx(14.0).epsilon(1e-9));
    CHECK(hit->normal.z() > 0.99);
    // Rays from the centre inside outwards, every direction: exactly one exit, normal along the ray.
    for (int k = 0; k < 36; ++k) {
        const double a = 2.0 * M_PI * k / 36.0;
        const Ray out{{0, 0, 3}, Eigen::Vector3d(std::cos(a), std::sin(a), 0.1).normalized()};
        const auto exit = scene.primitives[static_cast<std::size_t>(body)]->intersect(out, 1e-6, 1e9);
        REQUIRE(exit);
        CHECK(exit->normal.dot(out.direction) > 0.0);
    }
    // Between the arms at 55 mm: seabed.
    hit = scene.first_hit(down_from(55.0 * std::cos(18.0 * M_PI / 180.0 + M_PI / 5.0),
                                    55.0 * std::sin(18.0 * M_PI / 180.0 + M_PI / 5.0)), 1e-4, 1e9);
    REQUIRE(hit);
    CHECK(scene.primitives[static_cast<std::size_t>(hit->primitive)]->label.surface == "seabed");
}

TEST_CASE("every preset builds, with the seabed first", "[sim][scene]") {
    for (const auto& name : preset_names()) {
        INFO(name);
        const Scene scene = preset_scene(name);
        REQUIRE(scene.primitives.size() >= 2);
        CHECK(scene.primitives.front()->label.surface == "seabed");
        CHECK(scene.first_hit(down_from(0, 0), 1e-4, 1e9));
    }
    CHECK(preset_scene("turbid-water").water.attenuation_per_m > 1.0);
    CHECK(preset_scene("cross-current").water.current_mm_s[1] > 0.0);
    // The long pipeline is at least 50 m of centreline.
    const auto json = preset_scene_json("long-pipeline");
    double length = 0.0;
    const auto& v = json["objects"][0]["axis_vertices_mm"];
    for (std::size_t i = 1; i < v.size(); ++i)
        length += std::hypot(v[i][0].get<double>() - v[i - 1][0].get<double>(), v[i][1].get<double>() - v[i - 1][1].get<double>());
    CHECK(length >= 50000.0);
    // Buried: the crown is 22.5 mm above the seabed.
    const auto crown = preset_scene("buried-pipe").first_hit(down_from(0, 0), 1e-4, 1e9);
    REQUIRE(crown);
    CHECK(crown->point.z() == Approx(22.5));
    // The spatial pipe's second leg rises 250 mm.
    CHECK(preset_scene_json("spatial-pipe")["objects"][0]["axis_vertices_mm"][2][2].get<double>() == Approx(287.5));
    CHECK_THROWS(preset_scene("no-such-scene"));
}

TEST_CASE("seabed texture: mean albedo, bounded, deterministic", "[sim][scene]") {
    const Scene scene = preset_scene("square-plate");
    const auto& seabed = *scene.primitives.front();
    double sum = 0.0, lo = 1.0, hi = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double a = seabed.albedo_at({std::fmod(i * 7.31, 2000.0) - 1000.0, std::fmod(i * 3.17, 1500.0) - 750.0, 0.0});
        sum += a; lo = std::min(lo, a); hi = std::max(hi, a);
    }
    CHECK(sum / n == Approx(0.3).margin(0.01));
    CHECK(lo >= 0.3 * (1.0 - 0.15));
    CHECK(hi <= 0.3 * (1.0 + 0.15));
    CHECK(hi - lo > 0.03);
    CHECK(seabed.albedo_at({12.5, -3.25, 0}) == seabed.albedo_at({12.5, -3.25, 0}));
}

TEST_CASE("scene JSON: unknown types are errors", "[sim][scene]") {
    CHECK_THROWS(scene_from_json({{"objects", {{{"type", "teapot"}, {"name", "t"}}}}}));
    CHECK_THROWS(scene_from_json({{"objects", {{{"type", "pipeline"}, {"name", "p"}}}}}));
}

TEST_CASE("bounding spheres never hide a hit: first hits with and without the cull agree", "[sim][scene]") {
    // Rays fanned over the long pipeline (cylinders, torus bends, caps): the scene's culled query
    // must find what a brute-force loop over every primitive finds.
    const Scene scene = scene_from_json(preset_scene_json("long-pipeline"));
    REQUIRE(scene.primitives.size() > 10);
    slv::random::DeterministicRng rng(7);
    int hits_on_objects = 0;
    for (int i = 0; i < 4000; ++i) {
        const Eigen::Vector3d origin(rng.uniform(-2000.0, 58000.0), rng.uniform(-3000.0, 3000.0), rng.uniform(100.0, 900.0));
        const Eigen::Vector3d direction = Eigen::Vector3d(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), -1.0).normalized();
        const Ray ray{origin, direction};
        double best_t = 1e9;
        int best = -1;
        for (std::size_t k = 0; k < scene.primitives.size(); ++k) {
            const auto hit = scene.primitives[k]->intersect(ray, 1e-6, best_t);
            if (hit) { best_t = hit->t; best = static_cast<int>(k); }
        }
        const auto culled = scene.first_hit(ray, 1e-6, 1e9);
        REQUIRE(culled.has_value() == (best >= 0));
        if (!culled) continue;
        CHECK(culled->primitive == best);
        CHECK(culled->t == best_t);
        if (best != 0) ++hits_on_objects;
        CHECK(scene.blocked(ray, 1e-6, best_t + 1e-3));
    }
    CHECK(hits_on_objects > 20);  // the rays do meet the pipe, not only the seabed
}

TEST_CASE("seabed texture: a zero or negative scale is refused", "[sim][scene]") {
    Plane plane(Eigen::Vector3d::UnitZ(), 0.0);
    Plane::Texture texture;
    texture.amplitude = 0.1;
    texture.scales_mm = {10.0, 0.0};
    texture.weights = {0.5, 0.5};
    CHECK_THROWS_WITH(plane.set_texture(texture), Catch::Contains("scales_mm[1]"));
}

TEST_CASE("scene JSON: every value is checked, the refusal names its field", "[sim][scene][robustness]") {
    const auto refusal = [](const nlohmann::json& scene) -> std::string {
        try {
            static_cast<void>(scene_from_json(scene));
        } catch (const std::runtime_error& e) {
            return e.what();
        }
        return "accepted";
    };
    const nlohmann::json base = preset_scene_json("curved-pipe");
    const auto with = [&](const nlohmann::json::json_pointer& where, const nlohmann::json& value) {
        nlohmann::json scene = base;
        scene[where] = value;
        return refusal(scene);
    };
    using P = nlohmann::json::json_pointer;
    CHECK(refusal(base) == "accepted");
    CHECK_THAT(with(P("/objects/0/radius_mm"), std::nan("")), Catch::Contains("'objects[0].radius_mm'") && Catch::Contains("finite"));
    CHECK_THAT(with(P("/objects/0/radius_mm"), -37.5), Catch::Contains("'objects[0].radius_mm'") && Catch::Contains("positive"));
    CHECK_THAT(with(P("/objects/0/radius_mm"), "wide"), Catch::Contains("'objects[0].radius_mm'") && Catch::Contains("number"));
    CHECK_THAT(with(P("/objects/0/albedo"), 2.0), Catch::Contains("'objects[0].albedo'") && Catch::Contains("0..1"));
    CHECK_THAT(with(P("/objects/0/axis_vertices_mm/1/2"), std::numeric_limits<double>::infinity()),
               Catch::Contains("'objects[0].axis_vertices_mm[1][2]'"));
    CHECK_THAT(with(P("/objects/0/axis_vertices_mm/1"), base["objects"][0]["axis_vertices_mm"][0]),
               Catch::Contains("'objects[0].axis_vertices_mm[1]'") && Catch::Contains("zero length"));
    CHECK_THAT(with(P("/water/attenuation_per_m"), -1.0), Catch::Contains("'water.attenuation_per_m'"));
    CHECK_THAT(with(P("/seabed/texture/weights"), nlohmann::json::array({1.0})), Catch::Contains("'seabed.texture.weights'"));
    CHECK_THAT(with(P("/seabed/normal"), nlohmann::json::array({0.0, 0.0, 0.0})), Catch::Contains("'seabed.normal'"));
    CHECK_THAT(with(P("/objects/0/end_caps"), "yes"), Catch::Contains("'objects[0].end_caps'"));
    CHECK_THAT(with(P("/objects"), nlohmann::json::object()), Catch::Contains("'objects'") && Catch::Contains("array"));
}

TEST_CASE("scene JSON: a pipeline of listed primitives is checked like any other", "[sim][scene][robustness]") {
    nlohmann::json scene = preset_scene_json("straight-pipe");
    auto& pipe = scene["objects"][0];
    pipe["primitives"] = nlohmann::json::array(
        {{{"type", "cylinder"}, {"name", "pipe0/seg0"}, {"p0_mm", {0.0, 0.0, 37.5}}, {"p1_mm", {0.0, 0.0, 37.5}}, {"radius_mm", 37.5}}});
    CHECK_THROWS_WITH(scene_from_json(scene), Catch::Contains("'objects[0].primitives[0].p1_mm'"));
    pipe["primitives"][0]["p1_mm"] = {700.0, 0.0, 37.5};
    pipe["axis_vertices_mm"] = nlohmann::json::array({{0.0, 0.0, 37.5}});
    CHECK_THROWS_WITH(scene_from_json(scene), Catch::Contains("'objects[0].axis_vertices_mm'") && Catch::Contains("at least two vertices"));
}
