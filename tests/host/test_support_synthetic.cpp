// Tests of the synthetic stripe-frame generator in tests/support.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "synthetic_frame.hpp"

using namespace slv::test;

namespace {

// A noise-free, untextured frame whose stripes sweep all sub-pixel phases (slope).
SyntheticFrameParams clean_params(StripeSampling sampling, double sigma) {
    SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();
    p.ambient_texture_dn = 0.0;
    p.background_dn = 8.0;
    p.sampling = sampling;
    for (SyntheticStripe& s : p.stripes) {
        s.sigma_px = sigma;
        s.slope = 0.0123;
        s.amplitude_dn = 200.0;  // 8-bit rounding alone moves centroids by up to ~3 / amplitude px
    }
    return p;
}

struct Centroid {
    double v = 0.0;
    double mass = 0.0;
};

// Background-subtracted intensity centroid of rows [c - half, c + half] of column u.
template <typename ValueAt>
Centroid column_centroid(ValueAt value_at, int height, int u, double centre, int half, double background) {
    const int c = static_cast<int>(std::lround(centre));
    Centroid out;
    double moment = 0.0;
    for (int v = std::max(0, c - half); v <= std::min(height - 1, c + half); ++v) {
        const double w = value_at(u, v) - background;
        out.mass += w;
        moment += w * v;
    }
    out.v = moment / out.mass;
    return out;
}

std::size_t count_differences(const GrayImage& a, const GrayImage& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i] ? 1U : 0U;
    return n;
}

}  // namespace

TEST_CASE("Synthetic frames are deterministic in the seed", "[support][synthetic]") {
    SyntheticFrameParams p;
    p.marine_snow_count = 40;
    p.seed = 1234;
    const SyntheticFrame a = generate_synthetic_frame(p);
    const SyntheticFrame b = generate_synthetic_frame(p);
    REQUIRE(a.image.width == 1280);
    REQUIRE(a.image.height == 1024);
    CHECK(a.image == b.image);

    p.seed = 1235;
    const SyntheticFrame c = generate_synthetic_frame(p);
    CHECK(count_differences(a.image, c.image) > a.image.pixels.size() / 10);
    // The ground truth does not depend on the seed; the marine snow does.
    CHECK(a.stripes[0].columns[500].centre_v == c.stripes[0].columns[500].centre_v);
    CHECK(a.marine_snow[0].u != c.marine_snow[0].u);
}

TEST_CASE("Each noise component has its own random stream", "[support][synthetic]") {
    SyntheticFrameParams p;
    p.marine_snow_count = 30;
    const SyntheticFrame with_snow = generate_synthetic_frame(p);
    p.speckle_contrast = 0.0;
    const SyntheticFrame no_speckle = generate_synthetic_frame(p);
    // The same blobs with or without speckle.
    REQUIRE(no_speckle.marine_snow.size() == 30);
    CHECK(no_speckle.marine_snow[7].u == with_snow.marine_snow[7].u);
    CHECK(no_speckle.marine_snow[7].radius_px == with_snow.marine_snow[7].radius_px);
}

TEST_CASE("Noise-free stripe centroids match the ground truth", "[support][synthetic]") {
    for (const StripeSampling sampling : {StripeSampling::IntegratedOverPixel, StripeSampling::PointAtPixelCentre}) {
        for (const double sigma : {1.0, 1.5, 2.5}) {
            SyntheticFrameParams p = clean_params(sampling, sigma);
            p.keep_expected = true;
            const SyntheticFrame f = generate_synthetic_frame(p);
            const auto pixel = [&](int u, int v) { return static_cast<double>(f.image.at(u, v)); };
            const auto expected = [&](int u, int v) {
                return f.expected[static_cast<std::size_t>(v) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(u)];
            };
            double worst_quantised = 0.0;
            double worst_exact = 0.0;
            int checked = 0;
            for (const StripeTruth& stripe : f.stripes) {
                for (int u = 0; u < p.width; ++u) {
                    const StripeColumnTruth& col = stripe.columns[static_cast<std::size_t>(u)];
                    if (!col.drawn || col.peak_dn > 250.0) continue;
                    const int half = static_cast<int>(std::ceil(4.0 * sigma));
                    const Centroid q = column_centroid(pixel, p.height, u, col.centre_v, half, p.background_dn);
                    const Centroid e = column_centroid(expected, p.height, u, col.centre_v, 3 * half, p.background_dn);
                    worst_quantised = std::max(worst_quantised, std::abs(q.v - col.centre_v));
                    worst_exact = std::max(worst_exact, std::abs(e.v - col.centre_v));
                    ++checked;
                }
            }
            INFO("sampling " << static_cast<int>(sampling) << " sigma " << sigma);
            CHECK(checked == 2 * p.width);
            CHECK(worst_quantised < 0.02);
            CHECK(worst_exact < 1e-4);
        }
    }
}

