#include "slv/sim/navigation/dvl_a50.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace slv::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr int kBeamCount = 4;
constexpr int kBeamsForLock = 3;
constexpr double kMinDownComponent = 0.1; // beams closer to horizontal never see the bottom
} // namespace

DvlA50::DvlA50(DvlA50Params params, std::uint64_t seed, SeabedAltitudeFunction altitude)
    : params_(std::move(params)), rng_(seed), imu_(params_.imu, seed ^ 0x9E3779B97F4A7C15ULL),
      altitude_(std::move(altitude))
{
    const double s = std::sin(params_.beam_tilt_rad);
    const double c = std::cos(params_.beam_tilt_rad);
    for (int i = 0; i < kBeamCount; ++i) {
        const double azimuth = (45.0 + 90.0 * i) / kDegPerRad;
        beam_directions_[static_cast<std::size_t>(i)] = Eigen::Vector3d(s * std::cos(azimuth), s * std::sin(azimuth), c);
    }
    // Gyro calibration is stored persistently by the device: start from a calibrated estimate.
    for (int axis = 0; axis < 3; ++axis) {
        gyro_bias_estimate_(axis) = imu_.gyroBias()(axis) + rng_.normal(0.0, params_.gyro_calibration_residual_sigma_rps);
    }
}

double DvlA50::altitudeOf(const VehicleState& truth) const
{
    return altitude_ ? altitude_(truth) : truth.altitudeOverFlatSeabed();
}

bool DvlA50::inLossWindow(SimTimeUs t) const
{
    return std::any_of(params_.lock_loss_windows.begin(), params_.lock_loss_windows.end(),
                       [t](const auto& window) { return t >= window.first && t < window.second; });
}

SimTimeUs DvlA50::pingCycleUs(double altitude_m) const
{
    const double searched_altitude = std::clamp(altitude_m, params_.min_altitude_m, params_.max_altitude_m);
    const double slant = searched_altitude / std::cos(params_.beam_tilt_rad);
    const double acoustic_s = kBeamCount * 2.0 * slant / params_.water_speed_of_sound;
    const double cycle_s = std::max(1.0 / params_.nominal_rate_hz,
                                    acoustic_s + secondsFromMicroseconds(params_.ping_overhead_us));
    return microsecondsFromSeconds(std::clamp(cycle_s, 1.0 / params_.max_rate_hz, 1.0 / params_.min_rate_hz));
}

void DvlA50::update(const VehicleState& truth)
{
    const SimTimeUs now = truth.time_us;
    last_truth_ = truth;
    if (!started_) {
        started_ = true;
        next_imu_us_ = now;
        next_dead_reckoning_us_ = now + microsecondsFromSeconds(1.0 / params_.dead_reckoning_rate_hz);
        cycle_end_us_ = now;
        dr_heading_rad_ = 0.0;
    }

    // Internal IMU and the dead-reckoning integration at its rate.
    while (next_imu_us_ <= now) {
        const ImuSample sample = imu_.sample(truth);
        integrateDeadReckoning(sample, truth, secondsFromMicroseconds(imu_.periodUs()));
        next_imu_us_ += imu_.periodUs();
    }

    // Ping cycles run back to back while acoustics are enabled (or a triggered ping is queued);
    // after an idle spell the next cycle starts now.
    auto start_cycle = [&](SimTimeUs start_us) {
        if (!config_.acoustic_enabled) {
            if (triggered_pings_ == 0) {
                return;
            }
            --triggered_pings_;
        }
        cycle_active_ = true;
        cycle_start_us_ = start_us;
        cycle_end_us_ = cycle_start_us_ + pingCycleUs(altitudeOf(truth));
        cycle_validity_us_ = (cycle_start_us_ + cycle_end_us_) / 2;
        truth_at_validity_.reset();
    };
    if (!cycle_active_) {
        start_cycle(now);
    }
    if (cycle_active_ && !truth_at_validity_ && now >= cycle_validity_us_) {
        truth_at_validity_ = truth;
    }
    if (cycle_active_ && now >= cycle_end_us_) {
        cycle_active_ = false;
        DvlVelocityReport report = measureVelocity(truth_at_validity_ ? *truth_at_validity_ : truth, cycle_validity_us_);
        const SimTimeUs processing_us =
            params_.processing_min_us +
            static_cast<SimTimeUs>(rng_.uniform() * static_cast<double>(params_.processing_max_us - params_.processing_min_us));
        report.time_of_transmission_us = cycle_end_us_ + processing_us;
        if (report.velocity_valid) {
            dr_velocity_ = report.velocity;
            dr_velocity_fom_ = report.fom;
            dr_velocity_time_us_ = cycle_end_us_;
        }
        DvlOutputLine line;
        line.kind = DvlOutputLine::Kind::Velocity;
        line.transmission_time_us = report.time_of_transmission_us;
        line.json_line = velocityReportJsonLine(report, params_.format);
        line.serial_line = velocityReportSerialLine(report);
        last_velocity_report_ = report;
        enqueue(std::move(line));
        start_cycle(cycle_end_us_);
        if (cycle_active_ && now >= cycle_validity_us_) {
            truth_at_validity_ = truth;
        }
    }

    while (now >= next_dead_reckoning_us_) {
        const DvlDeadReckoningReport report = deadReckoningReport(next_dead_reckoning_us_);
        DvlOutputLine line;
        line.kind = DvlOutputLine::Kind::DeadReckoning;
        line.transmission_time_us = next_dead_reckoning_us_ + 1000;
        line.json_line = deadReckoningReportJsonLine(report, params_.format);
        line.serial_line = deadReckoningReportSerialLine(report);
        enqueue(std::move(line));
        next_dead_reckoning_us_ += microsecondsFromSeconds(1.0 / params_.dead_reckoning_rate_hz);
    }
}

