#pragma once
// A sweep: a name and a list of cases; a case: a scene (the simulator's scene JSON), the camera's
// pose and the render parameters, plus the parameters it was made from (for the records). The
// definitions of the sweeps are data (sweeps.cpp): which parameter runs over a grid, and the
// ranges the others are drawn from.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "slv/envelope/mounting.hpp"
#include "slv/sim/render/frame_renderer.hpp"

namespace slv::envelope {

enum class PipeShape {
    None,            // the seabed alone
    Straight,        // resting on the seabed, partly buried, or raised as set by the top height
    FreeSpan,        // straight and raised, sometimes on a support block in view
    RisingLeg,       // resting, then rising at an angle: the top height is that under the camera
    HorizontalBend,  // two legs in plan joined by a torus bend
    VerticalBend,    // resting, then bending upwards
};

// What the camera's height is measured from (vertically): the pipe's top, as the vehicle flies a
// survey, or the seabed, as the DVL measures its altitude.
enum class HeightReference { PipeTop, Seabed };

enum class Parameter {
    Height, Yaw, Lateral, Diameter, PipeTop, Burial, Roll, Pitch, Slope, BendPosition, BendAngle, MarineSnow,
};

[[nodiscard]] const char* describe(PipeShape shape);
[[nodiscard]] const char* describe(HeightReference reference);
[[nodiscard]] const char* describe(Parameter parameter);

struct Range {
    double lo = 0.0;
    double hi = 0.0;
};

// The ranges every case draws its parameters from, each uniformly (lo == hi: fixed). The swept
// parameter's value comes from the sweep's grid instead.
struct ParameterRanges {
    Range height_mm{400.0, 500.0};      // camera above the height reference
    // Above the pipe's top the camera is at least this many diameters (a large pipe is surveyed
    // from farther away, or it cannot fit in the image: the field is about 190 mm wide at 500 mm).
    double min_clearance_diameters = 3.0;
    Range yaw_deg{-10.0, 10.0};         // pipe heading from the vehicle's track, counter-clockwise from above
    // Pipe axis to starboard (+u), in units of (field half-width + pipe radius) at the axis' depth:
    // +-1 puts the pipe just outside the image.
    Range lateral{-0.2, 0.2};
    Range diameter_mm{50.0, 100.0};
    Range top_mm{0.0, 0.0};             // pipe top above the seabed; up to the diameter: resting on it
    Range burial{-0.5, -0.5};           // pipe axis below the seabed, in diameters (-0.5: resting on it)
    Range roll_deg{-3.0, 3.0};          // vehicle roll (FRD, starboard down positive)
    Range pitch_deg{-3.0, 3.0};         // vehicle pitch (nose up positive)
    Range slope_deg{0.0, 3.0};          // seabed normal tilted from vertical, towards a random azimuth
    Range bend_position_mm{-100.0, 100.0};  // bend vertex along the first leg from the camera's crossing
    Range bend_angle_deg{45.0, 45.0};   // turn at the bend (the sign of a horizontal bend is random)
    Range bend_radius{3.0, 8.0};        // bend radius in pipe radii
    Range rise_angle_deg{10.0, 25.0};   // rising leg
    Range marine_snow{0.0, 0.0};        // ImageModel::marine_snow_count
    double support_probability = 0.0;   // free span: a support block under the pipe near the stripes
    double attenuation_per_m = 0.2;     // the simulator's clear water
    double backscatter_per_m = 0.0;
};

struct SweepDefinition {
    const char* name = "";
    const char* description = "";
    PipeShape shape = PipeShape::Straight;
    HeightReference height_reference = HeightReference::PipeTop;
    Parameter swept = Parameter::Height;
    Range swept_range;  // a grid over it, both ends included (one frame: the middle)
    int frames = 48;    // per mounting at scale 1
    ParameterRanges ranges;
};

// The values of one case.
struct CaseParameters {
    PipeShape shape = PipeShape::Straight;
    double altitude_mm = 0.0;    // camera above the seabed below it, vertical
    double clearance_mm = 0.0;   // camera above the pipe's top, vertical (altitude - top)
    double yaw_deg = 0.0;
    double lateral_mm = 0.0;     // pipe axis to starboard of the camera where it crosses the track
    double diameter_mm = 0.0;
    double top_mm = 0.0;         // pipe top above the seabed at the crossing (< diameter: partly buried)
    double roll_deg = 0.0;
    double pitch_deg = 0.0;
    double slope_deg = 0.0;
    double slope_azimuth_deg = 0.0;
    double bend_position_mm = 0.0;
    double bend_angle_deg = 0.0;  // signed: positive turns counter-clockwise (horizontal) or up (vertical)
    double bend_radius_mm = 0.0;
    double rise_angle_deg = 0.0;
    bool support = false;          // a support block under the pipe ...
    double support_position_mm = 0.0;  // ... centred this far along the pipe from the crossing
    int marine_snow = 0;
    double attenuation_per_m = 0.2;
    double backscatter_per_m = 0.0;
    std::uint64_t seed = 1;      // seabed texture, marine snow and image noise
    double swept_value = 0.0;    // the grid value of the sweep's parameter
};

struct Case {
    CaseParameters parameters;
    nlohmann::json scene;             // docs/scene-format.md
    Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
    sim::render::RenderParameters render;
};

struct Sweep {
    std::string name;
    Mounting mounting = Mounting::Parallel;
    std::vector<Case> cases;
};

[[nodiscard]] nlohmann::json parameters_json(const CaseParameters& parameters);

}  // namespace slv::envelope
