#pragma once
// Sequence bookkeeping of the USB packet stream and the frames it carries (docs/usb.md,
// "Sequence numbers and frames"). The device numbers the packets of its bulk stream +1 each;
// the tracker sees a jump forward as packets lost (one event with the count) and a step backward
// as a device reset (one event; the epoch counts the resets), and groups each feature
// packet with the profiles of the same frame sequence and epoch. A profile that does not belong to
// the frame in progress is counted, never attached to another frame.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slv/device/stream_decoder.hpp"

namespace slv::transport {

enum class UsbEventKind : std::uint8_t {
    Disconnected,     // the device left the bus: transfers ended with "no device"
    Reconnected,      // the same serial is back: interfaces claimed, transfers resubmitted, streaming restarted
    DeviceReset,      // the stream's sequence numbers restarted: a new epoch begins
    PacketsLost,      // a gap in the sequence numbers (count: packets missing)
    LinkSilent,       // streaming is on but no bytes arrived for the silence timeout
    Garbage,          // bytes that were not good frames (count: bytes skipped and frames rejected)
    TransferError,    // a bulk transfer failed for another reason than a gone device (resubmitted)
    ReconnectFailed,  // the device is back but could not be opened or restarted (count: attempts); polling goes on
};

[[nodiscard]] const char* describe(UsbEventKind kind);

struct UsbEvent {
    UsbEventKind kind = UsbEventKind::Disconnected;
    std::uint32_t epoch = 0;  // of the stream when it happened (DeviceReset: the new one)
    std::uint64_t count = 0;
    std::string message;  // what happened and what to do
};

// One frame of the device: its feature packet and the profiles of the same frame sequence that
// arrived with it (a profile missing: not streamed, lost in a gap or cut by a disconnection).
struct UsbFrame {
    std::uint32_t epoch = 0;
    device::FeatureRecord feature;
    std::optional<device::ProfileRecord> profiles[2];
};

struct StreamTrackerCounters {
    std::uint64_t packets = 0;
    std::uint64_t packets_lost = 0;
    std::uint64_t resets = 0;
    std::uint64_t frames = 0;
    std::uint64_t orphan_profiles = 0;  // profiles without their frame's feature packet
};

class UsbStreamTracker {
public:
    // Whether frames wait for their profiles (start streaming with the profile bit).
    void expect_profiles(bool on) { expect_profiles_ = on; }

    // A record of the bulk stream, in order: events and completed frames are appended.
    void on_record(const device::Record& record, std::vector<UsbEvent>& events, std::vector<UsbFrame>& frames);
    // The link broke (disconnection): the frame in progress is delivered as it is. The numbers
    // go on being checked against the last one seen: a device that restarted meanwhile shows as
    // one DeviceReset, a device that kept counting as the packets lost.
    void on_link_lost(std::vector<UsbFrame>& frames);

    [[nodiscard]] std::uint32_t epoch() const { return epoch_; }
    [[nodiscard]] const StreamTrackerCounters& counters() const { return counters_; }

private:
    void check_sequence(std::uint32_t sequence, std::vector<UsbEvent>& events, std::vector<UsbFrame>& frames);
    void flush(std::vector<UsbFrame>& frames);

    bool expect_profiles_ = true;
    std::optional<std::uint32_t> next_sequence_;
    std::optional<std::uint32_t> last_frame_sequence_;  // of the last feature packet, this epoch
    std::uint32_t epoch_ = 0;
    std::optional<UsbFrame> pending_;
    StreamTrackerCounters counters_{};
};

}  // namespace slv::transport
