#pragma once
// A model of the Water Linked DVL A50 on the vehicle: bottom-track velocity reports (2-15 Hz,
// about 12 Hz near the bottom), dead-reckoning reports at 5 Hz from its own velocities and its
// internal IMU, emitted as the device's JSON lines and serial lines on the simulation clock.
//
// Model (all defaults approximate):
// - Geometry: 4 beams tilted 22.5 deg from the DVL's z axis, at azimuths 45, 135, 225, 315 deg
//   (ids 0..3). DVL frame = body frame (FRD), at the body origin (no lever arm), mounting offset 0.
// - Beam velocity = (beam direction . DVL velocity) * c_configured / c_water + white noise with
//   sigma_beam = 2.7 mm/s * (1 + altitude / 50 m); the least-squares solution then has about
//   0.5 cm/s horizontal sigma near the bottom and about 1 cm/s at 50 m. Covariance = sigma_beam^2
//   (B^T B)^-1 over the valid beams; fom = sqrt(largest eigenvalue), as the vendor example implies.
// - The speed-of-sound mismatch (configured 1475 m/s, the vendor default, vs 1482 m/s fresh water at
//   about 20 C) is a scale error of about -0.5 %, the main along-track drift of dead reckoning.
// - Bottom lock: a beam is valid while its slant range is at most max_altitude / cos(tilt) (50 m
//   altitude, paper Sec. II) and outside the configured loss windows; velocity_valid needs 3 beams.
//   Without lock: velocity_valid false, vx = vy = vz = 0, fom 0, covariance 0, altitude -1, beams
//   distance -1 (what the SDK must not use; the device's exact values there are not documented).
// - Ping cycle: max(1 / nominal rate, 4 beams x two-way travel time + 5 ms), clamped to 2-15 Hz:
//   12 Hz up to about 20 m, about 3.4 Hz at 50 m and beyond.
// - Timing: time_of_validity = centre of the ping cycle; time_of_transmission = end of the cycle +
//   2-6 ms processing; receive time = transmission + link latency (typically about 4 ms, at most 13 ms).
// - Dead reckoning at 5 Hz, integrated at the IMU rate (200 Hz): heading from the internal gyro
//   minus its calibrated bias (calibration residual 0.01 deg/s, approximate), roll and pitch from the
//   gravity-aided AHRS (truth + 0.05 deg noise), position from the latest valid velocity rotated by
//   that attitude. Frame: the DVL's axes at reset, z down; yaw relative to the heading at reset.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "slv/sim/navigation/dvl_protocol.hpp"
#include "slv/random/deterministic_rng.hpp"
#include "slv/sim/navigation/imu.hpp"
#include "slv/sim/vehicle/vehicle_state.hpp"

namespace slv::sim {

// The device's user configuration (get_config / set_config).
struct DvlConfig {
    double speed_of_sound = 1475.0; // m/s
    bool acoustic_enabled = true;
    bool dark_mode_enabled = false;
    double mounting_rotation_offset = 0.0; // deg; stored and reported, not applied by the model
    std::string range_mode = "auto";
    bool periodic_cycling_enabled = true;
};

struct DvlA50Params {
    double nominal_rate_hz = 12.0;
    double min_rate_hz = 2.0;
    double max_rate_hz = 15.0;
    double beam_tilt_rad = 22.5 * 0.017453292519943295;
    double max_altitude_m = 50.0;
    double min_altitude_m = 0.05;
    double beam_noise_sigma_mps = 0.0027;
    double beam_noise_altitude_scale_m = 50.0; // sigma doubles at this altitude
    double range_noise_sigma_m = 0.003;
    double range_noise_fraction = 0.002;
    double water_speed_of_sound = 1482.0;      // m/s, the true value in the simulated water
    SimTimeUs ping_overhead_us = 5000;
    SimTimeUs processing_min_us = 2000;
    SimTimeUs processing_max_us = 6000;
    SimTimeUs link_latency_typical_us = 4000;
    SimTimeUs link_latency_max_us = 13000;
    // [begin, end) intervals of the simulation clock without bottom lock (e.g. over a trench).
    std::vector<std::pair<SimTimeUs, SimTimeUs>> lock_loss_windows;
    DvlJsonFormat format = DvlJsonFormat::V3_1;
    double dead_reckoning_rate_hz = 5.0;
    ImuParams imu;
    double gyro_calibration_residual_sigma_rps = 0.01 * 0.017453292519943295;
    double ahrs_tilt_noise_sigma_rad = 0.05 * 0.017453292519943295;
    SimTimeUs dead_reckoning_velocity_timeout_us = 1'000'000;
};

// Altitude of the DVL above the seabed (m, vertical) for a vehicle state; default: flat seabed z = 0.
using SeabedAltitudeFunction = std::function<double(const VehicleState&)>;

struct DvlOutputLine {
    enum class Kind { Velocity, DeadReckoning };
    Kind kind = Kind::Velocity;
    SimTimeUs transmission_time_us = 0; // when the device sends it
    SimTimeUs receive_time_us = 0;      // when the host receives it (same clock)
    std::string json_line;              // TCP form
    std::string serial_line;            // serial form (wrz / wrp with checksum)
};

class DvlA50 {
public:
    DvlA50(DvlA50Params params, std::uint64_t seed, SeabedAltitudeFunction altitude = {});