DvlVelocityReport DvlA50::measureVelocity(const VehicleState& truth, SimTimeUs validity_us)
{
    DvlVelocityReport report;
    report.time_of_validity_us = validity_us;
    report.time_ms = previous_validity_us_ ? static_cast<double>(validity_us - *previous_validity_us_) / 1000.0
                                           : static_cast<double>(cycle_end_us_ - cycle_start_us_) / 1000.0;
    previous_validity_us_ = validity_us;

    const double altitude = altitudeOf(truth);
    const Eigen::Matrix3d ned_from_body = truth.nedFromBody();
    const double cos_tilt = std::cos(params_.beam_tilt_rad);
    const double max_slant = params_.max_altitude_m / cos_tilt;
    const bool lock_possible = altitude >= params_.min_altitude_m && !inLossWindow(validity_us);
    const double beam_sigma = params_.beam_noise_sigma_mps * (1.0 + std::max(altitude, 0.0) / params_.beam_noise_altitude_scale_m);
    const double scale = config_.speed_of_sound / params_.water_speed_of_sound;

    Eigen::Matrix<double, 4, 3> geometry = Eigen::Matrix<double, 4, 3>::Zero();
    Eigen::Vector4d measured = Eigen::Vector4d::Zero();
    int valid_count = 0;
    double altitude_sum = 0.0;
    for (int i = 0; i < kBeamCount; ++i) {
        const Eigen::Vector3d& direction = beam_directions_[static_cast<std::size_t>(i)];
        DvlTransducerReport& beam = report.transducers[static_cast<std::size_t>(i)];
        beam.id = i;
        beam.nsd = -90.0 + rng_.normal(0.0, 2.0);
        const double down = (ned_from_body * direction).z();
        const double slant = down > kMinDownComponent ? altitude / down : max_slant * 10.0;
        beam.beam_valid = lock_possible && slant <= max_slant;
        if (!beam.beam_valid) {
            beam.velocity = 0.0;
            beam.distance = -1.0;
            beam.rssi = beam.nsd + rng_.normal(3.0, 1.0);
            continue;
        }
        const double velocity = scale * direction.dot(truth.body_velocity) + rng_.normal(0.0, beam_sigma);
        const double distance = slant + rng_.normal(0.0, params_.range_noise_sigma_m + params_.range_noise_fraction * slant);
        beam.velocity = velocity;
        beam.distance = distance;
        // Spherical spreading and absorption, two way (approximate): about -35 dBm at 1 m.
        beam.rssi = -35.0 - 20.0 * std::log10(std::max(slant, 0.1)) - 0.4 * slant + rng_.normal(0.0, 1.0);
        geometry.row(valid_count) = direction.transpose();
        measured(valid_count) = velocity;
        altitude_sum += distance * cos_tilt;
        ++valid_count;
    }

    report.velocity_valid = valid_count >= kBeamsForLock;
    if (report.velocity_valid) {
        const Eigen::MatrixXd b = geometry.topRows(valid_count);
        const Eigen::Matrix3d normal = b.transpose() * b;
        const Eigen::Matrix3d normal_inverse = normal.inverse();
        report.velocity = normal_inverse * (b.transpose() * measured.head(valid_count));
        report.covariance = beam_sigma * beam_sigma * normal_inverse;
        // Symmetric beam layouts give exact zeros off the diagonal; drop the rounding residue.
        const double tiny = 1e-9 * report.covariance.diagonal().maxCoeff();
        report.covariance = report.covariance.unaryExpr([tiny](double c) { return std::abs(c) < tiny ? 0.0 : c; });
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(report.covariance);
        report.fom = std::sqrt(solver.eigenvalues().maxCoeff());
        report.altitude = altitude_sum / valid_count;
    }
    return report;
}

