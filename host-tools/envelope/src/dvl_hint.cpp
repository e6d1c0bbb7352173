#include "slv/envelope/dvl_hint.hpp"

#include <random>

namespace slv::envelope {

double simulated_dvl_hint_mm(const Eigen::Isometry3d& T_world_cam, const Eigen::Vector3d& seabed_normal, std::uint64_t seed,
                             const DvlErrorModel& model) {
    const Eigen::Vector3d n = seabed_normal.normalized();
    const Eigen::Vector3d axis = T_world_cam.linear().col(2);
    const double along = n.dot(axis);
    if (along >= 0.0) return 0.0;  // looking away from the seabed
    const double range = -n.dot(T_world_cam.translation()) / along;
    if (range <= 0.0) return 0.0;
    // Its own stream: the image noise and the parameters use the case seed otherwise.
    std::mt19937_64 rng(seed ^ 0xD71AB5EEDULL);
    std::normal_distribution<double> unit(0.0, 1.0);
    const double scale = 1.0 + model.scale_sigma * unit(rng);
    const double offset = model.offset_sigma_mm * unit(rng);
    return range * scale + offset;
}

}  // namespace slv::envelope
