#include "synthetic_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "slv/random/deterministic_rng.hpp"

namespace slv::test {

std::array<SyntheticStripe, 2> default_synthetic_stripes() {
    std::array<SyntheticStripe, 2> stripes{};
    stripes[0].v0 = 350.0;
    stripes[0].pipe.edge_step_px = 20.0;
    stripes[0].pipe.arc_height_px = 20.0;
    stripes[1].v0 = 670.0;
    stripes[1].pipe.edge_step_px = 15.0;
    stripes[1].pipe.arc_height_px = 15.0;
    return stripes;
}

SyntheticFrameParams SyntheticFrameParams::without_noise() const {
    SyntheticFrameParams p = *this;
    p.read_noise_dn = 0.0;
    p.shot_noise_electrons_per_dn = 0.0;
    p.speckle_contrast = 0.0;
    p.marine_snow_count = 0;
    return p;
}

double stripe_centre_v(const SyntheticStripe& stripe, double u) {
    double v = stripe.v0 + stripe.slope * u;
    const SyntheticPipe& pipe = stripe.pipe;
    if (!is_on_pipe(stripe, u)) return v;
    const double half = 0.5 * (pipe.u_end - pipe.u_start);
    const double mid = 0.5 * (pipe.u_end + pipe.u_start);
    const double x = half > 0.0 ? (u - mid) / half : 0.0;
    const double offset = pipe.edge_step_px + pipe.arc_height_px * std::sqrt(std::max(0.0, 1.0 - x * x));
    return pipe.direction == PipeDirection::TowardsSmallerV ? v - offset : v + offset;
}

bool is_on_pipe(const SyntheticStripe& stripe, double u) {
    return stripe.pipe.enabled && u >= stripe.pipe.u_start && u <= stripe.pipe.u_end;
}

namespace {

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("SyntheticFrameParams: " + what);
}

void validate(const SyntheticFrameParams& p) {
    require(p.width >= 1 && p.width <= 1280, "width must be in 1 .. 1280");
    require(p.height >= 1 && p.height <= 1024, "height must be in 1 .. 1024");
    require(p.ambient_texture_cell_px >= 1.0 || p.ambient_texture_dn == 0.0, "ambient_texture_cell_px must be >= 1");
    require(p.read_noise_dn >= 0.0, "read_noise_dn must be >= 0");
    require(p.shot_noise_electrons_per_dn >= 0.0, "shot_noise_electrons_per_dn must be >= 0");
    require(p.speckle_contrast >= 0.0, "speckle_contrast must be >= 0");
    require(p.speckle_grain_px >= 0.0 && p.speckle_grain_px <= 20.0, "speckle_grain_px must be in 0 .. 20");
    require(p.marine_snow_count >= 0, "marine_snow_count must be >= 0");
    require(p.marine_snow_radius_min_px > 0.0 && p.marine_snow_radius_min_px <= p.marine_snow_radius_max_px,
            "marine snow radii must satisfy 0 < min <= max");
    require(p.marine_snow_peak_min_dn <= p.marine_snow_peak_max_dn, "marine snow peaks must satisfy min <= max");
    for (const SyntheticStripe& s : p.stripes) {
        require(s.sigma_px > 0.0, "stripe sigma_px must be > 0");
        require(!s.pipe.enabled || s.pipe.u_start <= s.pipe.u_end, "pipe u_start must be <= u_end");
        require(s.pipe.shadow_before_px >= 0.0 && s.pipe.shadow_after_px >= 0.0, "shadow gaps must be >= 0");
    }
}

// Independent streams per noise component, so switching one off leaves the others unchanged.
enum class Stream : std::uint64_t { Texture = 1, MarineSnow, Speckle, Shot, Read };

std::uint64_t stream_seed(std::uint64_t seed, Stream stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(stream);  // splitmix64
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

std::size_t to_size(int i) { return static_cast<std::size_t>(i); }

// Value noise: uniform lattice values in [-1, 1], smoothstep-bilinear in between.
class ValueNoise {
public:
    ValueNoise(slv::random::DeterministicRng& rng, int width, int height, double cell)
        : cell_(cell), nx_(static_cast<int>(std::ceil(width / cell)) + 2),
          ny_(static_cast<int>(std::ceil(height / cell)) + 2), lattice_(to_size(nx_) * to_size(ny_)) {
        for (double& x : lattice_) x = rng.uniform(-1.0, 1.0);
    }
    [[nodiscard]] double at(double u, double v) const {
        const double x = (u + 0.5) / cell_;
        const double y = (v + 0.5) / cell_;
        const int i = std::clamp(static_cast<int>(std::floor(x)), 0, nx_ - 2);
        const int j = std::clamp(static_cast<int>(std::floor(y)), 0, ny_ - 2);
        const double fx = smooth(x - i);
        const double fy = smooth(y - j);
        const double top = lerp(node(i, j), node(i + 1, j), fx);
        const double bottom = lerp(node(i, j + 1), node(i + 1, j + 1), fx);
        return lerp(top, bottom, fy);
    }

private:
    static double smooth(double t) { return t * t * (3.0 - 2.0 * t); }
    static double lerp(double a, double b, double t) { return a + (b - a) * t; }
    [[nodiscard]] double node(int i, int j) const { return lattice_[to_size(j) * to_size(nx_) + to_size(i)]; }
    double cell_;
    int nx_;
    int ny_;
    std::vector<double> lattice_;
};

std::vector<double> render_background(const SyntheticFrameParams& p) {
    const std::size_t w = to_size(p.width);
    std::vector<double> bg(w * to_size(p.height), p.background_dn);
    if (p.ambient_texture_dn == 0.0) return bg;
    slv::random::DeterministicRng rng(stream_seed(p.seed, Stream::Texture));
    const ValueNoise coarse(rng, p.width, p.height, p.ambient_texture_cell_px);
    const ValueNoise fine(rng, p.width, p.height, std::max(1.0, p.ambient_texture_cell_px / 4.0));
    for (int v = 0; v < p.height; ++v)
        for (int u = 0; u < p.width; ++u)
            bg[to_size(v) * w + to_size(u)] +=
                p.ambient_texture_dn * (0.7 * coarse.at(u, v) + 0.3 * fine.at(u, v));
    return bg;
}

// The stripe's contribution at pixel row v of a column whose centre row is c.
double profile_value(StripeSampling sampling, double amplitude, double sigma, double c, int v) {
    if (sampling == StripeSampling::PointAtPixelCentre) {
        const double d = (v - c) / sigma;
        return amplitude * std::exp(-0.5 * d * d);
    }
    // Mean of the continuous profile over [v - 0.5, v + 0.5].
    const double k = 1.0 / (std::sqrt(2.0) * sigma);
    const double integral = sigma * std::sqrt(std::numbers::pi / 2.0) * (std::erf((v + 0.5 - c) * k) - std::erf((v - 0.5 - c) * k));
    return amplitude * integral;
}

PipeTruth pipe_truth(const SyntheticPipe& pipe, int width) {
    PipeTruth t;
    t.u_start = pipe.u_start;
    t.u_end = pipe.u_end;
    const double first = std::max(0.0, std::ceil(pipe.u_start));
    const double last = std::min(static_cast<double>(width - 1), std::floor(pipe.u_end));
    if (first <= last) {
        t.first_column = static_cast<int>(first);
        t.last_column = static_cast<int>(last);
        t.start_edge_in_image = t.first_column >= 1;
        t.end_edge_in_image = t.last_column <= width - 2;
    }
    return t;
}

// Adds one stripe to `laser` and returns its ground truth.
StripeTruth render_stripe(const SyntheticFrameParams& p, const SyntheticStripe& s, const std::vector<double>& bg,
                          std::vector<double>& laser) {
    StripeTruth truth;
    truth.enabled = s.enabled;
    truth.columns.resize(to_size(p.width));
    if (s.pipe.enabled) truth.pipe = pipe_truth(s.pipe, p.width);
    const std::size_t w = to_size(p.width);
    // Beyond 8 sigma the profile is below 1e-14 of its peak.
    const int half_window = static_cast<int>(std::ceil(8.0 * s.sigma_px)) + 1;
    for (int u = 0; u < p.width; ++u) {
        StripeColumnTruth& col = truth.columns[to_size(u)];
        col.centre_v = stripe_centre_v(s, u);
        col.on_pipe = is_on_pipe(s, u);
        col.in_shadow = s.pipe.enabled && ((u >= s.pipe.u_start - s.pipe.shadow_before_px && u < s.pipe.u_start) ||
                                           (u > s.pipe.u_end && u <= s.pipe.u_end + s.pipe.shadow_after_px));
        if (!s.enabled || col.in_shadow) continue;
        col.drawn = col.centre_v >= -0.5 && col.centre_v <= p.height - 0.5;
        const double amplitude = s.amplitude_dn * (col.on_pipe ? s.pipe.amplitude_scale : 1.0);
        const int centre_row = static_cast<int>(std::floor(col.centre_v + 0.5));
        const int v_lo = std::max(0, centre_row - half_window);
        const int v_hi = std::min(p.height - 1, centre_row + half_window);
        for (int v = v_lo; v <= v_hi; ++v) {
            const std::size_t i = to_size(v) * w + to_size(u);
            const double value = profile_value(p.sampling, amplitude, s.sigma_px, col.centre_v, v);
            laser[i] += value;
            col.peak_dn = std::max(col.peak_dn, bg[i] + value);
        }
    }
    return truth;
}

std::vector<MarineSnowBlob> place_marine_snow(const SyntheticFrameParams& p) {
    slv::random::DeterministicRng rng(stream_seed(p.seed, Stream::MarineSnow));
    std::vector<MarineSnowBlob> blobs(to_size(p.marine_snow_count));
    for (MarineSnowBlob& b : blobs) {
        b.u = rng.uniform(-0.5, p.width - 0.5);
        b.v = rng.uniform(-0.5, p.height - 0.5);
        b.radius_px = rng.uniform(p.marine_snow_radius_min_px, p.marine_snow_radius_max_px);
        b.peak_dn = rng.uniform(p.marine_snow_peak_min_dn, p.marine_snow_peak_max_dn);
    }
    return blobs;
}

void add_marine_snow(const SyntheticFrameParams& p, const std::vector<MarineSnowBlob>& blobs, std::vector<double>& image) {
    const std::size_t w = to_size(p.width);
    for (const MarineSnowBlob& b : blobs) {
        const int u_lo = std::max(0, static_cast<int>(std::floor(b.u - b.radius_px)));
        const int u_hi = std::min(p.width - 1, static_cast<int>(std::ceil(b.u + b.radius_px)));
        const int v_lo = std::max(0, static_cast<int>(std::floor(b.v - b.radius_px)));
        const int v_hi = std::min(p.height - 1, static_cast<int>(std::ceil(b.v + b.radius_px)));
        for (int v = v_lo; v <= v_hi; ++v)
            for (int u = u_lo; u <= u_hi; ++u) {
                const double d2 = ((u - b.u) * (u - b.u) + (v - b.v) * (v - b.v)) / (b.radius_px * b.radius_px);
                if (d2 < 1.0) image[to_size(v) * w + to_size(u)] += b.peak_dn * (1.0 - d2) * (1.0 - d2);
            }
    }
}

// A unit-variance Gaussian field, white or blurred by a Gaussian of sigma `grain` (with the kernel
// scaled so that the variance stays 1; drawn on a padded field so the borders are not special).
std::vector<double> gaussian_field(slv::random::DeterministicRng& rng, int width, int height, double grain) {
    const std::size_t w = to_size(width);
    const std::size_t h = to_size(height);
    if (grain == 0.0) {
        std::vector<double> field(w * h);
        for (double& x : field) x = rng.gaussian();
        return field;
    }
    const int r = static_cast<int>(std::ceil(3.0 * grain));
    std::vector<double> kernel(to_size(2 * r + 1));
    double sum_sq = 0.0;
    for (int i = -r; i <= r; ++i) {
        const double k = std::exp(-0.5 * (i * i) / (grain * grain));
        kernel[to_size(i + r)] = k;
        sum_sq += k * k;
    }
    for (double& k : kernel) k /= std::sqrt(sum_sq);

    const std::size_t pw = w + to_size(2 * r);
    const std::size_t ph = h + to_size(2 * r);
    std::vector<double> white(pw * ph);
    for (double& x : white) x = rng.gaussian();
    std::vector<double> rows(w * ph);  // blurred along u
    for (std::size_t y = 0; y < ph; ++y)
        for (std::size_t x = 0; x < w; ++x) {
            double acc = 0.0;
            for (std::size_t k = 0; k < kernel.size(); ++k) acc += kernel[k] * white[y * pw + x + k];
            rows[y * w + x] = acc;
        }
    std::vector<double> field(w * h);
    for (std::size_t y = 0; y < h; ++y)
        for (std::size_t x = 0; x < w; ++x) {
            double acc = 0.0;
            for (std::size_t k = 0; k < kernel.size(); ++k) acc += kernel[k] * rows[(y + k) * w + x];
            field[y * w + x] = acc;
        }
    return field;
}

// Log-normal speckle factor with mean 1 and std/mean = contrast.
void apply_speckle(const SyntheticFrameParams& p, std::vector<double>& laser) {
    slv::random::DeterministicRng rng(stream_seed(p.seed, Stream::Speckle));
    const std::vector<double> field = gaussian_field(rng, p.width, p.height, p.speckle_grain_px);
    const double s = std::sqrt(std::log(1.0 + p.speckle_contrast * p.speckle_contrast));
    for (std::size_t i = 0; i < laser.size(); ++i)
        if (laser[i] != 0.0) laser[i] *= std::exp(s * field[i] - 0.5 * s * s);
}

}  // namespace

SyntheticFrame generate_synthetic_frame(const SyntheticFrameParams& p) {
    validate(p);
    SyntheticFrame frame;
    const std::vector<double> bg = render_background(p);
    std::vector<double> laser(bg.size(), 0.0);
    for (std::size_t k = 0; k < p.stripes.size(); ++k) frame.stripes[k] = render_stripe(p, p.stripes[k], bg, laser);

    std::vector<double> snow(bg.size(), 0.0);
    frame.marine_snow = place_marine_snow(p);
    add_marine_snow(p, frame.marine_snow, snow);

    if (p.keep_expected) {
        frame.expected.resize(bg.size());
        for (std::size_t i = 0; i < bg.size(); ++i) frame.expected[i] = bg[i] + laser[i] + snow[i];
    }
    if (p.speckle_contrast > 0.0) apply_speckle(p, laser);

    slv::random::DeterministicRng shot_rng(stream_seed(p.seed, Stream::Shot));
    slv::random::DeterministicRng read_rng(stream_seed(p.seed, Stream::Read));
    const double gain = p.shot_noise_electrons_per_dn;
    frame.image = GrayImage(p.width, p.height);
    for (std::size_t i = 0; i < bg.size(); ++i) {
        double value = bg[i] + laser[i] + snow[i];
        if (gain > 0.0) value = shot_rng.poisson(std::max(0.0, value) * gain) / gain;
        if (p.read_noise_dn > 0.0) value += p.read_noise_dn * read_rng.gaussian();
        frame.image.pixels[i] = static_cast<std::uint8_t>(std::floor(std::clamp(value, 0.0, 255.0) + 0.5));
    }
    return frame;
}

}  // namespace slv::test
