#pragma once
// Builds scenes: from the scene JSON (docs/scene-format.md; the reference frames' "scene" object is
// a valid instance), from named presets, and object by object.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/sim/scene/scene.hpp"

namespace slv::sim::scene {

// Parses a scene JSON object. Objects that list "primitives" (as the reference frames do) are
// built from those exactly; otherwise from their high-level description. Throws
// std::runtime_error naming the field's path ("objects[0].radius_mm") on an unknown type, a missing
// key, a value of the wrong type, or a number that is not finite or out of its range.
[[nodiscard]] Scene scene_from_json(const nlohmann::json& scene_json);

// The checked axis of a pipeline object (at `path`, e.g. "objects[0]"): at least two vertices, no
// leg of zero length. Throws std::runtime_error naming the field otherwise.
[[nodiscard]] std::vector<Eigen::Vector3d> pipeline_axis_vertices(const nlohmann::json& object, const std::string& path);

// The named presets: square-plate, starfish, straight-pipe, curved-pipe, spatial-pipe,
// turbid-water, long-pipeline, buried-pipe, cross-current. Throws std::invalid_argument otherwise.
[[nodiscard]] nlohmann::json preset_scene_json(const std::string& name);
[[nodiscard]] std::vector<std::string> preset_names();
[[nodiscard]] inline Scene preset_scene(const std::string& name) { return scene_from_json(preset_scene_json(name)); }

// A pipe along a polyline of axis vertices: straight cylinders joined by torus bends of
// bend_radius (the straight parts are shortened by the bend's tangent length), optional end caps.
// Surfaces are named <name>/seg<k>, <name>/bend<k>, <name>/cap0, <name>/cap1.
void add_pipeline(Scene& scene, const std::string& name, const std::vector<Eigen::Vector3d>& axis_vertices,
                  double radius, double bend_radius, double albedo, bool end_caps);

// A five-armed star extruded from the seabed with a rounded top (closed triangle mesh).
void add_starfish(Scene& scene, const std::string& name, const Eigen::Vector3d& centre_bottom, double outer_radius,
                  double inner_radius, double centre_height, double tip_height, double yaw_deg, double albedo);

}  // namespace slv::sim::scene