TEST_CASE("Integrated sampling preserves the stripe's total intensity", "[support][synthetic]") {
    SyntheticFrameParams p = clean_params(StripeSampling::IntegratedOverPixel, 1.2);
    p.keep_expected = true;
    p.stripes[0].pipe.enabled = false;
    const SyntheticFrame f = generate_synthetic_frame(p);
    const auto expected = [&](int u, int v) {
        return f.expected[static_cast<std::size_t>(v) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(u)];
    };
    const double area = p.stripes[0].amplitude_dn * p.stripes[0].sigma_px * std::sqrt(2.0 * 3.141592653589793);
    const Centroid c = column_centroid(expected, p.height, 100, f.stripes[0].columns[100].centre_v, 20, p.background_dn);
    CHECK(c.mass == Approx(area).epsilon(1e-9));
}

TEST_CASE("Pipe ground truth: interval, jump, direction", "[support][synthetic]") {
    const SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();  // pipe on [383, 896], towards smaller v
    const SyntheticFrame f = generate_synthetic_frame(p);
    for (std::size_t k = 0; k < 2; ++k) {
        const StripeTruth& t = f.stripes[k];
        const SyntheticStripe& s = p.stripes[k];
        REQUIRE(t.pipe.has_value());
        CHECK(t.pipe->first_column == 383);
        CHECK(t.pipe->last_column == 896);
        CHECK(t.pipe->start_edge_in_image);
        CHECK(t.pipe->end_edge_in_image);
        CHECK(std::count_if(t.columns.begin(), t.columns.end(), [](const auto& c) { return c.on_pipe; }) == 514);
        CHECK_FALSE(t.columns[382].on_pipe);
        CHECK(t.columns[383].on_pipe);
        CHECK(t.columns[896].on_pipe);
        CHECK_FALSE(t.columns[897].on_pipe);
        // The jump at the edge is the edge step (plus the arc, which is zero at the edge).
        CHECK(t.columns[382].centre_v - t.columns[383].centre_v == Approx(s.pipe.edge_step_px));
        CHECK(t.columns[382].centre_v == Approx(s.v0));
        // The middle of the arc is the highest point.
        CHECK(t.columns[639].centre_v < t.columns[383].centre_v);
        CHECK(t.columns[640].centre_v == Approx(s.v0 - s.pipe.edge_step_px - s.pipe.arc_height_px).margin(0.01));
        // The stripe is really drawn there: the brightest row of the column is at the centre.
        for (const int u : {100, 383, 640, 896, 1200}) {
            int best = 0;
            for (int v = 0; v < p.height; ++v)
                if (f.image.at(u, v) > f.image.at(u, best) && std::abs(v - t.columns[static_cast<std::size_t>(u)].centre_v) < 40) best = v;
            CHECK(std::abs(best - t.columns[static_cast<std::size_t>(u)].centre_v) <= 1.5);
        }
    }

    SyntheticFrameParams down = p;
    down.stripes[1].pipe.direction = PipeDirection::TowardsLargerV;
    const SyntheticFrame g = generate_synthetic_frame(down);
    CHECK(g.stripes[1].columns[500].centre_v > down.stripes[1].v0);
}

