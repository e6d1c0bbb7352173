#pragma once
// The sensor over USB (docs/usb.md): the packet stream read from the vendor interface's bulk IN
// endpoint with libusb's asynchronous transfers (several in flight, resubmitted on completion,
// libusb's events handled on the sensor's own thread) and the commands sent through the HID
// interface with hidapi (hidapi-libusb), each waiting for its reply with a timeout.
//
// Threads: the callbacks run on the sensor's thread, one at a time, in stream order; they must not
// call close(). Commands may be sent from any thread (one at a time; they do not wait for the
// stream). When the device leaves, on_event gets Disconnected; the sensor polls for the same serial,
// reclaims it, resubmits its transfers, sends start streaming again if it was on and reports
// Reconnected. close() (or the destructor) stops and joins the thread.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "slv/clock/device_clock_mapper.hpp"
#include "slv/device/stream_decoder.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/transport/usb_descriptors.hpp"
#include "slv/transport/usb_error.hpp"
#include "slv/transport/usb_stream_tracker.hpp"

namespace slv::transport {

struct UsbSensorInfo {
    std::uint16_t vendor_id = 0;
    std::uint16_t product_id = 0;
    std::uint8_t bus = 0;
    std::uint8_t address = 0;
    std::string serial;  // empty when the device could not be opened (see `problem`)
    std::string manufacturer;
    std::string product;
    std::string problem;  // why the strings could not be read (permission denied...), empty if they were
};

// The sensors on the bus with these ids (opened briefly to read their strings).
[[nodiscard]] std::vector<UsbSensorInfo> enumerate_usb_sensors(std::uint16_t vendor_id = kPlaceholderVendorId,
                                                               std::uint16_t product_id = kPlaceholderProductId);

struct UsbSensorOptions {
    std::string serial;  // empty: the first sensor found
    std::uint16_t vendor_id = kPlaceholderVendorId;
    std::uint16_t product_id = kPlaceholderProductId;
    int transfers_in_flight = 4;
    int transfer_bytes = 16384;  // per bulk IN transfer (a multiple of 64)
    std::chrono::milliseconds command_timeout{1000};
    std::chrono::milliseconds silence_timeout{1000};  // streaming on and no bytes this long: LinkSilent
    std::chrono::milliseconds reconnect_poll{100};    // how often a gone device is looked for
    bool reconnect = true;
};

struct UsbSensorCallbacks {
    // Every byte read from the stream, in order, with the host time of the read (us, docs/clock.md).
    std::function<void(std::span<const std::uint8_t> bytes, std::int64_t host_receive_us)> on_bytes;
    // Every decoded record, in order, with the stream's epoch.
    std::function<void(const device::Record& record, std::uint32_t epoch)> on_record;
    // Frames: a feature packet with its profiles (UsbStreamTracker).
    std::function<void(const UsbFrame& frame)> on_frame;
    std::function<void(const UsbEvent& event)> on_event;
};

struct UsbSensorCounters {
    std::uint64_t bytes = 0;
    std::uint64_t transfers_completed = 0;
    std::uint64_t transfer_errors = 0;
    std::uint64_t disconnections = 0;
    std::uint64_t reconnections = 0;
    std::uint64_t commands = 0;
    std::uint64_t stale_replies = 0;  // HID frames that were not the awaited reply (late replies of timed-out commands)
    device::DecoderCounters decoder;  // of the current connection's decoder
    StreamTrackerCounters tracker;
};

class UsbSensor {
public:
    // Opens the sensor with options.serial (or the first), claims both interfaces, starts the
    // transfers and the thread. Throws UsbError (NotFound, PermissionDenied, Busy, Io) saying what to do.
    UsbSensor(UsbSensorOptions options, UsbSensorCallbacks callbacks);
    ~UsbSensor();
    UsbSensor(const UsbSensor&) = delete;
    UsbSensor& operator=(const UsbSensor&) = delete;

    // Stops the stream (no command is sent), cancels the transfers and joins the thread.
    void close();

    [[nodiscard]] UsbSensorInfo info() const;
    [[nodiscard]] bool connected() const;
    [[nodiscard]] UsbSensorCounters counters() const;

    // Commands (docs/protocol-commands.md) over HID. Each throws UsbError: Timeout, Gone, BadReply,
    // Closed; Refused when the device's status is not ok (the message carries its reason).
    [[nodiscard]] protocol::Reply command(const protocol::Command& command);
    // A command frame already encoded (docs/protocol.md framing, as a LiveSource writes it) and its
    // reply, whatever the reply's status (no Refused). Throws UsbError: BadReply when the frame is
    // not a command frame, Timeout, Gone, Closed.
    [[nodiscard]] protocol::Reply send_frame(std::span<const std::uint8_t> frame);
    [[nodiscard]] protocol::DeviceInfo device_info();
    [[nodiscard]] std::uint32_t get_setting(std::uint8_t id);
    std::uint32_t set_setting(std::uint8_t id, std::uint32_t value);  // the value now in use
    [[nodiscard]] protocol::AllSettings get_all_settings();
    // A stored compact table to laser 0 or 1 in chunks (begin, chunks, commit): the final progress.
    protocol::UploadProgress upload_table(int laser, std::span<const std::uint8_t> table,
                                          std::size_t chunk_bytes = protocol::kMaxChunkBytes);
    std::uint8_t start_streaming(std::uint8_t streams = protocol::kStreamFeatures | protocol::kStreamProfiles);
    void stop_streaming();
    // One exchange for the clock mapping; feature records carry host exposure times once locked.
    clock::SyncResult time_sync();
    [[nodiscard]] clock::ClockEstimate clock_estimate() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace slv::transport
