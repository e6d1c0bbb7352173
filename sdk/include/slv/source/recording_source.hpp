#pragma once
// A recording (*.slvrec) as a source: its frames, DVL lines and IMU samples as items, in file
// order, either paced by their timestamps (real time, or `speed` times faster) or as fast as
// they can be read; seek to an item index or a time; the items' count and duration are known at
// open (one pass over the file). Damage in the file is an event where it was found (the reader
// skips it and goes on); the end is NextStatus::End (EndOfStream to callbacks).
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slv/recording/recording_reader.hpp"
#include "slv/source/source.hpp"

namespace slv::source {

enum class Pacing {
    RealTime,  // item k is delivered (t_k - t_first) / speed after the first
    AsFastAsPossible,
};
[[nodiscard]] const char* describe(Pacing pacing);

struct ReplayOptions {
    Pacing pacing = Pacing::RealTime;
    double speed = 1.0;  // RealTime only: 2.0 plays twice as fast; must be > 0 and finite
};

class RecordingSource final : public Source {
public:
    // Throws std::runtime_error naming the file if it cannot be read as a recording (as
    // RecordingReader does), std::invalid_argument for a bad speed.
    RecordingSource(std::filesystem::path path, ReplayOptions options = {}, std::string uri = {});
    ~RecordingSource() override;

    [[nodiscard]] bool is_live() const override { return false; }
    [[nodiscard]] SourceInfo info() const override;

    // Items (frames, DVL lines, IMU samples) in the file, and the time from the first's to the
    // last's timestamp (microseconds; 0 for fewer than two items).
    [[nodiscard]] std::uint64_t item_count() const { return times_.size(); }
    [[nodiscard]] std::int64_t duration_us() const;
    [[nodiscard]] std::optional<std::int64_t> first_time_us() const;
    [[nodiscard]] std::uint64_t position() const { return position_; }  // index of the next item

    // The next item becomes item `index` (0-based; item_count() = the end). Returns false,
    // changing nothing, for an index beyond the end. Pacing restarts from that item. Not while
    // started (returns false).
    bool seek_index(std::uint64_t index);
    // The next item becomes the first whose timestamp is at or after `time_us` (the recording's
    // clock); false if there is none.
    bool seek_time(std::int64_t time_us);

private:
    NextResult next_item(std::chrono::milliseconds timeout) override;
    void reopen();
    // The next record that is an item (or damage), read ahead into pending_.
    void read_ahead();

    std::filesystem::path path_;
    ReplayOptions options_;
    std::string uri_;
    std::optional<calibration::SensorCalibration> calibration_;
    std::string clock_;
    std::vector<std::int64_t> times_;  // every item's timestamp, in file order
    std::unique_ptr<recording::RecordingReader> reader_;
    std::size_t damage_seen_ = 0;
    std::deque<Item> pending_;      // damage events and the next item, read ahead
    bool pending_is_item_ = false;  // pending_.back() is an item (not an event)
    bool at_end_ = false;
    std::uint64_t position_ = 0;  // items handed out
    // Pacing: item with timestamp t is due at anchor_ + (t - anchor_time_us_) / speed.
    std::optional<std::chrono::steady_clock::time_point> anchor_;
    std::int64_t anchor_time_us_ = 0;
    std::int64_t latest_time_us_ = 0;  // out-of-order timestamps are not waited for
};

}  // namespace slv::source