void DvlA50::integrateDeadReckoning(const ImuSample& sample, const VehicleState& truth, double dt_s)
{
    // Heading: integrated gyro (near level, yaw rate ~ gyro z) minus the calibrated bias.
    dr_heading_rad_ = wrapAngle(dr_heading_rad_ + (sample.angular_rate.z() - gyro_bias_estimate_.z()) * dt_s);
    // Roll/pitch: gravity keeps the AHRS tilt error bounded; modelled as truth plus small noise.
    dr_roll_rad_ = truth.roll_rad + rng_.normal(0.0, params_.ahrs_tilt_noise_sigma_rad);
    dr_pitch_rad_ = truth.pitch_rad + rng_.normal(0.0, params_.ahrs_tilt_noise_sigma_rad);

    const bool velocity_fresh = dr_velocity_time_us_ &&
                                sample.time_us - *dr_velocity_time_us_ <= params_.dead_reckoning_velocity_timeout_us;
    if (velocity_fresh) {
        dr_position_ += nedFromBodyRotation(dr_roll_rad_, dr_pitch_rad_, dr_heading_rad_) * dr_velocity_ * dt_s;
        dr_variance_ += dr_velocity_fom_ * dr_velocity_fom_ * dt_s * dt_s;
    }
}

DvlDeadReckoningReport DvlA50::deadReckoningReport(SimTimeUs t) const
{
    DvlDeadReckoningReport report;
    report.ts_s = secondsFromMicroseconds(t);
    report.position = dr_position_;
    report.std_m = std::sqrt(dr_variance_);
    report.roll_deg = dr_roll_rad_ * kDegPerRad;
    report.pitch_deg = dr_pitch_rad_ * kDegPerRad;
    report.yaw_deg = dr_heading_rad_ * kDegPerRad;
    const bool velocity_fresh =
        dr_velocity_time_us_ && t - *dr_velocity_time_us_ <= params_.dead_reckoning_velocity_timeout_us;
    report.status = velocity_fresh ? 0 : 1;
    return report;
}

void DvlA50::enqueue(DvlOutputLine line)
{
    // Link latency: typically about 4 ms, with a tail up to the documented maximum of about 13 ms.
    const double tail_us = std::abs(rng_.normal(0.0, 1500.0));
    line.receive_time_us = line.transmission_time_us +
                           std::min(params_.link_latency_max_us,
                                    params_.link_latency_typical_us - 1000 + static_cast<SimTimeUs>(tail_us));
    const auto position = std::upper_bound(outbox_.begin(), outbox_.end(), line.transmission_time_us,
                                           [](SimTimeUs t, const DvlOutputLine& queued) { return t < queued.transmission_time_us; });
    outbox_.insert(position, std::move(line));
}

std::vector<DvlOutputLine> DvlA50::takeTransmittedLines()
{
    std::vector<DvlOutputLine> out;
    while (!outbox_.empty() && outbox_.front().transmission_time_us <= last_truth_.time_us) {
        out.push_back(std::move(outbox_.front()));
        outbox_.pop_front();
    }
    return out;
}

void DvlA50::resetDeadReckoning()
{
    dr_position_.setZero();
    dr_heading_rad_ = 0.0;
    dr_variance_ = 0.0;
}

std::optional<std::string> DvlA50::calibrateGyro()
{
    const bool at_rest = last_truth_.body_angular_rate.norm() < 0.01 && last_truth_.body_velocity.norm() < 0.05;
    if (!at_rest) {
        return std::string("the DVL must be at rest during gyro calibration");
    }
    for (int axis = 0; axis < 3; ++axis) {
        gyro_bias_estimate_(axis) = imu_.gyroBias()(axis) + rng_.normal(0.0, params_.gyro_calibration_residual_sigma_rps);
    }
    return std::nullopt;
}

bool DvlA50::queueTriggeredPing()
{
    constexpr int kMaxQueuedPings = 15; // vendor: up to 15 triggers can be queued
    if (triggered_pings_ >= kMaxQueuedPings) {
        return false;
    }
    ++triggered_pings_;
    return true;
}

} // namespace slv::sim
