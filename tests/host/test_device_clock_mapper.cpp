// The SDK's device-to-host clock mapping (sdk/clock/device_clock_mapper.hpp) against a simulated
// device clock that runs 100 ppm fast or slow, over a link with asymmetric seeded jitter and
// occasional long delays, a time sync every 100-500 ms: after the first seconds every mapped
// timestamp is within 50 us of the truth over 30 simulated minutes; a device reset starts the
// mapping over; too few exchanges map nothing. The errors reached are printed (docs/clock.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>

#include "slv/clock/device_clock_mapper.hpp"
#include "slv/random/deterministic_rng.hpp"

using slv::clock::DeviceClockMapper;
using slv::clock::SyncExchange;
using slv::clock::SyncResult;

namespace {

constexpr double kEpochUs = 1767225600000000.0;  // 2026-01-01T00:00:00Z, the simulator's default (docs/clock.md)

// The device's clock: counts from its boot at (1 + drift) us per true us, truncated to whole us.
struct DeviceClock {
    double boot_host_us = kEpochUs - 12e6;  // powered up 12 s before the run starts
    double drift_ppm = 100.0;
    double boot_count_us = 0.0;
    [[nodiscard]] double exact(double host_us) const { return boot_count_us + (host_us - boot_host_us) * (1.0 + drift_ppm * 1e-6); }
    [[nodiscard]] std::uint64_t read(double host_us) const { return static_cast<std::uint64_t>(std::floor(exact(host_us))); }
    // The true host time at which the device clock shows `count` (inverse of exact()).
    [[nodiscard]] double host_at(double count) const { return boot_host_us + (count - boot_count_us) / (1.0 + drift_ppm * 1e-6); }
};

// A link whose uplink (host -> device) queues more than its downlink, with rare long stalls.
struct Link {
    slv::random::DeterministicRng rng;
    explicit Link(std::uint64_t seed) : rng(seed) {}
    double exponential(double mean) { return -mean * std::log(1.0 - rng.uniform()); }
    double stall() { return rng.uniform() < 0.03 ? rng.uniform(2000.0, 80000.0) : 0.0; }
    double up() { return 250.0 + exponential(150.0) + stall(); }
    double down() { return 250.0 + exponential(40.0) + stall(); }
};

SyncExchange exchange(const DeviceClock& device, Link& link, double host_send) {
    const double at_device = host_send + link.up();
    const double replied = at_device + link.rng.uniform(20.0, 300.0);
    SyncExchange e;
    e.host_send_us = static_cast<std::int64_t>(std::floor(host_send));
    e.device_receive_us = device.read(at_device);
    e.device_reply_us = device.read(replied);
    e.host_receive_us = static_cast<std::int64_t>(std::floor(replied + link.down()));
    return e;
}

struct RunStats {
    double first_lock_s = -1.0;
    std::size_t mapped = 0;
    std::size_t unmapped_after_warmup = 0;
    std::size_t within_uncertainty = 0;
    double max_abs_error = 0.0;
    double sum_sq = 0.0;
    double max_uncertainty = 0.0;
    [[nodiscard]] double rms() const { return mapped > 0 ? std::sqrt(sum_sq / static_cast<double>(mapped)) : 0.0; }
};

// Syncs every 100-500 ms from `start` to `end` (host us); after each reply a device event within
// 500 ms either side of it (frames since the last sync, and frames not yet synced) is mapped and
// scored once `warmup_s` seconds have passed since `scored_from`.
void run(DeviceClockMapper& mapper, const DeviceClock& device, Link& link, double start, double end, double scored_from, double warmup_s,
         RunStats& stats) {
    for (double t = start; t < end; t += link.rng.uniform(100000.0, 500000.0)) {
        const SyncExchange e = exchange(device, link, t);
        mapper.add(e);
        const double now = static_cast<double>(e.host_receive_us);
        if (mapper.locked() && stats.first_lock_s < 0.0) stats.first_lock_s = (now - scored_from) * 1e-6;
        const double event_host = now + link.rng.uniform(-500000.0, 500000.0);
        const std::uint64_t event_device = device.read(event_host);
        if (now - scored_from < warmup_s * 1e6) continue;
        const std::optional<std::int64_t> mapped = mapper.to_host_us(event_device);
        if (!mapped) {
            ++stats.unmapped_after_warmup;
            continue;
        }
        // The truth: the host time at which the device's clock showed this count.
        const double error = static_cast<double>(*mapped) - device.host_at(static_cast<double>(event_device));
        const double uncertainty = mapper.uncertainty_at(event_device);
        ++stats.mapped;
        stats.sum_sq += error * error;
        stats.max_abs_error = std::max(stats.max_abs_error, std::abs(error));
        stats.max_uncertainty = std::max(stats.max_uncertainty, uncertainty);
        stats.within_uncertainty += std::abs(error) <= uncertainty ? 1U : 0U;
    }
}

void report(const char* what, const RunStats& s, const DeviceClockMapper& mapper) {
    std::printf(
        "clock mapping, %s: locked after %.1f s; %zu events mapped: error RMS %.2f us, max %.2f us; %.2f %% within the "
        "stated uncertainty (at most %.1f us); drift estimated %.2f ppm\n",
        what, s.first_lock_s, s.mapped, s.rms(), s.max_abs_error,
        100.0 * static_cast<double>(s.within_uncertainty) / static_cast<double>(std::max<std::size_t>(s.mapped, 1)), s.max_uncertainty,
        mapper.estimate().device_drift_ppm);
}

void check_long_run(double drift_ppm, std::uint64_t seed, const char* what) {
    DeviceClock device;
    device.drift_ppm = drift_ppm;
    Link link(seed);
    DeviceClockMapper mapper;
    RunStats stats;
    run(mapper, device, link, kEpochUs, kEpochUs + 30.0 * 60e6, kEpochUs, 10.0, stats);
    report(what, stats, mapper);
    CHECK(stats.first_lock_s > 0.0);
    CHECK(stats.first_lock_s < 10.0);
    CHECK(stats.unmapped_after_warmup == 0);
    CHECK(stats.mapped > 3000);
    CHECK(stats.max_abs_error < 50.0);
    CHECK(static_cast<double>(stats.within_uncertainty) >= 0.99 * static_cast<double>(stats.mapped));
    CHECK(std::abs(mapper.estimate().device_drift_ppm - drift_ppm) < 2.0);
    CHECK(mapper.resets() == 0);
}

}  // namespace

