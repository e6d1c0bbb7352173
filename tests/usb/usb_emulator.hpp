#pragma once
// An emulated sensor on umockdev's fake USB bus (docs/usb.md, "Testing"): a umockdev ioctl handler
// that answers usbdevfs as the sensor would. Its descriptors are the SDK's
// (slv/transport/usb_descriptors.hpp); its bulk IN stream is real feature and profile packets
// (the golden stream's payloads, renumbered with the shared encoders) paced at a frame rate once
// the host starts streaming; its HID reports carry command frames into the shared command
// dispatcher (protocol::handle_packet) and its replies back. The test thread plugs, unplugs and
// replugs it; umockdev's own thread calls the handler.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/profile_packet.hpp"

typedef struct _UMockdevTestbed UMockdevTestbed;

namespace slv::test {

// One source frame: the feature packet and the two profiles the emulator sends for it.
struct SourceFrame {
    protocol::FeaturePacket feature;
    protocol::ProfilePacket profiles[2];
};

// The golden stream (tests/golden/protocol/stream_linear.bin) decoded into its five frames.
[[nodiscard]] std::vector<SourceFrame> golden_source_frames(const std::string& golden_dir);

// A packet the emulator handed to the host completely (every byte inside reaped bulk URBs).
struct SentPacket {
    std::uint32_t plug = 0;      // how many plugs before this one (0: the first)
    std::uint32_t sequence = 0;  // link sequence number
    std::uint8_t type = 0;
    std::vector<std::uint8_t> payload;
};

struct EmulatorConfig {
    std::string serial = "SLV-EMU-0001";
    double frames_per_second = 90.0;
    std::uint32_t max_frames = 0;     // 0: no limit
    std::vector<SourceFrame> frames;  // played in turn, renumbered
};

class UsbSensorEmulator {
public:
    UsbSensorEmulator(UMockdevTestbed* testbed, EmulatorConfig config);
    ~UsbSensorEmulator();
    UsbSensorEmulator(const UsbSensorEmulator&) = delete;
    UsbSensorEmulator& operator=(const UsbSensorEmulator&) = delete;

    // Adds the device to the testbed (the first plug at address 2, each replug at the next one).
    // `device_reset`: the device restarted while away (sequence numbers and frames from 0, streaming off);
    // otherwise it kept running and counting (a packet cut by the unplug is not sent again).
    void plug(bool device_reset = true);
    // The device leaves: URBs in flight complete with -ENODEV, every later ioctl fails with ENODEV,
    // then the device is removed from the testbed.
    void unplug();

    // Faults: the device stops sending while streaming (frames come due all the same and follow
    // in a burst when it resumes); bytes that are not a frame put into the stream; commands ignored.
    void set_stalled(bool stalled);
    void inject_garbage(std::vector<std::uint8_t> bytes);
    void set_commands_ignored(bool ignored);

    [[nodiscard]] std::string dev_node() const;  // /dev/bus/usb/001/NNN of the current plug
    [[nodiscard]] std::vector<SentPacket> sent() const;
    [[nodiscard]] std::uint32_t frames_produced() const;  // since the last plug
    [[nodiscard]] bool streaming() const;
    [[nodiscard]] std::size_t commands_handled() const;
    [[nodiscard]] std::size_t unknown_ioctls() const;
    [[nodiscard]] std::size_t reap_ioctls() const;  // REAPURB / REAPURBNDELAY calls, answered or not

    struct State;  // the handler's (public for the C callbacks)

private:
    std::unique_ptr<State> state_;
};

}  // namespace slv::test
