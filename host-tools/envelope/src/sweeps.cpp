#include "slv/envelope/sweeps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slv/calibration/extraction_settings.hpp"
#include "slv/envelope/case_scene.hpp"
#include "slv/random/deterministic_rng.hpp"

namespace slv::envelope {
namespace {

// Altitudes of the envelope, clipped per mounting to where both stripes are in the image.
constexpr Range kAltitudes{250.0, 1000.0};

// The envelope of the product issue. Every sweep also draws the other parameters from the default
// ranges of ParameterRanges (a little yaw, offset, roll, pitch and slope, pipes of 50-100 mm), so
// that no sweep measures only the easiest straight-down case.
const std::vector<SweepDefinition> kSweeps = {
    {.name = "altitude", .description = "camera above the seabed over the depths where both stripes are in the image",
     .height_reference = HeightReference::Seabed, .swept = Parameter::Height, .swept_range = kAltitudes, .frames = 64, .ranges = {}},
    {.name = "yaw", .description = "pipe heading -30..30 deg from the track, with lateral offsets",
     .swept = Parameter::Yaw, .swept_range = {-30.0, 30.0}, .frames = 64, .ranges = {.lateral = {-0.5, 0.5}}},
    {.name = "lateral", .description = "pipe axis from beyond one image edge to beyond the other",
     .swept = Parameter::Lateral, .swept_range = {-1.1, 1.1}, .frames = 64, .ranges = {.yaw_deg = {-5.0, 5.0}}},
    {.name = "diameter", .description = "pipe diameter 40..200 mm",
     .swept = Parameter::Diameter, .swept_range = {40.0, 200.0}, .frames = 64, .ranges = {.yaw_deg = {-15.0, 15.0}}},
    {.name = "free-span", .description = "pipe top from resting to 300 mm above the seabed, some on a support block",
     .shape = PipeShape::FreeSpan, .swept = Parameter::PipeTop, .swept_range = {0.0, 300.0}, .frames = 48,
     .ranges = {.diameter_mm = {40.0, 160.0}, .support_probability = 0.3}},
    {.name = "rising-leg", .description = "pipe rising 10..25 deg from the seabed, its top under the camera up to 300 mm",
     .shape = PipeShape::RisingLeg, .swept = Parameter::PipeTop, .swept_range = {0.0, 300.0}, .frames = 48,
     .ranges = {.diameter_mm = {40.0, 160.0}}},
    {.name = "roll", .description = "vehicle roll -10..10 deg",
     .swept = Parameter::Roll, .swept_range = {-10.0, 10.0}, .frames = 48, .ranges = {}},
    {.name = "pitch", .description = "vehicle pitch -10..10 deg",
     .swept = Parameter::Pitch, .swept_range = {-10.0, 10.0}, .frames = 48, .ranges = {}},
    {.name = "slope", .description = "seabed (and the pipe on it) sloping 0..10 deg towards a random azimuth",
     .swept = Parameter::Slope, .swept_range = {0.0, 10.0}, .frames = 48, .ranges = {}},
    {.name = "bend-horizontal", .description = "45 deg bend in plan, its vertex -150..150 mm along the pipe from the view's centre",
     .shape = PipeShape::HorizontalBend, .swept = Parameter::BendPosition, .swept_range = {-150.0, 150.0}, .frames = 64, .ranges = {}},
    {.name = "bend-vertical", .description = "pipe bending up 5..30 deg from the seabed, the bend in view",
     .shape = PipeShape::VerticalBend, .swept = Parameter::BendAngle, .swept_range = {5.0, 30.0}, .frames = 48, .ranges = {}},
    {.name = "burial", .description = "pipe axis 0..0.4 D below the seabed",
     .swept = Parameter::Burial, .swept_range = {0.0, 0.4}, .frames = 48, .ranges = {.diameter_mm = {60.0, 160.0}}},
    {.name = "turbid", .description = "turbid water (c = 1.2 /m, backscatter 0.15 /m), camera 350..600 mm above the pipe",
     .swept = Parameter::Height, .swept_range = {350.0, 600.0}, .frames = 48,
     .ranges = {.attenuation_per_m = 1.2, .backscatter_per_m = 0.15}},
    {.name = "marine-snow", .description = "20..400 marine-snow blobs in the image",
     .swept = Parameter::MarineSnow, .swept_range = {20.0, 400.0}, .frames = 48, .ranges = {}},
    {.name = "no-pipe", .description = "the seabed alone at every altitude, rolled, pitched and sloping: never features",
     .shape = PipeShape::None, .height_reference = HeightReference::Seabed, .swept = Parameter::Height,
     .swept_range = kAltitudes, .frames = 48,
     .ranges = {.roll_deg = {-10.0, 10.0}, .pitch_deg = {-10.0, 10.0}, .slope_deg = {0.0, 10.0}}},
};

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t h = 0xCBF29CE484222325ULL;
    for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ULL;
    return h;
}

std::uint64_t case_seed(std::uint64_t seed, Mounting mounting, const std::string& sweep, int index) {
    std::uint64_t h = splitmix64(seed);
    h = splitmix64(h ^ (static_cast<std::uint64_t>(mounting) + 1));
    h = splitmix64(h ^ fnv1a(sweep));
    return splitmix64(h ^ static_cast<std::uint64_t>(index));
}

double draw(random::DeterministicRng& rng, const Range& r) { return r.lo == r.hi ? r.lo : rng.uniform(r.lo, r.hi); }

// What the mounting's calibration says about the geometry.
struct MountingGeometry {
    calibration::SensorCalibration calibration;
    calibration::DepthRange depths;  // both stripes in the image
};

MountingGeometry mounting_geometry(Mounting mounting) {
    MountingGeometry g{mounting_calibration(mounting), {}};
    const auto depths = calibration::visible_depth_range(g.calibration.geometry);
    if (!depths) {
        throw std::runtime_error(std::string("envelope: the ") + describe(mounting) +
                                 " calibration has no depth at which both stripes are in the image");
    }
    g.depths = *depths;
    return g;
}

CaseParameters draw_case(const SweepDefinition& d, const MountingGeometry& g, double t, std::uint64_t seed) {
    random::DeterministicRng rng(seed);
    const ParameterRanges& r = d.ranges;
    CaseParameters p;
    p.shape = d.shape;
    p.seed = seed;
    // Every draw happens in this order whatever is swept, so the streams stay comparable.
    double height = draw(rng, r.height_mm);
    p.yaw_deg = draw(rng, r.yaw_deg);
    double lateral = draw(rng, r.lateral);
    p.diameter_mm = draw(rng, r.diameter_mm);
    double top = draw(rng, r.top_mm);
    double burial = draw(rng, r.burial);
    p.roll_deg = draw(rng, r.roll_deg);
    p.pitch_deg = draw(rng, r.pitch_deg);
    p.slope_deg = draw(rng, r.slope_deg);
    p.slope_azimuth_deg = rng.uniform(0.0, 360.0);
    p.bend_position_mm = draw(rng, r.bend_position_mm);
    p.bend_angle_deg = draw(rng, r.bend_angle_deg);
    const bool turn_clockwise = rng.uniform() < 0.5;
    const double bend_radius = draw(rng, r.bend_radius);
    p.rise_angle_deg = draw(rng, r.rise_angle_deg);
    double snow = draw(rng, r.marine_snow);
    p.support = rng.uniform() < r.support_probability;
    p.support_position_mm = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(40.0, 120.0);
    p.attenuation_per_m = r.attenuation_per_m;
    p.backscatter_per_m = r.backscatter_per_m;

    // The swept parameter from the grid: a camera height above the seabed within the depths where
    // both stripes are in the image; a pipe top from resting (the pipe's diameter) up.
    const auto lerp = [t](double lo, double hi) { return lo + (hi - lo) * t; };
    Range swept = d.swept_range;
    if (d.swept == Parameter::Height && d.height_reference == HeightReference::Seabed) {
        swept = {std::max(swept.lo, g.depths.min_mm), std::min(swept.hi, g.depths.max_mm)};
    }
    if (d.swept == Parameter::PipeTop) swept.lo = std::max(swept.lo, p.diameter_mm);
    const double value = lerp(swept.lo, swept.hi);
    p.swept_value = value;
    switch (d.swept) {
        case Parameter::Height: height = value; break;
        case Parameter::Yaw: p.yaw_deg = value; break;
        case Parameter::Lateral: lateral = value; break;
        case Parameter::Diameter: p.diameter_mm = value; break;
        case Parameter::PipeTop: top = value; break;
        case Parameter::Burial: burial = value; break;
        case Parameter::Roll: p.roll_deg = value; break;
        case Parameter::Pitch: p.pitch_deg = value; break;
        case Parameter::Slope: p.slope_deg = value; break;
        case Parameter::BendPosition: p.bend_position_mm = value; break;
        case Parameter::BendAngle: p.bend_angle_deg = value; break;
        case Parameter::MarineSnow: snow = value; break;
    }

    const double radius = 0.5 * p.diameter_mm;
    if (d.shape == PipeShape::None) {
        p.top_mm = 0.0;
        p.diameter_mm = 0.0;
    } else {
        // Raised by top_mm, but never lower than the burial leaves it (resting: the diameter).
        p.top_mm = std::max(top, radius - burial * p.diameter_mm);
    }
    if (d.height_reference == HeightReference::Seabed) {
        p.altitude_mm = height;
        p.clearance_mm = height - p.top_mm;
    } else {
        p.clearance_mm = std::max(height, r.min_clearance_diameters * p.diameter_mm);
        p.altitude_mm = p.clearance_mm + p.top_mm;
    }
    p.lateral_mm = lateral * (field_half_width_mm(g.calibration.geometry, p.clearance_mm + radius) + radius);
    if (d.shape == PipeShape::HorizontalBend && turn_clockwise) p.bend_angle_deg = -p.bend_angle_deg;
    if (d.shape != PipeShape::HorizontalBend && d.shape != PipeShape::VerticalBend) p.bend_angle_deg = 0.0;
    p.bend_radius_mm = bend_radius * radius;
    p.marine_snow = static_cast<int>(std::lround(snow));
    return p;
}

}  // namespace