    // Feed the truth at every simulation step (times must not go backwards).
    void update(const VehicleState& truth);
    // Lines whose transmission time has been reached, in transmission order.
    std::vector<DvlOutputLine> takeTransmittedLines();

    // Commands (also reachable through DvlCommandResponder).
    void resetDeadReckoning();
    // Needs the vehicle at rest; returns an error message on failure.
    std::optional<std::string> calibrateGyro();
    bool queueTriggeredPing();
    DvlConfig& config() { return config_; }
    const DvlConfig& config() const { return config_; }

    const DvlA50Params& params() const { return params_; }
    const std::optional<DvlVelocityReport>& lastVelocityReport() const { return last_velocity_report_; }
    // Ground truth for tests: the true gyro bias minus the DVL's estimate of it.
    Eigen::Vector3d gyroBiasError() const { return imu_.gyroBias() - gyro_bias_estimate_; }
    SimTimeUs pingCycleUs(double altitude_m) const;

private:
    double altitudeOf(const VehicleState& truth) const;
    bool inLossWindow(SimTimeUs t) const;
    DvlVelocityReport measureVelocity(const VehicleState& truth_at_validity, SimTimeUs validity_us);
    void integrateDeadReckoning(const ImuSample& sample, const VehicleState& truth, double dt_s);
    DvlDeadReckoningReport deadReckoningReport(SimTimeUs t) const;
    void enqueue(DvlOutputLine line);

    DvlA50Params params_;
    DvlConfig config_;
    slv::random::DeterministicRng rng_;
    ImuModel imu_;
    SeabedAltitudeFunction altitude_;
    std::array<Eigen::Vector3d, 4> beam_directions_{};

    bool started_ = false;
    VehicleState last_truth_;
    // Ping cycle in progress.
    bool cycle_active_ = false;
    SimTimeUs cycle_start_us_ = 0;
    SimTimeUs cycle_end_us_ = 0;
    SimTimeUs cycle_validity_us_ = 0;
    std::optional<VehicleState> truth_at_validity_;
    std::optional<SimTimeUs> previous_validity_us_;
    int triggered_pings_ = 0;
    std::optional<DvlVelocityReport> last_velocity_report_;

    // Dead reckoning.
    SimTimeUs next_imu_us_ = 0;
    SimTimeUs next_dead_reckoning_us_ = 0;
    Eigen::Vector3d gyro_bias_estimate_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d dr_position_ = Eigen::Vector3d::Zero();
    double dr_heading_rad_ = 0.0;
    double dr_roll_rad_ = 0.0;
    double dr_pitch_rad_ = 0.0;
    double dr_variance_ = 0.0;
    Eigen::Vector3d dr_velocity_ = Eigen::Vector3d::Zero();
    double dr_velocity_fom_ = 0.0;
    std::optional<SimTimeUs> dr_velocity_time_us_;

    std::deque<DvlOutputLine> outbox_;
};

} // namespace slv::sim
