#pragma once
// A live sensor over a ByteLink: the bytes go through the SDK's StreamDecoder and come out as
// packet records. When the link dies (the device is gone, the link is silent for
// silence_timeout), the source says so with a Disconnected event, closes it and reconnects by
// itself with exponential backoff (a ConnectFailed event per failed attempt, Connected when it is
// back). On every connect it asks the device for its device info (GetDeviceInfo), which info()
// then reports. All of this happens inside next() (or the delivery thread): there is no other
// thread.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slv/device/command_writer.hpp"
#include "slv/device/stream_decoder.hpp"
#include "slv/source/source.hpp"
#include "slv/transport/byte_link.hpp"

namespace slv::source {

struct LiveOptions {
    std::chrono::milliseconds silence_timeout{2000};  // no byte for this long: the link is dead (0: never)
    std::chrono::milliseconds backoff_initial{50};    // first wait before reconnecting
    std::chrono::milliseconds backoff_max{2000};      // the wait doubles up to this
    std::chrono::milliseconds write_timeout{500};
    bool request_device_info = true;                  // send GetDeviceInfo on every connect
    std::chrono::milliseconds connect_timeout{2000};  // TCP
    std::function<std::int64_t()> clock;              // receive-time clock; empty: CLOCK_REALTIME
    // Every byte as read, before decoding, with its receive time (a raw log of the stream); called
    // on the thread that calls next().
    std::function<void(std::span<const std::uint8_t>, std::int64_t)> on_bytes;
};

// How the live source counts its link's life (status()).
struct LiveStatus {
    bool connected = false;
    std::uint64_t connections = 0;  // successful connects, the first included
    std::uint64_t connect_failures = 0;
    std::uint64_t disconnects = 0;
    std::uint64_t bytes_received = 0;
    std::string last_error;  // the last disconnect's or failed connect's message
    device::DecoderCounters decoder;
};

class LiveSource final : public Source {
public:
    // Makes a link: called for the first connection and every reconnection.
    using Connector = std::function<transport::LinkOpen()>;

    // `first` is the link open() already made (may be null: connect on the first next()).
    LiveSource(std::string uri, std::string description, Connector connector, LiveOptions options,
               std::unique_ptr<transport::ByteLink> first = nullptr);
    ~LiveSource() override;

    [[nodiscard]] bool is_live() const override { return true; }
    [[nodiscard]] SourceInfo info() const override;
    [[nodiscard]] LiveStatus status() const;

    // Queues a command frame for the device; it is written by next() (the delivery thread) on the
    // current link, before reading. Safe from any thread. Throws std::invalid_argument if the
    // command cannot be encoded.
    void send(const protocol::Command& command);

private:
    NextResult next_item(std::chrono::milliseconds timeout) override;
    void connect(std::unique_ptr<transport::ByteLink> link, std::int64_t now_us);
    void drop_link(transport::LinkStatus cause, const std::string& message, std::int64_t now_us);
    void take_records(std::int64_t now_us);
    void push_event(EventKind kind, transport::LinkStatus cause, std::string message, std::int64_t now_us);
    void write_pending();
    [[nodiscard]] std::int64_t now_us() const;

    std::string uri_;
    std::string description_;
    Connector connector_;
    LiveOptions options_;
    std::unique_ptr<transport::ByteLink> link_;
    device::StreamDecoder decoder_;
    std::deque<Item> queue_;
    std::vector<std::uint8_t> buffer_;
    std::chrono::steady_clock::time_point retry_at_{};
    std::chrono::milliseconds backoff_;
    std::chrono::steady_clock::time_point last_bytes_at_{};

    mutable std::mutex mutex_;  // guards what other threads see: info, status, the command queue
    std::optional<protocol::DeviceInfo> device_info_;
    LiveStatus status_;
    device::CommandWriter writer_;
    std::deque<std::vector<std::uint8_t>> commands_;
};

}  // namespace slv::source
