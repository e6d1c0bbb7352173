#pragma once
// The imager: speckle on the laser light, marine snow, shot/read/dark noise, quantisation.
#include <vector>

#include "slv/sim/render/frame_renderer.hpp"
#include "slv/random/deterministic_rng.hpp"

namespace slv::sim::render {

struct PixelBox {
    int min_u, max_u, min_v, max_v;  // inclusive; empty if min > max
};

// Marine snow: `count` particles, each a small soft blob of scattered ambient light (random image
// position, size 0.6-2.5 px sigma, 150-1500 electrons). A documented stand-in, not a physical model.
void add_marine_snow(std::vector<double>& electrons, int width, int height, const ImageModel& model, slv::random::DeterministicRng& rng);

// Multiplicative speckle, unit mean, standard deviation `contrast`, Gaussian-correlated with
// sigma `grain` px: white Gaussian noise blurred and renormalised to unit variance. Only inside `box`.
void apply_speckle(std::vector<double>& laser_electrons, int width, int height, const PixelBox& box, double contrast,
                   double grain_px, slv::random::DeterministicRng& rng);

// clean = round(expected / gain + black); noisy = (Poisson(laser * speckle + other) + N(0, read)) / gain
// + black, rounded; both clipped to [0, 255].
// laser_electrons is used as scratch (the speckle is applied in place after the clean image).
// `lit`: disjoint boxes that hold all the laser light (the speckle is drawn only there).
void form_images(RenderedFrame& frame, std::vector<double>& laser_electrons, const std::vector<double>& other_electrons,
                 int width, int height, const std::vector<PixelBox>& lit, const ImageModel& model, slv::random::DeterministicRng& rng);

}  // namespace slv::sim::render
