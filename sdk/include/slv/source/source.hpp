#pragma once
// One source of sensor data (docs/sdk.md, "Sources"): a live device over a ByteLink (serial, TCP,
// QEMU's UART; USB later) and a recording implement the same interface. It says whether it is
// live and what it knows about the sensor, and hands out items (a raw frame, a decoded packet
// record, a DVL line, an IMU sample, or an event) either one at a time (next) or through a
// callback on the source's own delivery thread (start).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "slv/calibration/calibration_file.hpp"
#include "slv/device/stream_decoder.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/recording/records.hpp"
#include "slv/transport/byte_link.hpp"

namespace slv::source {

enum class EventKind {
    Connected,      // a live link came up (first time or again)
    Disconnected,   // a live link went down (cause says why); the source reconnects by itself
    ConnectFailed,  // an attempt to (re)connect failed; the next one follows after a backoff
    Damage,         // a recording's bytes were damaged here (skipped; the reader goes on)
    EndOfStream,    // a recording ended (callbacks only: next() says End)
};
[[nodiscard]] const char* describe(EventKind kind);

struct Event {
    EventKind kind = EventKind::Connected;
    transport::LinkStatus cause = transport::LinkStatus::Ok;  // Disconnected, ConnectFailed
    std::string message;                                      // what happened and what to do
};

// What an item holds. The packet records are the StreamDecoder's (slv/device/stream_decoder.hpp).
using ItemValue = std::variant<recording::FrameRecord, device::FeatureRecord, device::ProfileRecord, device::TelemetryRecord,
                               device::ReplyRecord, recording::DvlLineRecord, recording::ImuSampleRecord, Event>;

struct Item {
    // Microseconds since the Unix epoch. Live: the host's realtime clock when the bytes arrived.
    // Replay: the record's timestamp on the recording's clock (docs/recording.md).
    std::int64_t time_us = 0;
    ItemValue value;
};

// What the source knows about the sensor.
struct SourceInfo {
    std::string uri;          // as given to open()
    std::string description;  // "recording survey.slvrec", "serial /dev/ttyUSB0 at 921600 baud"
    bool live = false;
    std::optional<calibration::SensorCalibration> calibration;  // a recording's metadata record
    std::optional<protocol::DeviceInfo> device_info;            // a live device's GetDeviceInfo reply
    std::string clock;                                          // which clock Item::time_us is on
};

enum class NextStatus {
    Item,     // `item` holds the next item
    Timeout,  // nothing within the timeout (a live source, or replay paced to later)
    End,      // a recording ended; live sources never end
    Busy,     // the source is started: its delivery thread calls next(), nobody else may
};
[[nodiscard]] const char* describe(NextStatus status);

struct NextResult {
    NextStatus status = NextStatus::Timeout;
    std::optional<Item> item;
};

using ItemCallback = std::function<void(const Item&)>;

class Source {
public:
    virtual ~Source();  // stop()s; derived classes must stop() in their own destructor first
    Source(const Source&) = delete;
    Source& operator=(const Source&) = delete;

    [[nodiscard]] virtual bool is_live() const = 0;
    [[nodiscard]] virtual SourceInfo info() const = 0;  // a copy: safe from any thread

    // The next item, waiting up to `timeout`.
    [[nodiscard]] NextResult next(std::chrono::milliseconds timeout);

    // Callback form: one delivery thread, owned by the source, calls `on_item` for every item in
    // order (the same items next() would give), and once with an EndOfStream event when a
    // recording ends, after which the thread ends. The callback must not call next(); it may call
    // stop(). A callback that throws ends the delivery (the exception goes nowhere else). Returns
    // false if already started.
    bool start(ItemCallback on_item);
    // Stops the delivery thread and waits for it (unless called from the callback). Idempotent.
    void stop();
    // Waits until the delivery thread ended (a recording's end, or stop()).
    void wait();
    [[nodiscard]] bool started() const { return started_.load(); }

protected:
    Source() = default;
    [[nodiscard]] virtual NextResult next_item(std::chrono::milliseconds timeout) = 0;

private:
    void deliver(ItemCallback on_item);

    std::mutex control_;
    std::thread thread_;
    std::atomic<bool> started_{false};
    std::atomic<bool> stop_requested_{false};
    std::atomic<std::thread::id> delivery_id_{};
};

}  // namespace slv::source
