// libFuzzer target: the device's command handling (shared/protocol, the code the firmware runs) and
// the host's reply decoder. The input is a sequence of packets, each a type byte, a little-endian
// u16 length and that many payload bytes (a short last one takes what is left); each goes through
// handle_packet on one device state, so uploads and settings carry over from packet to packet. Every
// reply must decode and encode back to the same bytes, and the settings in use must stay valid;
// each packet is also offered to decode_reply as if it came from a device.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "slv/protocol/command_dispatcher.hpp"

namespace {

std::uint64_t clock_us = 0;
std::uint64_t now(void*) { return clock_us += 7; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace slv::protocol;
    // Large: not on the stack, as on the device.
    static TableReceiver receiver;
    static slv::triangulation::CompactSheetTable tables[2];
    static DeviceState state;
    static Reply reply;
    state = DeviceState{};
    state.receiver = &receiver;
    state.tables[0] = &tables[0];
    state.tables[1] = &tables[1];
    state.now_us = now;
    (void)receiver.begin(0, 0, 0);  // a refused begin ends any upload of the previous input

    std::size_t at = 0;
    while (at < size) {
        const std::uint8_t type = data[at++];
        std::size_t length = 0;
        if (at + 2 <= size) {
            length = data[at] | (std::size_t{data[at + 1]} << 8);
            at += 2;
        }
        if (length > size - at) length = size - at;
        const std::span<const std::uint8_t> payload(data + at, length);
        at += length;

        std::uint8_t out[kMaxReplyPayload];
        std::uint8_t reply_type = 0;
        const std::size_t n = handle_packet(type, payload, clock_us, state, out, reply_type);
        if (is_command_type(type)) {
            if (n == 0 || reply_type != type + kReplyTypeOffset) std::abort();
            if (decode_reply(reply_type, std::span<const std::uint8_t>(out, n), reply) != PayloadProblem::None) std::abort();
            std::uint8_t again[kMaxReplyPayload];
            if (encode_reply(reply, again) != n || std::memcmp(again, out, n) != 0) std::abort();
            (void)describe(reply.status);
            (void)describe(reply.problem);
            (void)describe(reply.upload);
        } else if (n != 0) {
            std::abort();
        }
        if (!slv::stripe::validate(state.settings).ok) std::abort();
        (void)decode_reply(type, payload, reply);
    }
    return 0;
}
