#pragma once
// Physical parameters of the simulated BlueROV2-Heavy-like vehicle (4 DOF: surge, sway, heave, yaw).
//
// Sources (all values approximate; use them as plausible defaults, not as an identified model):
// - Mass: Blue Robotics' BlueROV2 Heavy configuration is about 11-11.5 kg in air with ballast.
// - Added mass, linear and quadratic damping: the BlueROV2 identification by C. J. Wu (2018,
//   "6-DoF Modelling and Control of a Remotely Operated Vehicle", Flinders University), as reused
//   by von Benzon et al. (2022, "An Open-Source Benchmark Simulator: Control of a BlueROV2
//   Underwater Robot", J. Mar. Sci. Eng.). Identified on the standard frame; the Heavy frame has the
//   same hull, so they are reused here as an approximation.
// - Yaw inertia: about 0.16 kg m^2 for the standard frame (same sources); 0.26 kg m^2 assumed for
//   the Heavy's extra thrusters and ballast (approximate).
// - Thrust: T200 thrusters give about 5.1 kgf forward / 4.1 kgf reverse at 16 V (Blue Robotics data);
//   with the four 45-degree vectored horizontal thrusters that is about 9 kgf (90 N) of surge or sway
//   bollard thrust; the Heavy's four vertical thrusters give about 14 kgf (140 N); yaw about 25 N m
//   (lever arm of about 0.16 m, approximate).
// - Net buoyancy: trimmed slightly positive (about 0.2 kgf), as Blue Robotics recommends.

namespace slv::sim {

// One degree of freedom: M = rigid_inertia + added_inertia; drag = linear*v + quadratic*|v|*v.
struct AxisParams {
    double rigid_inertia = 0.0;  // kg (kg m^2 for yaw)
    double added_inertia = 0.0;  // kg (kg m^2 for yaw)
    double linear_drag = 0.0;    // N s/m  (N m s/rad)
    double quadratic_drag = 0.0; // N s^2/m^2 (N m s^2/rad^2)
    double max_effort = 0.0;     // N (N m): thruster bollard limit in this axis alone

    double totalInertia() const { return rigid_inertia + added_inertia; }
    double drag(double relative_velocity) const
    {
        const double magnitude = relative_velocity < 0.0 ? -relative_velocity : relative_velocity;
        return (linear_drag + quadratic_drag * magnitude) * relative_velocity;
    }
};

// Roll and pitch are held near zero by the autopilot; an optional small oscillation (sea state,
// controller limit cycle) can be prescribed. Amplitudes default to zero.
struct AttitudeOscillation {
    double roll_amplitude_rad = 0.0;
    double roll_period_s = 6.0;
    double pitch_amplitude_rad = 0.0;
    double pitch_period_s = 8.0;
};

struct VehicleParams {
    AxisParams surge;
    AxisParams sway;
    AxisParams heave;
    AxisParams yaw;
    double net_buoyancy_n = 0.0; // N, positive = floats up
    AttitudeOscillation attitude_oscillation;

    static VehicleParams blueRov2Heavy()
    {
        VehicleParams p;
        constexpr double kMassKg = 11.5;
        p.surge = {kMassKg, 5.5, 4.03, 18.18, 90.0};
        p.sway = {kMassKg, 12.7, 6.22, 21.66, 90.0};
        p.heave = {kMassKg, 14.57, 5.18, 36.99, 140.0};
        p.yaw = {0.26, 0.12, 0.07, 1.55, 25.0};
        p.net_buoyancy_n = 2.0;
        return p;
    }
};

} // namespace slv::sim
