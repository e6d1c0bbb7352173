// libFuzzer target: the USB source's read side (UsbByteQueue, usb_byte_queue.hpp), which puts the
// replies that came over HID into the bulk stream between its packets. Input: byte 0 the size of
// the stream's pieces (1..256), byte 1 after how many pieces a reply arrives (0: never), the rest
// the bulk stream (any bytes: garbage, packets, a packet cut anywhere). Read out in pieces of
// another size, the bytes must be the stream, in order, with whole copies of the reply frame put
// in between (checked exactly by a walk over (stream position, replies) states), at most as many
// as were pushed, and nothing else; the queue is large enough here never to overrun.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "slv/protocol/framing.hpp"
#include "slv/transport/usb_byte_queue.hpp"

namespace {

void check(bool ok) {
    if (!ok) __builtin_trap();
}

// True if `out` is `stream` with up to `max_replies` copies of `reply` put anywhere in between.
bool interleaved(const std::vector<std::uint8_t>& out, std::span<const std::uint8_t> stream, const std::vector<std::uint8_t>& reply,
                 std::size_t max_replies) {
    const std::size_t r = reply.size();
    if (out.size() < stream.size() || (out.size() - stream.size()) % r != 0) return false;
    const std::size_t k_end = (out.size() - stream.size()) / r;
    if (k_end > max_replies) return false;
    // reach[k][j]: out's first j + k r bytes are stream[0, j) with k replies put in.
    std::vector<std::vector<bool>> reach(k_end + 1, std::vector<bool>(stream.size() + 1, false));
    reach[0][0] = true;
    for (std::size_t k = 0; k <= k_end; ++k) {
        for (std::size_t j = 0; j <= stream.size(); ++j) {
            if (!reach[k][j]) continue;
            const std::size_t i = j + k * r;
            if (j < stream.size() && out[i] == stream[j]) reach[k][j + 1] = true;
            if (k < k_end && i + r <= out.size() && std::equal(reply.begin(), reply.end(), out.begin() + static_cast<std::ptrdiff_t>(i))) {
                reach[k + 1][j] = true;
            }
        }
    }
    return reach[k_end][stream.size()];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace slv;
    if (size < 2) return 0;
    const std::size_t piece = std::size_t{data[0]} + 1;
    const std::size_t reply_every = data[1];
    const std::span<const std::uint8_t> stream(data + 2, size - 2);

    // A reply as the HID side hands it over: one whole frame (GetDeviceInfo's reply type).
    const std::array<std::uint8_t, 5> payload{0x00, 0x01, 0x02, 0x03, 0x04};
    std::vector<std::uint8_t> reply(protocol::kFrameOverhead + payload.size());
    const protocol::EncodeResult e = protocol::encode_frame(0x60, 7, payload, reply);
    check(e.error == protocol::FrameError::None);
    reply.resize(e.size);

    transport::UsbByteQueue queue(1U << 22);
    std::vector<std::uint8_t> out;
    std::array<std::uint8_t, 97> buffer{};
    std::size_t pushed = 0;
    const auto drain = [&] {
        for (;;) {
            const transport::LinkResult r = queue.read(buffer, std::chrono::milliseconds(0));
            if (r.status != transport::LinkStatus::Ok) {
                check(r.status == transport::LinkStatus::Timeout);
                return;
            }
            check(r.bytes > 0 && r.bytes <= buffer.size());
            out.insert(out.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(r.bytes));
        }
    };
    std::size_t pieces = 0;
    for (std::size_t at = 0; at < stream.size(); at += piece) {
        queue.push_stream(stream.subspan(at, std::min(piece, stream.size() - at)));
        ++pieces;
        if (reply_every > 0 && pieces % reply_every == 0 && pushed < 8) {
            queue.push_reply(reply);
            ++pushed;
        }
        if (pieces % 3 == 0) drain();
    }
    drain();
    check(interleaved(out, stream, reply, pushed));
    // A failure comes after every byte before it, then stays.
    queue.fail(transport::LinkStatus::Gone, "fuzz: gone");
    check(queue.read(buffer, std::chrono::milliseconds(0)).status == transport::LinkStatus::Gone);
    check(queue.read(buffer, std::chrono::milliseconds(0)).status == transport::LinkStatus::Gone);
    return 0;
}
