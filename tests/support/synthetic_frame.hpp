#pragma once
// A generator of synthetic two-stripe frames with exact ground truth, for tests of the stripe
// extraction. A test aid, not a physical simulator: each stripe is a Gaussian cross profile in v
// whose centre row is a straight seabed line, displaced on a column interval by a pipe-shaped
// offset; noise and clutter are simple statistical models.
//
// Ground truth. For an integer column u the stripe's centre row is
//     c(u) = v0 + slope * u + s * offset(u),   s = -1 (TowardsSmallerV) or +1 (TowardsLargerV),
//     offset(u) = edge_step + arc_height * sqrt(1 - ((u - uc) / r)^2) on the pipe, 0 elsewhere,
// with uc, r the middle and half length of [u_start, u_end]. A column is on the pipe iff
// u_start <= u <= u_end. The stripe is constant across a column (no blur along u), and its cross
// profile is A * exp(-(t - c)^2 / (2 sigma^2)) in the continuous row coordinate t (integer t = pixel
// centre), either point-sampled at the pixel centres or averaged over each pixel's extent
// [v - 0.5, v + 0.5]. c(u) is the mean of that continuous Gaussian. The intensity centroid of a
// complete, unquantised column equals c(u) up to an aliasing error that is below 3e-5 px
// (point-sampled) / 1e-6 px (integrated) for sigma >= 0.8, but 0.02 / 0.002 px at sigma = 0.5.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "pgm.hpp"

namespace slv::test {

enum class PipeDirection { TowardsSmallerV, TowardsLargerV };
enum class StripeSampling { PointAtPixelCentre, IntegratedOverPixel };

struct SyntheticPipe {
    bool enabled = true;
    double u_start = 383.0;  // columns may lie outside [0, width) to put the pipe at the image edge
    double u_end = 896.0;
    double edge_step_px = 15.0;   // the stripe's jump at both edges of the pipe
    double arc_height_px = 15.0;  // the circular arc's extra offset at the middle
    PipeDirection direction = PipeDirection::TowardsSmallerV;
    double shadow_before_px = 0.0;  // columns in [u_start - shadow_before, u_start) get no stripe
    double shadow_after_px = 0.0;   // columns in (u_end, u_end + shadow_after] get no stripe
    double amplitude_scale = 1.0;   // the stripe's peak on the pipe relative to the seabed's
};

struct SyntheticStripe {
    bool enabled = true;
    double v0 = 350.0;     // the seabed line's row at u = 0
    double slope = 0.0;    // dv/du of the seabed line (a small roll)
    double sigma_px = 1.5;
    double amplitude_dn = 150.0;  // peak of the continuous profile, added to the background
    SyntheticPipe pipe;   // oblique pipe (yaw): give the two stripes different intervals
};

// Stripe 0 near v = 350 and stripe 1 near v = 670, both crossing a pipe on [383, 896] raised
// towards smaller v, roughly like the reference frame pb_straight_pipe_parallel.
[[nodiscard]] std::array<SyntheticStripe, 2> default_synthetic_stripes();

struct SyntheticFrameParams {
    int width = 1280;   // 1 .. 1280
    int height = 1024;  // 1 .. 1024
    double background_dn = 8.0;
    double ambient_texture_dn = 3.0;        // amplitude of a smooth value-noise texture around the background
    double ambient_texture_cell_px = 48.0;  // coarse lattice spacing (a second octave at a quarter of it)
    std::array<SyntheticStripe, 2> stripes = default_synthetic_stripes();
    StripeSampling sampling = StripeSampling::IntegratedOverPixel;

    double read_noise_dn = 0.2;                 // Gaussian, standard deviation
    double shot_noise_electrons_per_dn = 40.0;  // Poisson on value * this; 0 disables
    double speckle_contrast = 0.25;             // std/mean of a log-normal factor on laser light; 0 disables
    double speckle_grain_px = 0.8;              // Gaussian correlation sigma of the speckle; 0 = per pixel
    int marine_snow_count = 0;                  // small bright blobs at uniform random positions
    double marine_snow_radius_min_px = 1.0;
    double marine_snow_radius_max_px = 3.0;
    double marine_snow_peak_min_dn = 40.0;
    double marine_snow_peak_max_dn = 200.0;

    std::uint64_t seed = 1;
    bool keep_expected = false;  // also return the noise-free values before quantisation

    // A copy with read, shot, speckle and marine-snow noise off (texture and sampling unchanged).
    [[nodiscard]] SyntheticFrameParams without_noise() const;
};

struct StripeColumnTruth {
    double centre_v = 0.0;   // c(u); defined even where the stripe is not drawn
    bool drawn = false;      // stripe enabled, column not in a shadow gap, centre within the image rows
    bool on_pipe = false;    // pipe enabled and u_start <= u <= u_end
    bool in_shadow = false;  // in a shadow gap beside the pipe
    double peak_dn = 0.0;    // noise-free value of the brightest stripe pixel in the column (background included)
};

struct PipeTruth {
    double u_start = 0.0;  // as specified, possibly outside the image
    double u_end = 0.0;
    int first_column = -1;  // first / last integer column on the pipe inside the image; -1 if none
    int last_column = -1;
    bool start_edge_in_image = false;  // the jump at u_start is between two image columns
    bool end_edge_in_image = false;
};

struct StripeTruth {
    bool enabled = false;
    std::vector<StripeColumnTruth> columns;  // one per image column
    std::optional<PipeTruth> pipe;           // if the stripe has a pipe
};

struct MarineSnowBlob {
    double u = 0.0;  // centre, pixel coordinates
    double v = 0.0;
    double radius_px = 0.0;  // value = peak * (1 - (d / radius)^2)^2 for d < radius
    double peak_dn = 0.0;
};

struct SyntheticFrame {
    GrayImage image;
    std::array<StripeTruth, 2> stripes;
    std::vector<MarineSnowBlob> marine_snow;
    std::vector<double> expected;  // width * height noise-free values, only if keep_expected
};

// The stripe's centre row c(u) at column u (see the top of this file).
[[nodiscard]] double stripe_centre_v(const SyntheticStripe& stripe, double u);
// Whether column u is on the stripe's pipe.
[[nodiscard]] bool is_on_pipe(const SyntheticStripe& stripe, double u);

// Renders a frame. Deterministic: the same parameters give the same bytes with any standard library.
// Throws std::invalid_argument on out-of-range parameters.
[[nodiscard]] SyntheticFrame generate_synthetic_frame(const SyntheticFrameParams& params);

}  // namespace slv::test
