#pragma once
// A scene: the surfaces plus the water and the ambient light. First-hit and segment-occlusion
// queries over all primitives (brute force: scenes have tens of primitives).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slv/sim/scene/primitives.hpp"

namespace slv::sim::scene {

struct Water {
    double attenuation_per_m = 0.2;       // Beer-Lambert c, both paths
    double backscatter_per_m = 0.0;       // fraction of the laser power scattered towards the camera per metre (see render)
    double current_mm_s[3] = {0.0, 0.0, 0.0};  // cross-current (for the vehicle model; the renderer ignores it)
};

struct Ambient {
    double downwelling_irradiance_W_m2 = 20.0;  // in-band; surface irradiance E (1 + n_z) / 2
};

struct SceneHit {
    double t = 0.0;
    Eigen::Vector3d point;
    Eigen::Vector3d normal;
    int primitive = -1;  // index into Scene::primitives
};

struct Scene {
    std::string name;
    std::vector<std::unique_ptr<Primitive>> primitives;
    Water water;
    Ambient ambient;

    [[nodiscard]] std::optional<SceneHit> first_hit(const Ray& ray, double t_min, double t_max) const;
    // True if anything lies on the ray between t_min and t_max.
    [[nodiscard]] bool blocked(const Ray& ray, double t_min, double t_max) const;
    [[nodiscard]] int find(const std::string& surface) const;  // -1 if absent
};

}  // namespace slv::sim::scene