TEST_CASE("Oblique pipe, pipe at the image edge, no pipe, no stripe", "[support][synthetic]") {
    SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();
    p.stripes[0].pipe.u_start = 300;
    p.stripes[0].pipe.u_end = 800;
    p.stripes[1].pipe.u_start = 450.5;  // yaw: the interval shifts between the stripes
    p.stripes[1].pipe.u_end = 950.5;
    const SyntheticFrame oblique = generate_synthetic_frame(p);
    CHECK(oblique.stripes[0].pipe->first_column == 300);
    CHECK(oblique.stripes[1].pipe->first_column == 451);
    CHECK(oblique.stripes[1].pipe->last_column == 950);

    p.stripes[0].pipe.u_start = -120;
    p.stripes[0].pipe.u_end = 200;
    p.stripes[1].pipe.u_start = 1100;
    p.stripes[1].pipe.u_end = 1500;
    const SyntheticFrame edge = generate_synthetic_frame(p);
    CHECK(edge.stripes[0].pipe->first_column == 0);
    CHECK_FALSE(edge.stripes[0].pipe->start_edge_in_image);
    CHECK(edge.stripes[0].pipe->end_edge_in_image);
    CHECK(edge.stripes[0].columns[0].on_pipe);
    CHECK(edge.stripes[1].pipe->last_column == 1279);
    CHECK(edge.stripes[1].pipe->start_edge_in_image);
    CHECK_FALSE(edge.stripes[1].pipe->end_edge_in_image);

    p.stripes[0].pipe.enabled = false;
    p.stripes[1].enabled = false;
    const SyntheticFrame bare = generate_synthetic_frame(p);
    CHECK_FALSE(bare.stripes[0].pipe.has_value());
    CHECK(std::none_of(bare.stripes[0].columns.begin(), bare.stripes[0].columns.end(), [](const auto& c) { return c.on_pipe; }));
    CHECK(bare.stripes[0].columns[700].centre_v == Approx(p.stripes[0].v0));
    CHECK(std::none_of(bare.stripes[1].columns.begin(), bare.stripes[1].columns.end(), [](const auto& c) { return c.drawn; }));
    // Nothing bright near the dropped stripe's row.
    int brightest = 0;
    for (int v = 600; v < 740; ++v)
        for (int u = 0; u < p.width; ++u) brightest = std::max(brightest, int{bare.image.at(u, v)});
    CHECK(brightest < 20);
}

TEST_CASE("Shadow gaps beside the pipe have no stripe", "[support][synthetic]") {
    SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();
    p.ambient_texture_dn = 0.0;
    p.stripes[0].pipe.shadow_before_px = 12;
    p.stripes[0].pipe.shadow_after_px = 5;
    const SyntheticFrame f = generate_synthetic_frame(p);
    const auto& cols = f.stripes[0].columns;
    CHECK_FALSE(cols[370].in_shadow);
    CHECK(cols[371].in_shadow);
    CHECK(cols[382].in_shadow);
    CHECK_FALSE(cols[383].in_shadow);
    CHECK(cols[901].in_shadow);
    CHECK_FALSE(cols[902].in_shadow);
    CHECK_FALSE(cols[375].drawn);
    for (const int u : {371, 382, 897, 901})
        for (int v = 250; v < 420; ++v) CHECK(f.image.at(u, v) == 8);
    CHECK(f.image.at(370, 350) > 100);
}

