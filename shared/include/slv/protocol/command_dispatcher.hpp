#pragma once
// The device's side of the commands: takes a decoded command and the device's state and produces
// the reply. The firmware calls it for every command packet; the host tests call it directly.
// It changes only the state it is given and says what changed (settings, a table) so that the
// caller reconfigures the extractor (StripeExtractor::configure) before the next frame.
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/protocol/commands.hpp"
#include "slv/protocol/table_upload.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"

namespace slv::protocol {

// The device's microsecond clock (monotonic from power-up, 64-bit: no wrap in a survey).
using TimeSource = std::uint64_t (*)(void* context);

struct DeviceState {
    DeviceInfo info;                                                   // what GetDeviceInfo answers
    stripe::ExtractionSettings settings;                               // in use; changed only by an accepted set
    TableReceiver* receiver = nullptr;                                 // the upload receiver (static on the device)
    triangulation::CompactSheetTable* tables[2] = {nullptr, nullptr};  // in use, per laser
    std::uint8_t streams = 0;                                          // kStreamFeatures | kStreamProfiles now on
    TimeSource now_us = nullptr;
    void* clock_context = nullptr;
    // Set by the dispatcher, cleared by the caller once it has reconfigured.
    bool settings_changed = false;
    bool table_changed[2] = {false, false};
};

// Does `command` on `state` and returns its reply. `receive_us` is the device time at which the
// command arrived (stamped by the link when its last byte came in); the time-sync reply carries
// it, and the time source read just before the reply is built.
[[nodiscard]] Reply dispatch(const Command& command, std::uint64_t receive_us, DeviceState& state);

// A packet of type `type` with `payload`, undecoded: decodes and dispatches it, or answers an
// unknown command type (0x40..0x5F) or a bad payload with the matching status. Writes the reply
// payload into `out` and its packet type into `reply_packet_type`; returns its size. A type
// outside the command range is not a command: no reply (0, reply_packet_type 0); 0 also if `out`
// is too small for the reply (kMaxReplyPayload always suffices).
// Not reentrant: the decoded command and its reply are kept in static scratch (552 + 464 bytes on x86-64),
// not on the stack; the firmware handles one command at a time.
[[nodiscard]] std::size_t handle_packet(std::uint8_t type, std::span<const std::uint8_t> payload, std::uint64_t receive_us,
                                        DeviceState& state, std::span<std::uint8_t> out, std::uint8_t& reply_packet_type);

}  // namespace slv::protocol
