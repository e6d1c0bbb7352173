#pragma once
// A case's scene and camera pose from its parameters. World frame as the simulator's (z up, the
// seabed plane through the origin); the vehicle heads along +x, so the camera's x (image u) is
// world -y and image v runs along the track, and a pipe along the track crosses both stripes.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

// The scene JSON: textured seabed (tilted by the slope), the pipeline "pipe0" (and a support
// block "support0" when the case has one), the water.
[[nodiscard]] nlohmann::json case_scene_json(const CaseParameters& parameters);

// T_world_cam: the vehicle level and heading along +x, then pitched and rolled about its own axes
// (FRD), the camera mounted by calibration.T_vehicle_camera, its centre `altitude_mm` above the
// seabed at the origin.
[[nodiscard]] Eigen::Isometry3d case_camera_pose(const CaseParameters& parameters,
                                                 const calibration::SensorCalibration& calibration);

// Render parameters: the simulator's defaults with the calibration's exposure and laser emission
// (as the survey runner renders) and the case's marine snow.
[[nodiscard]] sim::render::RenderParameters case_render_parameters(const CaseParameters& parameters,
                                                                   const calibration::SensorCalibration& calibration);

}  // namespace slv::envelope