TEST_CASE("Saturation, speckle and marine snow", "[support][synthetic]") {
    SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();
    p.stripes[0].amplitude_dn = 400.0;
    const SyntheticFrame sat = generate_synthetic_frame(p);
    CHECK(sat.stripes[0].columns[100].peak_dn > 255.0);
    CHECK(sat.image.at(100, 350) == 255);

    // Speckle: the ratio to the speckle-free stripe has mean 1 and the requested contrast.
    SyntheticFrameParams q = SyntheticFrameParams{}.without_noise();
    q.ambient_texture_dn = 0.0;
    q.background_dn = 0.0;
    q.stripes[0].amplitude_dn = 100.0;  // far from 255 even with speckle
    q.stripes[0].pipe.enabled = false;
    q.stripes[0].sigma_px = 3.0;
    q.speckle_contrast = 0.25;
    for (const double grain : {0.0, 1.5}) {
        q.speckle_grain_px = grain;
        q.keep_expected = true;
        const SyntheticFrame f = generate_synthetic_frame(q);
        double sum = 0.0;
        double sum_sq = 0.0;
        int n = 0;
        for (int u = 0; u < q.width; ++u) {
            const double ratio = f.image.at(u, 350) / f.expected[350 * static_cast<std::size_t>(q.width) + static_cast<std::size_t>(u)];
            sum += ratio;
            sum_sq += ratio * ratio;
            ++n;
        }
        const double mean = sum / n;
        const double sd = std::sqrt(sum_sq / n - mean * mean);
        INFO("grain " << grain);
        CHECK(mean == Approx(1.0).margin(0.03));
        CHECK(sd == Approx(0.25).margin(0.04));
    }

    SyntheticFrameParams s = SyntheticFrameParams{}.without_noise();
    s.marine_snow_count = 25;
    s.marine_snow_peak_min_dn = 100.0;
    s.marine_snow_radius_min_px = 1.5;
    const SyntheticFrame snow = generate_synthetic_frame(s);
    REQUIRE(snow.marine_snow.size() == 25);
    for (const MarineSnowBlob& b : snow.marine_snow) {
        CHECK(b.radius_px >= s.marine_snow_radius_min_px);
        CHECK(b.radius_px <= s.marine_snow_radius_max_px);
        const int u = static_cast<int>(std::lround(b.u));
        const int v = static_cast<int>(std::lround(b.v));
        CHECK(snow.image.at(std::clamp(u, 0, s.width - 1), std::clamp(v, 0, s.height - 1)) > 40);
    }
}

TEST_CASE("Read and shot noise have the requested size", "[support][synthetic]") {
    SyntheticFrameParams p = SyntheticFrameParams{}.without_noise();
    p.stripes[0].enabled = false;
    p.stripes[1].enabled = false;
    p.ambient_texture_dn = 0.0;
    p.background_dn = 100.0;
    const auto measured_sd = [](const GrayImage& img) {
        const double mean = std::accumulate(img.pixels.begin(), img.pixels.end(), 0.0) / static_cast<double>(img.pixels.size());
        double ss = 0.0;
        for (const std::uint8_t x : img.pixels) ss += (x - mean) * (x - mean);
        return std::sqrt(ss / static_cast<double>(img.pixels.size()));
    };
    p.read_noise_dn = 3.0;
    const GrayImage read = generate_synthetic_frame(p).image;
    CHECK(measured_sd(read) == Approx(std::sqrt(9.0 + 1.0 / 12.0)).epsilon(0.02));  // plus quantisation

    p.read_noise_dn = 0.0;
    p.shot_noise_electrons_per_dn = 4.0;  // variance 100 / 4 DN^2
    const GrayImage shot = generate_synthetic_frame(p).image;
    CHECK(measured_sd(shot) == Approx(std::sqrt(25.0 + 1.0 / 12.0)).epsilon(0.02));
}

TEST_CASE("Small frames and parameter checks", "[support][synthetic]") {
    SyntheticFrameParams p;
    p.width = 320;
    p.height = 240;
    p.stripes[0].v0 = 60;
    p.stripes[1].v0 = 180;
    p.stripes[0].pipe.u_start = p.stripes[1].pipe.u_start = 100;
    p.stripes[0].pipe.u_end = p.stripes[1].pipe.u_end = 200;
    const SyntheticFrame f = generate_synthetic_frame(p);
    CHECK(f.image.width == 320);
    CHECK(f.image.pixels.size() == 320U * 240U);
    CHECK(f.stripes[0].columns.size() == 320);
    CHECK(f.expected.empty());

    SyntheticFrameParams bad;
    bad.width = 2000;
    CHECK_THROWS_AS(generate_synthetic_frame(bad), std::invalid_argument);
    bad = SyntheticFrameParams{};
    bad.stripes[1].sigma_px = 0.0;
    CHECK_THROWS_AS(generate_synthetic_frame(bad), std::invalid_argument);
    bad = SyntheticFrameParams{};
    bad.stripes[0].pipe.u_end = bad.stripes[0].pipe.u_start - 1;
    CHECK_THROWS_AS(generate_synthetic_frame(bad), std::invalid_argument);
}