TEST_CASE("clock mapping: a device 100 ppm fast, 30 minutes, within 50 us after the first seconds", "[clock]") {
    check_long_run(100.0, 1, "+100 ppm, 30 min");
}

TEST_CASE("clock mapping: a device 100 ppm slow, 30 minutes, within 50 us after the first seconds", "[clock]") {
    check_long_run(-100.0, 2, "-100 ppm, 30 min");
}

TEST_CASE("clock mapping: a device reset starts the mapping over and is reported", "[clock]") {
    DeviceClock device;
    Link link(3);
    DeviceClockMapper mapper;
    RunStats before;
    const double reset_at = kEpochUs + 5.0 * 60e6;
    run(mapper, device, link, kEpochUs, reset_at, kEpochUs, 10.0, before);
    REQUIRE(mapper.locked());
    CHECK(before.max_abs_error < 50.0);

    // The device reboots: its clock starts again from 0, now a little slower.
    DeviceClock rebooted;
    rebooted.boot_host_us = reset_at + 3e6;
    rebooted.drift_ppm = 80.0;
    const double first = reset_at + 3.5e6;
    CHECK(mapper.add(exchange(rebooted, link, first)) == SyncResult::DeviceReset);
    CHECK(mapper.resets() == 1);
    CHECK_FALSE(mapper.locked());
    CHECK_FALSE(mapper.to_host_us(rebooted.read(first)).has_value());
    RunStats after;
    run(mapper, rebooted, link, first + 200000.0, first + 3.0 * 60e6, first, 10.0, after);
    report("reset after 5 min, +80 ppm after it", after, mapper);
    CHECK(after.first_lock_s > 0.0);
    CHECK(after.first_lock_s < 10.0);
    CHECK(after.unmapped_after_warmup == 0);
    CHECK(after.max_abs_error < 50.0);
    CHECK(static_cast<double>(after.within_uncertainty) >= 0.99 * static_cast<double>(after.mapped));
    CHECK(mapper.resets() == 1);
    CHECK(std::abs(mapper.estimate().device_drift_ppm - 80.0) < 3.0);

    // A clock that jumps forward by 10 s (a reset that came back with another count) is a reset too.
    DeviceClock jumped = rebooted;
    jumped.boot_count_us = 10e6;
    CHECK(mapper.add(exchange(jumped, link, first + 3.0 * 60e6 + 300000.0)) == SyncResult::DeviceReset);
    CHECK(mapper.resets() == 2);
    CHECK_FALSE(mapper.locked());
}

TEST_CASE("clock mapping: too few exchanges, or too short a span, map nothing", "[clock]") {
    DeviceClock device;
    Link link(4);
    DeviceClockMapper mapper;
    CHECK_FALSE(mapper.locked());
    CHECK_FALSE(mapper.to_host_us(device.read(kEpochUs)).has_value());
    CHECK(std::isinf(mapper.uncertainty_at(0)));
    // Exchanges every 100 ms for 1.5 s: many, but too short a time to know the rate.
    double t = kEpochUs;
    for (int i = 0; i < 15; ++i, t += 100000.0) {
        CHECK(mapper.add(exchange(device, link, t)) == SyncResult::Accepted);
        CHECK_FALSE(mapper.locked());
        CHECK_FALSE(mapper.to_host_us(device.read(t)).has_value());
    }
    // Exchanges whose times are out of order are refused and do not count.
    SyncExchange bad = exchange(device, link, t);
    std::swap(bad.host_send_us, bad.host_receive_us);
    CHECK(mapper.add(bad) == SyncResult::BadExchange);
    bad = exchange(device, link, t);
    std::swap(bad.device_receive_us, bad.device_reply_us);
    CHECK(mapper.add(bad) == SyncResult::BadExchange);
    bad = exchange(device, link, t);
    bad.device_reply_us = bad.device_receive_us + 10'000'000;  // the device held it longer than the round trip
    CHECK(mapper.add(bad) == SyncResult::BadExchange);
    CHECK(mapper.rejected() == 3);
    CHECK(mapper.estimate().exchanges == 15);
    // Only 3 exchanges, but far apart: fewer than a line is fitted to.
    DeviceClockMapper sparse;
    for (int i = 0; i < 3; ++i) sparse.add(exchange(device, link, kEpochUs + i * 5e6));
    CHECK_FALSE(sparse.locked());
    CHECK_FALSE(sparse.to_host_us(device.read(kEpochUs + 10e6)).has_value());
    // Going on to 2.5 s: locked, and right.
    for (; t < kEpochUs + 2.5e6; t += 100000.0) mapper.add(exchange(device, link, t));
    REQUIRE(mapper.locked());
    const std::optional<std::int64_t> mapped = mapper.to_host_us(device.read(t));
    REQUIRE(mapped.has_value());
    CHECK(std::abs(static_cast<double>(*mapped) - device.host_at(static_cast<double>(device.read(t)))) < 50.0);
}
