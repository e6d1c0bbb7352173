#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

const char* describe(PipeShape shape) {
    switch (shape) {
        case PipeShape::None: return "no pipe";
        case PipeShape::Straight: return "straight";
        case PipeShape::FreeSpan: return "free span";
        case PipeShape::RisingLeg: return "rising leg";
        case PipeShape::HorizontalBend: return "horizontal bend";
        case PipeShape::VerticalBend: return "vertical bend";
    }
    return "unknown";
}

const char* describe(HeightReference reference) {
    switch (reference) {
        case HeightReference::PipeTop: return "camera above the pipe's top";
        case HeightReference::Seabed: return "camera above the seabed";
    }
    return "unknown";
}

const char* describe(Parameter parameter) {
    switch (parameter) {
        case Parameter::Height: return "height_mm";
        case Parameter::Yaw: return "yaw_deg";
        case Parameter::Lateral: return "lateral (half fields)";
        case Parameter::Diameter: return "diameter_mm";
        case Parameter::PipeTop: return "top_mm";
        case Parameter::Burial: return "burial (diameters)";
        case Parameter::Roll: return "roll_deg";
        case Parameter::Pitch: return "pitch_deg";
        case Parameter::Slope: return "slope_deg";
        case Parameter::BendPosition: return "bend_position_mm";
        case Parameter::BendAngle: return "bend_angle_deg";
        case Parameter::MarineSnow: return "marine_snow";
    }
    return "unknown";
}

nlohmann::json parameters_json(const CaseParameters& p) {
    return {{"shape", describe(p.shape)},
            {"altitude_mm", p.altitude_mm},
            {"clearance_mm", p.clearance_mm},
            {"yaw_deg", p.yaw_deg},
            {"lateral_mm", p.lateral_mm},
            {"diameter_mm", p.diameter_mm},
            {"top_mm", p.top_mm},
            {"roll_deg", p.roll_deg},
            {"pitch_deg", p.pitch_deg},
            {"slope_deg", p.slope_deg},
            {"slope_azimuth_deg", p.slope_azimuth_deg},
            {"bend_position_mm", p.bend_position_mm},
            {"bend_angle_deg", p.bend_angle_deg},
            {"bend_radius_mm", p.bend_radius_mm},
            {"rise_angle_deg", p.rise_angle_deg},
            {"support", p.support},
            {"support_position_mm", p.support_position_mm},
            {"marine_snow", p.marine_snow},
            {"attenuation_per_m", p.attenuation_per_m},
            {"backscatter_per_m", p.backscatter_per_m},
            {"seed", p.seed},
            {"swept_value", p.swept_value}};
}

}  // namespace slv::envelope
