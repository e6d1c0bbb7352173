#pragma once
// What the pose estimators read: the DVL's reports (parsed with slv/navigation/dvl), the IMU's
// samples, and the instants of dead-reckoning resets, all on the recording's clock (docs/clock.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slv/navigation/dvl/messages.hpp"

namespace slv::navigation {

// One IMU sample in the body frame FRD (recording type ImuSample, docs/recording.md).
struct ImuSample {
    std::int64_t time_us = 0;
    Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();  // level at rest: (0, 0, -g)
    Eigen::Vector3d angular_rate_rps = Eigen::Vector3d::Zero();
};

struct NavigationInput {
    std::vector<dvl::VelocityReport> velocities;         // in receive order
    std::vector<dvl::DeadReckoningReport> dead_reckoning;  // in receive order
    std::vector<ImuSample> imu;                           // in time order
    // Receive times of successful "reset_dead_reckoning" responses (the DR frame changed).
    std::vector<std::int64_t> dead_reckoning_resets_us;
};

// The DVL's own times (ts, time_of_validity, ...) on the host clock. The DVL's times are meant to
// be Unix time (docs/clock.md); they are trusted when the typical (median) receive - device
// time difference is a plausible link latency, 0 to max_plausible_latency_us. Otherwise the DVL's
// clock is taken to run at an offset: host = device + offset, offset = the smallest receive -
// device difference seen (the fastest delivery), which errs by the minimum link latency (a few ms).
struct DeviceClock {
    bool trusted = true;
    std::int64_t offset_us = 0;  // added to device times
    std::size_t reports = 0;     // reports the estimate used
    std::int64_t median_latency_us = 0;  // median receive - device time
    std::size_t out_of_range = 0;        // reports left out: a time beyond +-2^53 us (no difference computed)
    [[nodiscard]] std::int64_t to_host_us(std::int64_t device_us) const { return device_us + offset_us; }
    [[nodiscard]] std::string describe() const;
};
inline constexpr std::int64_t kMaxPlausibleLatencyUs = 500'000;
[[nodiscard]] DeviceClock estimate_device_clock(const NavigationInput& input,
                                                std::int64_t max_plausible_latency_us = kMaxPlausibleLatencyUs);

// What reading a recording found.
struct NavigationReadReport {
    std::size_t dvl_lines = 0;
    std::size_t velocity_reports = 0;
    std::size_t dead_reckoning_reports = 0;
    std::size_t other_reports = 0;    // command responses, serial replies, wru, wrx (not used)
    std::size_t rejected_lines = 0;   // by the DVL parser
    std::array<std::size_t, 16> rejected_by_kind{};  // indexed by dvl::RejectKind
    std::vector<dvl::Rejection> first_rejections;  // up to 10, with reasons
    std::size_t imu_samples = 0;
    std::size_t imu_out_of_order = 0;  // dropped: not later than the previous sample, not finite, or a
                                       // time beyond +-2^53 us
    std::size_t damaged_spans = 0;     // the reader's damage reports
    bool complete = false;             // the recording has its End and no damage
    [[nodiscard]] std::string describe() const;
};

// Reads the DVL lines (JSON or serial, each parsed as a whole or rejected) and the IMU samples of
// a recording (*.slvrec). Throws std::runtime_error if the file cannot be read.
[[nodiscard]] NavigationInput read_navigation_input(const std::filesystem::path& recording,
                                                    NavigationReadReport* report = nullptr);

// Parses one DVL line (JSON, or serial when it starts with "wr") into `input`; false if rejected.
bool add_dvl_line(NavigationInput& input, std::string_view line, std::int64_t receive_time_us,
                  NavigationReadReport* report = nullptr);

}  // namespace slv::navigation