const std::vector<SweepDefinition>& sweep_definitions() { return kSweeps; }

const SweepDefinition* find_sweep(const std::string& name) {
    for (const auto& d : kSweeps)
        if (name == d.name) return &d;
    return nullptr;
}

int sweep_frames(const SweepDefinition& definition, const SweepOptions& options) {
    if (options.frames_per_sweep > 0) return options.frames_per_sweep;
    return std::max(1, static_cast<int>(std::lround(definition.frames * options.scale)));
}

Sweep build_sweep(const SweepDefinition& definition, Mounting mounting, const SweepOptions& options) {
    const MountingGeometry geometry = mounting_geometry(mounting);
    Sweep sweep{definition.name, mounting, {}};
    const int frames = sweep_frames(definition, options);
    for (int i = 0; i < frames; ++i) {
        const double t = frames == 1 ? 0.5 : static_cast<double>(i) / (frames - 1);
        Case c;
        c.parameters = draw_case(definition, geometry, t, case_seed(options.seed, mounting, definition.name, i));
        c.scene = case_scene_json(c.parameters);
        c.T_world_cam = case_camera_pose(c.parameters, geometry.calibration);
        c.render = case_render_parameters(c.parameters, geometry.calibration);
        sweep.cases.push_back(std::move(c));
    }
    return sweep;
}

}  // namespace slv::envelope
