#pragma once
// Maps the device's microsecond clock (monotonic from power-up, uint64) to the host's clock
// (docs/clock.md: microseconds since the Unix epoch) from time-sync exchanges: the host sends at
// host_send_us, the device stamps receipt and reply on its clock, the host stamps the reply's
// arrival at host_receive_us.
//
// Method (docs/clock.md): each exchange gives a point (device midpoint, host midpoint) whose error
// is the link's asymmetry over two, at most half its round trip. Of a sliding window of the latest
// exchanges the ones with the smallest round trips are kept (queueing and retries only ever add
// delay), a line host = offset + rate * device is fitted to them by least squares, points far off
// the line are rejected and the line refitted. A device reset (its time runs backwards, or jumps
// far from the line) starts over and is reported. Until enough exchanges over enough time have
// been seen the mapper is not locked and maps nothing.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace slv::clock {

struct SyncExchange {
    std::int64_t host_send_us = 0;        // host clock, us since the epoch
    std::uint64_t device_receive_us = 0;  // device clock
    std::uint64_t device_reply_us = 0;
    std::int64_t host_receive_us = 0;
};

enum class SyncResult : std::uint8_t {
    Accepted,     // kept in the window
    BadExchange,  // times out of order (reply before receipt, arrival before sending, a negative round trip): dropped
    DeviceReset,  // the device's clock went backwards or jumped: the mapping starts over from this exchange
};
[[nodiscard]] const char* describe(SyncResult result);

struct ClockMapperConfig {
    std::size_t window = 256;             // latest exchanges considered (77 s at one per 300 ms)
    double kept_fraction = 0.125;         // of them, this fraction with the smallest round trips is fitted,
    std::size_t min_kept = 16;            // but at least this many (while the window is short)
    std::size_t min_fit_points = 6;       // fewest kept exchanges to fit a line
    std::int64_t min_span_us = 2000000;   // device time the kept exchanges must span before the rate is trusted
    double max_uncertainty_us = 100.0;    // locked only while the uncertainty is below this
    double max_abs_rate_error = 1e-3;     // a fitted rate further than this from 1 (1000 ppm) is not a crystal: not locked
    std::int64_t reset_jump_us = 500000;  // an exchange this far off the line is a device reset
};

struct ClockEstimate {
    bool locked = false;
    double rate = 1.0;               // host us per device us
    double device_drift_ppm = 0.0;   // how much faster the device clock runs than the host's, ppm (1 / rate - 1)
    double uncertainty_us = 0.0;     // at the newest exchange, see uncertainty_at()
    double min_round_trip_us = 0.0;  // of the window: half of it bounds a constant link asymmetry, which no exchange reveals
    std::size_t exchanges = 0;       // in the window
    std::size_t fitted = 0;          // kept and not rejected
};

class DeviceClockMapper {
public:
    explicit DeviceClockMapper(ClockMapperConfig config = {}) : config_(config) {}

    SyncResult add(const SyncExchange& exchange);

    // Host time of a device time, or nothing while not locked (never a guessed time).
    [[nodiscard]] std::optional<std::int64_t> to_host_us(std::uint64_t device_us) const;
    // How far the mapping of `device_us` may be off, us: twice the fitted line's standard error
    // there plus the mean excess round trip of the fitted exchanges over the window's smallest,
    // over two (how much asymmetry their queueing can still hide). Grows away from the window.
    [[nodiscard]] double uncertainty_at(std::uint64_t device_us) const;

    [[nodiscard]] bool locked() const { return estimate_.locked; }
    [[nodiscard]] const ClockEstimate& estimate() const { return estimate_; }
    [[nodiscard]] std::size_t resets() const { return resets_; }
    [[nodiscard]] std::size_t rejected() const { return rejected_; }  // bad exchanges so far
    void reset();

private:
    struct Point {
        double device = 0.0;  // midpoint, us since device_ref_
        double host = 0.0;    // midpoint, us since host_ref_
        double round_trip = 0.0;
    };
    void refit();
    [[nodiscard]] double line_at(double device) const { return intercept_ + rate_ * (device - mean_device_); }

    ClockMapperConfig config_;
    std::vector<Point> window_;  // oldest first
    bool have_ref_ = false;
    std::uint64_t device_ref_ = 0;
    std::int64_t host_ref_ = 0;
    std::uint64_t last_device_us_ = 0;
    bool fitted_ = false;
    double intercept_ = 0.0;  // host (from host_ref_) at mean_device_
    double rate_ = 1.0;
    double mean_device_ = 0.0;
    double sxx_ = 0.0;
    double sigma_ = 0.0;
    double excess_ = 0.0;
    std::size_t fitted_count_ = 0;
    double newest_device_ = 0.0;
    ClockEstimate estimate_;
    std::size_t resets_ = 0;
    std::size_t rejected_ = 0;
};

}  // namespace slv::clock
