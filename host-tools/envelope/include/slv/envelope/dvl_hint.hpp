#pragma once
// The DVL's altitude as the extraction's optional hint. The renderer draws no DVL, so it is
// modelled here: the camera-to-seabed distance along the optical axis (what the SDK derives from
// the DVL's altitude, its mounting and the attitude) with a DVL's errors, a scale error and an
// offset, Gaussian and seeded by the case. It stands for a sensor reading, as the rendered image
// does; it is the only thing of the truth the extraction sees, and only when asked for.
#include <cstdint>

#include <Eigen/Geometry>

namespace slv::envelope {

struct DvlErrorModel {
    double scale_sigma = 0.02;     // 2 % of the range (a DVL near its minimum altitude, beams part on the pipe)
    double offset_sigma_mm = 10.0;
};

// Distance along the camera's +z from the camera to the seabed plane through the world origin
// with the given normal, with the model's errors drawn from `seed`. Empty-valued (<= 0) if the
// optical axis does not meet the plane in front of the camera.
[[nodiscard]] double simulated_dvl_hint_mm(const Eigen::Isometry3d& T_world_cam, const Eigen::Vector3d& seabed_normal,
                                           std::uint64_t seed, const DvlErrorModel& model = {});

}  // namespace slv::envelope
