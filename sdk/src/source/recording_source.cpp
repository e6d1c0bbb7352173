#include "slv/source/recording_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

namespace slv::source {

namespace {

using Clock = std::chrono::steady_clock;
using recording::RecordType;

bool is_item(const recording::Record& r) { return r.is(RecordType::Frame) || r.is(RecordType::DvlLine) || r.is(RecordType::ImuSample); }

Item to_item(const recording::Record& r) {
    if (r.is(RecordType::Frame)) return Item{r.timestamp_us, recording::decode_frame(r)};
    if (r.is(RecordType::DvlLine)) return Item{r.timestamp_us, recording::decode_dvl_line(r)};
    return Item{r.timestamp_us, recording::decode_imu_sample(r)};
}

}  // namespace

const char* describe(Pacing pacing) {
    switch (pacing) {
        case Pacing::RealTime: return "real time (by the recording's timestamps, times the speed)";
        case Pacing::AsFastAsPossible: return "as fast as possible";
    }
    return "unknown pacing";
}

RecordingSource::RecordingSource(std::filesystem::path path, ReplayOptions options, std::string uri)
    : path_(std::move(path)), options_(options), uri_(uri.empty() ? path_.string() : std::move(uri)) {
    if (!(options_.speed > 0.0) || !std::isfinite(options_.speed)) {
        throw std::invalid_argument("replay of " + path_.string() + ": speed " + std::to_string(options_.speed) +
                                    " must be a finite number > 0 (1.0: real time)");
    }
    // One pass: the metadata, and every item's timestamp (for the count, the duration and seeks).
    recording::RecordingReader index(path_, recording::FileKind::Recording);
    while (std::optional<recording::Record> r = index.next()) {
        if (r->is(RecordType::Metadata) && !calibration_) {
            const recording::RecordingMetadata m = recording::decode_metadata(*r);
            calibration_ = m.calibration;
            clock_ = m.clock_source;
        } else if (is_item(*r)) {
            times_.push_back(r->timestamp_us);
        }
    }
    reopen();
}

RecordingSource::~RecordingSource() { stop(); }

SourceInfo RecordingSource::info() const {
    SourceInfo i;
    i.uri = uri_;
    i.description = "recording " + path_.string();
    i.live = false;
    i.calibration = calibration_;
    i.clock = clock_.empty() ? std::string(recording::kClockHostRealtime) : clock_;
    return i;
}

std::int64_t RecordingSource::duration_us() const { return times_.size() < 2 ? 0 : times_.back() - times_.front(); }

std::optional<std::int64_t> RecordingSource::first_time_us() const {
    if (times_.empty()) return std::nullopt;
    return times_.front();
}

void RecordingSource::reopen() {
    reader_ = std::make_unique<recording::RecordingReader>(path_, recording::FileKind::Recording);
    damage_seen_ = 0;
    pending_.clear();
    pending_is_item_ = false;
    at_end_ = false;
    position_ = 0;
    anchor_.reset();
    latest_time_us_ = times_.empty() ? 0 : times_.front();
}

bool RecordingSource::seek_index(std::uint64_t index) {
    if (started() || index > times_.size()) return false;
    reopen();
    // The reader cannot jump: skip records up to the item (their payloads are read, not decoded).
    while (position_ < index) {
        std::optional<recording::Record> r = reader_->next();
        if (!r) break;
        if (is_item(*r)) ++position_;
    }
    damage_seen_ = reader_->damage().size();  // damage before the seek point is not this replay's
    return true;
}

bool RecordingSource::seek_time(std::int64_t time_us) {
    for (std::size_t k = 0; k < times_.size(); ++k) {
        if (times_[k] >= time_us) return seek_index(k);
    }
    return false;
}

void RecordingSource::read_ahead() {
    while (!pending_is_item_ && !at_end_) {
        std::optional<recording::Record> r = reader_->next();
        const std::vector<recording::Damage>& damage = reader_->damage();
        for (; damage_seen_ < damage.size(); ++damage_seen_) {
            pending_.push_back(Item{latest_time_us_, Event{EventKind::Damage, transport::LinkStatus::Ok,
                                                           path_.string() + ": " + damage[damage_seen_].describe()}});
        }
        if (!r) {
            at_end_ = true;
        } else if (is_item(*r)) {
            try {
                pending_.push_back(to_item(*r));
                pending_is_item_ = true;
            } catch (const std::runtime_error& e) {
                // Its CRC was good but its payload is malformed (a writer's bug): reported in its
                // place, counted as delivered so that positions stay item indices.
                pending_.push_back(Item{latest_time_us_, Event{EventKind::Damage, transport::LinkStatus::Ok, e.what()}});
                ++position_;
            }
        }
    }
}

NextResult RecordingSource::next_item(std::chrono::milliseconds timeout) {
    read_ahead();
    if (pending_.empty()) return {NextStatus::End, std::nullopt};
    Item& front = pending_.front();
    const bool item = pending_.size() == 1 && pending_is_item_;
    if (item && options_.pacing == Pacing::RealTime) {
        const Clock::time_point now = Clock::now();
        if (!anchor_) {
            anchor_ = now;
            anchor_time_us_ = front.time_us;
            latest_time_us_ = front.time_us;
        }
        // An earlier timestamp than one delivered is not waited for (time does not run back).
        const std::int64_t t = std::max(front.time_us, latest_time_us_);
        const auto offset =
            std::chrono::microseconds(static_cast<std::int64_t>(std::llround(double(t - anchor_time_us_) / options_.speed)));
        const Clock::time_point due = *anchor_ + std::chrono::duration_cast<Clock::duration>(offset);
        if (due > now) {
            if (due > now + timeout) {
                std::this_thread::sleep_for(timeout);
                return {NextStatus::Timeout, std::nullopt};
            }
            std::this_thread::sleep_until(due);
        }
        latest_time_us_ = t;
    }
    NextResult r{NextStatus::Item, std::move(front)};
    pending_.pop_front();
    if (item) {
        pending_is_item_ = false;
        ++position_;
        latest_time_us_ = std::max(latest_time_us_, r.item->time_us);
    }
    return r;
}

}  // namespace slv::source
