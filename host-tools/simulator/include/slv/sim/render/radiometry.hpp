#pragma once
// Radiometric factors shared by the laser, ambient and backscatter terms.
#include <algorithm>
#include <cmath>

#include "slv/optics/sensor_geometry.hpp"

namespace slv::sim::render {

// Unpolarised Fresnel transmittance from index n1 into n2 at incidence cosine cos_in.
inline double fresnel_transmittance(double n1, double n2, double cos_in) {
    const double sin_out = n1 / n2 * std::sqrt(std::max(0.0, 1.0 - cos_in * cos_in));
    if (sin_out >= 1.0) return 0.0;
    const double cos_out = std::sqrt(1.0 - sin_out * sin_out);
    const double rs = (n1 * cos_in - n2 * cos_out) / (n1 * cos_in + n2 * cos_out);
    const double rp = (n1 * cos_out - n2 * cos_in) / (n1 * cos_out + n2 * cos_in);
    return 1.0 - 0.5 * (rs * rs + rp * rp);
}

// Transmittance of the port (air-glass and glass-water) for a ray with air-side cosine cos_air to
// the port normal; the same both ways (reciprocity).
inline double port_transmittance(const slv::optics::FlatPort& port, double cos_air) {
    const double sin_glass = port.n_air / port.n_glass * std::sqrt(std::max(0.0, 1.0 - cos_air * cos_air));
    const double cos_glass = std::sqrt(std::max(0.0, 1.0 - sin_glass * sin_glass));
    return fresnel_transmittance(port.n_air, port.n_glass, cos_air) *
           fresnel_transmittance(port.n_glass, port.n_water, cos_glass);
}

inline double photon_energy_J(double wavelength_nm) { return 6.62607015e-34 * 299792458.0 / (wavelength_nm * 1e-9); }

inline double beer_lambert(double attenuation_per_m, double path_mm) { return std::exp(-attenuation_per_m * path_mm * 1e-3); }

}  // namespace slv::sim::render
