#pragma once
// The frame loop's command input (docs/firmware.md): the link's received bytes go through a
// PacketParser (it rescans after garbage); each command packet goes to the shared dispatcher
// (protocol::handle_packet) with the device's state, and the reply is queued on the packet sink
// (the same sequence numbers as the data packets). What a command changed reconfigures the loop
// before the next frame: settings (LoopSettings::extraction), a committed table upload (stored on
// the board, read back by the loop), the streams (the sink's feature / profile switches).
//
// Holds the parser (about 20 KiB) and the table receiver (about 63 KiB): make it static.
#include <array>
#include <cstdint>
#include <span>

#include "frame_loop.hpp"
#include "packet_sink.hpp"
#include "slv/protocol/command_dispatcher.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/protocol/table_upload.hpp"

namespace slv::firmware {

struct CommandLinkCounters {
    std::uint32_t commands = 0;            // command packets handled (a reply was queued or refused)
    std::uint32_t not_commands = 0;        // accepted packets outside the command range: ignored
    std::uint32_t replies_refused = 0;     // replies the sink's queue could not take
    std::uint32_t reconfigure_failed = 0;  // a change after which the loop is not configured (refused, or a table missing)
};

class CommandLink final : public CommandInput {
public:
    CommandLink(FrameLoop& loop, PacketSink& sink, board::Clock& clock) : loop_(loop), sink_(sink), clock_(clock) {}

    // Takes the device's identity and the loop's and sink's present settings and streams as the
    // state commands start from; call after the loop's first configure().
    void start(const protocol::DeviceInfo& info);

    void receive(std::span<const std::uint8_t> bytes) override;

    [[nodiscard]] const protocol::ParserCounters& parser_counters() const { return parser_.counters(); }
    [[nodiscard]] const CommandLinkCounters& counters() const { return counters_; }
    [[nodiscard]] const protocol::DeviceState& state() const { return state_; }

private:
    void handle(const protocol::Packet& packet, std::uint64_t receive_us);
    void apply_changes();

    FrameLoop& loop_;
    PacketSink& sink_;
    board::Clock& clock_;
    CommandLinkCounters counters_{};
    protocol::DeviceState state_{};
    std::array<std::uint8_t, protocol::kMaxReplyPayload> reply_{};
    protocol::PacketParser parser_{};
    protocol::TableReceiver receiver_{};
};

}  // namespace slv::firmware
