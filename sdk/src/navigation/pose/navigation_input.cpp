#include "slv/navigation/pose/navigation_input.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "slv/navigation/dvl/json_protocol.hpp"
#include "slv/navigation/dvl/serial_protocol.hpp"
#include "slv/recording/recording_reader.hpp"

namespace slv::navigation {
namespace {

constexpr std::size_t kKeptRejections = 10;

void count_rejection(const dvl::Rejection& rejection, NavigationReadReport* report) {
    if (report == nullptr) return;
    ++report->rejected_lines;
    const auto kind = static_cast<std::size_t>(rejection.kind);
    if (kind < report->rejected_by_kind.size()) ++report->rejected_by_kind[kind];
    if (report->first_rejections.size() < kKeptRejections) report->first_rejections.push_back(rejection);
}

// Times beyond +-2^53 us (kMaxTimestampUs) are refused, so that differences cannot overflow.
bool time_in_range(std::int64_t us) { return us >= -recording::kMaxTimestampUs && us <= recording::kMaxTimestampUs; }

bool starts_serial(std::string_view line) {
    const std::size_t first = line.find_first_not_of(" \t");
    return first != std::string_view::npos && line.substr(first, 2) == "wr";
}

}  // namespace

std::string DeviceClock::describe() const {
    char text[200];
    if (trusted) {
        std::snprintf(text, sizeof text, "DVL clock trusted (median receive - device time %.1f ms over %zu reports)",
                      static_cast<double>(median_latency_us) * 1e-3, reports);
    } else {
        std::snprintf(text, sizeof text,
                      "DVL clock offset: host = device %+.3f s (median receive - device time %.3f s over %zu reports)",
                      static_cast<double>(offset_us) * 1e-6, static_cast<double>(median_latency_us) * 1e-6, reports);
    }
    std::string out = text;
    if (out_of_range > 0) out += "; " + std::to_string(out_of_range) + " reports with a time beyond +-2^53 us left out";
    return out;
}

DeviceClock estimate_device_clock(const NavigationInput& input, std::int64_t max_plausible_latency_us) {
    std::vector<std::int64_t> differences;
    differences.reserve(input.velocities.size() + input.dead_reckoning.size());
    DeviceClock clock;
    const auto add = [&](std::int64_t receive_us, std::int64_t device_us) {
        if (!time_in_range(receive_us) || !time_in_range(device_us)) {
            ++clock.out_of_range;
            return;
        }
        differences.push_back(receive_us - device_us);
    };
    for (const auto& v : input.velocities) {
        if (v.time_of_transmission_us != 0) add(v.receive_time_us, v.time_of_transmission_us);
    }
    for (const auto& d : input.dead_reckoning) add(d.receive_time_us, d.time_us);
    clock.reports = differences.size();
    if (differences.empty()) return clock;
    std::vector<std::int64_t> sorted = differences;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    clock.median_latency_us = sorted[sorted.size() / 2];
    clock.trusted = clock.median_latency_us >= 0 && clock.median_latency_us <= max_plausible_latency_us;
    if (!clock.trusted) clock.offset_us = *std::min_element(differences.begin(), differences.end());
    return clock;
}

std::string NavigationReadReport::describe() const {
    char text[400];
    std::snprintf(text, sizeof text,
                  "%zu DVL lines: %zu velocity, %zu dead-reckoning, %zu other, %zu rejected; %zu IMU samples "
                  "(%zu out of order, not finite or out of range dropped); %zu damaged spans; recording %s",
                  dvl_lines, velocity_reports, dead_reckoning_reports, other_reports, rejected_lines, imu_samples, imu_out_of_order,
                  damaged_spans, complete ? "complete" : "incomplete");
    std::string out = text;
    for (std::size_t k = 0; k < rejected_by_kind.size(); ++k) {
        if (rejected_by_kind[k] == 0) continue;
        out += "; rejected " + std::string(dvl::to_string(static_cast<dvl::RejectKind>(k))) + ": " +
               std::to_string(rejected_by_kind[k]);
    }
    return out;
}

bool add_dvl_line(NavigationInput& input, std::string_view line, std::int64_t receive_time_us,
                  NavigationReadReport* report) {
    if (report != nullptr) ++report->dvl_lines;
    if (!time_in_range(receive_time_us)) {
        count_rejection({receive_time_us, dvl::RejectKind::BadValue,
                         "receive time " + std::to_string(receive_time_us) + " us is out of range (at most +-2^53 us)"},
                        report);
        return false;
    }
    const auto use = [&](auto&& result) -> bool {
        using T = std::decay_t<decltype(result)>;
        if constexpr (std::is_same_v<T, dvl::VelocityReport>) {
            input.velocities.push_back(std::move(result));
            if (report != nullptr) ++report->velocity_reports;
        } else if constexpr (std::is_same_v<T, dvl::DeadReckoningReport>) {
            input.dead_reckoning.push_back(std::move(result));
            if (report != nullptr) ++report->dead_reckoning_reports;
        } else if constexpr (std::is_same_v<T, dvl::Rejection>) {
            count_rejection(result, report);
            return false;
        } else {
            if constexpr (std::is_same_v<T, dvl::CommandResponse>) {
                if (result.success && result.response_to == "reset_dead_reckoning") {
                    input.dead_reckoning_resets_us.push_back(result.receive_time_us);
                }
            }
            if (report != nullptr) ++report->other_reports;
        }
        return true;
    };
    if (starts_serial(line)) return std::visit(use, dvl::parse_serial_line(line, receive_time_us));
    return std::visit(use, dvl::parse_json_line(line, receive_time_us));
}

NavigationInput read_navigation_input(const std::filesystem::path& recording, NavigationReadReport* report) {
    recording::RecordingReader reader(recording, recording::FileKind::Recording);
    NavigationInput input;
    NavigationReadReport local;
    NavigationReadReport& r = report != nullptr ? *report : local;
    r = NavigationReadReport{};
    while (auto record = reader.next()) {
        if (record->is(recording::RecordType::DvlLine)) {
            const recording::DvlLineRecord line = recording::decode_dvl_line(*record);
            add_dvl_line(input, line.line, line.receive_time_us, &r);
        } else if (record->is(recording::RecordType::ImuSample)) {
            const recording::ImuSampleRecord s = recording::decode_imu_sample(*record);
            ImuSample sample;
            sample.time_us = s.time_us;
            sample.specific_force_mps2 = Eigen::Vector3d(s.specific_force_mps2[0], s.specific_force_mps2[1], s.specific_force_mps2[2]);
            sample.angular_rate_rps = Eigen::Vector3d(s.angular_rate_rps[0], s.angular_rate_rps[1], s.angular_rate_rps[2]);
            if (!time_in_range(sample.time_us) || !sample.specific_force_mps2.allFinite() || !sample.angular_rate_rps.allFinite() ||
                (!input.imu.empty() && sample.time_us <= input.imu.back().time_us)) {
                ++r.imu_out_of_order;
                continue;
            }
            input.imu.push_back(sample);
            ++r.imu_samples;
        }
    }
    r.damaged_spans = reader.damage().size();
    r.complete = reader.complete();
    return input;
}

}  // namespace slv::navigation
