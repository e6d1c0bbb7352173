#pragma once
// The simulation's one clock (see docs/clock.md).
//
// Every timestamp the simulator emits is an int64 count of microseconds since the Unix epoch (UTC,
// no leap seconds, like POSIX time): DVL time_of_validity / time_of_transmission, the receive time
// of every line, IMU sample times, vehicle ground truth. The SDK stamps what it receives on the same
// clock, so simulated and live recordings share one time base. A simulation run starts at a
// configurable epoch (default 2026-01-01T00:00:00Z) and advances only when the simulation steps it:
// it never reads the host's wall clock, so runs are reproducible.
#include <cstdint>

namespace slv::sim {

using SimTimeUs = std::int64_t;

// 2026-01-01T00:00:00Z as Unix microseconds.
inline constexpr SimTimeUs kDefaultSimEpochUs = 1'767'225'600'000'000;
inline constexpr SimTimeUs kMicrosecondsPerSecond = 1'000'000;

inline constexpr double secondsFromMicroseconds(SimTimeUs t) { return static_cast<double>(t) * 1e-6; }
inline constexpr SimTimeUs microsecondsFromSeconds(double seconds)
{
    // Rounded to the nearest microsecond so that 0.2 s is exactly 200000 us.
    return static_cast<SimTimeUs>(seconds * 1e6 + (seconds >= 0.0 ? 0.5 : -0.5));
}

class SimClock {
public:
    explicit SimClock(SimTimeUs start_us = kDefaultSimEpochUs) : start_us_(start_us), now_us_(start_us) {}

    SimTimeUs nowUs() const { return now_us_; }
    SimTimeUs startUs() const { return start_us_; }
    // Seconds since the start of the run, for models that want a small number.
    double elapsedSeconds() const { return secondsFromMicroseconds(now_us_ - start_us_); }
    void advanceUs(SimTimeUs dt_us) { now_us_ += dt_us; }

private:
    SimTimeUs start_us_;
    SimTimeUs now_us_;
};

} // namespace slv::sim
