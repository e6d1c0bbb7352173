#include "slv/source/live_source.hpp"

#include <algorithm>
#include <thread>
#include <type_traits>
#include <utility>

#include "slv/navigation/dvl/host_clock.hpp"

namespace slv::source {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr std::size_t kReadChunk = 16 * 1024;

}  // namespace

LiveSource::LiveSource(std::string uri, std::string description, Connector connector, LiveOptions options,
                       std::unique_ptr<transport::ByteLink> first)
    : uri_(std::move(uri)),
      description_(std::move(description)),
      connector_(std::move(connector)),
      options_(std::move(options)),
      buffer_(kReadChunk),
      backoff_(options_.backoff_initial) {
    if (first) connect(std::move(first), now_us());
}

LiveSource::~LiveSource() {
    stop();
    if (link_) link_->close();
}

std::int64_t LiveSource::now_us() const { return options_.clock ? options_.clock() : navigation::dvl::host_realtime_us(); }

SourceInfo LiveSource::info() const {
    std::lock_guard lock(mutex_);
    SourceInfo i;
    i.uri = uri_;
    i.description = description_;
    i.live = true;
    i.device_info = device_info_;
    i.clock = "host realtime clock (CLOCK_REALTIME) when the bytes arrived";
    return i;
}

LiveStatus LiveSource::status() const {
    std::lock_guard lock(mutex_);
    LiveStatus s = status_;
    return s;
}

void LiveSource::send(const protocol::Command& command) {
    std::lock_guard lock(mutex_);
    commands_.push_back(writer_.frame(command));
}

void LiveSource::push_event(EventKind kind, transport::LinkStatus cause, std::string message, std::int64_t at_us) {
    queue_.push_back(Item{at_us, Event{kind, cause, std::move(message)}});
}

void LiveSource::connect(std::unique_ptr<transport::ByteLink> link, std::int64_t at_us) {
    link_ = std::move(link);
    last_bytes_at_ = Clock::now();
    backoff_ = options_.backoff_initial;
    {
        std::lock_guard lock(mutex_);
        status_.connected = true;
        ++status_.connections;
        // A device met again may be another one (or updated): ask again.
        device_info_.reset();
        if (options_.request_device_info) {
            protocol::Command c;
            c.type = protocol::CommandType::GetDeviceInfo;
            commands_.push_front(writer_.frame(c));
        }
    }
    push_event(EventKind::Connected, transport::LinkStatus::Ok, "connected to " + link_->name(), at_us);
}

void LiveSource::drop_link(transport::LinkStatus cause, const std::string& message, std::int64_t at_us) {
    link_->close();
    link_.reset();
    // A packet cut by the disconnect is counted as truncated, never joined to the next link's bytes.
    decoder_.finish();
    take_records(at_us);
    {
        std::lock_guard lock(mutex_);
        status_.connected = false;
        ++status_.disconnects;
        status_.last_error = message;
        status_.decoder = decoder_.counters();
    }
    push_event(EventKind::Disconnected, cause, message, at_us);
    retry_at_ = Clock::now() + backoff_;
}

void LiveSource::take_records(std::int64_t at_us) {
    for (device::Record& record : decoder_.take()) {
        if (const auto* reply = std::get_if<device::ReplyRecord>(&record)) {
            if (reply->reply.command == protocol::CommandType::GetDeviceInfo && reply->reply.status == protocol::ReplyStatus::Ok) {
                std::lock_guard lock(mutex_);
                device_info_ = reply->reply.device_info;
            }
        }
        std::visit([&](auto&& r) { queue_.push_back(Item{at_us, ItemValue(std::move(r))}); }, std::move(record));
    }
}

void LiveSource::write_pending() {
    while (link_) {
        std::vector<std::uint8_t> frame;
        {
            std::lock_guard lock(mutex_);
            if (commands_.empty()) return;
            frame = std::move(commands_.front());
            commands_.pop_front();
        }
        const transport::LinkResult r = link_->write(frame, options_.write_timeout);
        if (!r.ok()) drop_link(r.status, r.message, now_us());
    }
}

NextResult LiveSource::next_item(milliseconds timeout) {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (true) {
        if (!queue_.empty()) {
            NextResult r{NextStatus::Item, std::move(queue_.front())};
            queue_.pop_front();
            return r;
        }
        const Clock::time_point now = Clock::now();
        if (now >= deadline) return {NextStatus::Timeout, std::nullopt};
        if (!link_) {
            if (now < retry_at_) {
                std::this_thread::sleep_for(std::min(retry_at_, deadline) - now);
                continue;
            }
            transport::LinkOpen opened = connector_();
            if (opened.ok()) {
                connect(std::move(opened.link), now_us());
            } else {
                {
                    std::lock_guard lock(mutex_);
                    ++status_.connect_failures;
                    status_.last_error = opened.message;
                }
                push_event(EventKind::ConnectFailed, opened.status,
                           opened.message + "; next attempt in " + std::to_string(backoff_.count()) + " ms", now_us());
                retry_at_ = Clock::now() + backoff_;
                backoff_ = std::min(backoff_ * 2, options_.backoff_max);
            }
            continue;
        }
        write_pending();
        if (!link_) continue;
        const bool watch_silence = options_.silence_timeout.count() > 0;
        const Clock::time_point silent_at = watch_silence ? last_bytes_at_ + options_.silence_timeout : Clock::time_point::max();
        const auto wait = std::chrono::duration_cast<milliseconds>(std::min(deadline, silent_at) - Clock::now());
        const transport::LinkResult r = link_->read(buffer_, std::max(wait, milliseconds{0}));
        const std::int64_t at_us = now_us();
        if (r.ok()) {
            last_bytes_at_ = Clock::now();
            if (options_.on_bytes) options_.on_bytes(std::span<const std::uint8_t>(buffer_).first(r.bytes), at_us);
            decoder_.feed(std::span(buffer_).first(r.bytes), at_us);
            take_records(at_us);
            std::lock_guard lock(mutex_);
            status_.bytes_received += r.bytes;
            status_.decoder = decoder_.counters();
        } else if (r.status == transport::LinkStatus::Timeout) {
            if (Clock::now() >= silent_at) {
                drop_link(transport::LinkStatus::Silent,
                          link_->name() + ": no byte for " + std::to_string(options_.silence_timeout.count()) +
                              " ms; check that the device is streaming (StartStreaming) and the cable; reconnecting",
                          at_us);
            }
        } else {
            drop_link(r.status, r.message, at_us);
        }
    }
}

}  // namespace slv::source
