// The USB link's read queue (slv/transport/usb_byte_queue.hpp) on frames made by hand: order,
// replies put between packets and never inside one, the bound, the failure after the bytes.
#include <catch2/catch.hpp>
#include <numeric>
#include <vector>

#include "slv/protocol/framing.hpp"
#include "slv/transport/usb_byte_queue.hpp"

using namespace slv;
using namespace slv::transport;

namespace {

std::vector<std::uint8_t> frame(std::uint8_t type, std::uint32_t sequence, std::size_t payload_bytes) {
    std::vector<std::uint8_t> payload(payload_bytes);
    std::iota(payload.begin(), payload.end(), static_cast<std::uint8_t>(sequence));
    std::vector<std::uint8_t> out(protocol::kFrameOverhead + payload_bytes);
    const protocol::EncodeResult r = protocol::encode_frame(type, sequence, payload, out);
    REQUIRE(r.error == protocol::FrameError::None);
    return out;
}

std::vector<std::uint8_t> read_all(UsbByteQueue& q, LinkResult& last) {
    std::vector<std::uint8_t> all;
    std::vector<std::uint8_t> buffer(7);  // small reads: the queue hands out what fits
    while (true) {
        last = q.read(buffer, std::chrono::milliseconds(0));
        if (!last.ok()) return all;
        all.insert(all.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(last.bytes));
    }
}

std::vector<std::uint8_t> joined(std::initializer_list<std::vector<std::uint8_t>> parts) {
    std::vector<std::uint8_t> all;
    for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
    return all;
}

}  // namespace

TEST_CASE("usb byte queue: a reply waits for the end of the packet the stream is in", "[usb][queue]") {
    const std::vector<std::uint8_t> a = frame(0x01, 0, 120);
    const std::vector<std::uint8_t> b = frame(0x02, 1, 80);
    const std::vector<std::uint8_t> reply = frame(0x21, 0, 9);
    UsbByteQueue q(1 << 16);
    const std::span<const std::uint8_t> as(a);
    q.push_stream(as.first(50));
    q.push_reply(reply);  // the stream is inside packet a
    // The rest of a and all of b in one piece: the reply goes between them.
    q.push_stream(joined({std::vector<std::uint8_t>(as.begin() + 50, as.end()), b}));
    LinkResult last;
    CHECK(read_all(q, last) == joined({a, reply, b}));
    CHECK(last.status == LinkStatus::Timeout);
}

TEST_CASE("usb byte queue: between packets a reply is queued at once, after garbage too", "[usb][queue]") {
    const std::vector<std::uint8_t> a = frame(0x01, 0, 30);
    const std::vector<std::uint8_t> reply = frame(0x21, 0, 9);
    const std::vector<std::uint8_t> garbage{0x00, 0x11, 0x22};
    UsbByteQueue q(1 << 16);
    q.push_stream(a);
    q.push_stream(garbage);
    q.push_reply(reply);
    LinkResult last;
    CHECK(read_all(q, last) == joined({a, garbage, reply}));
}

TEST_CASE("usb byte queue: past its capacity it says Overrun after the bytes that fit, and keeps no more", "[usb][queue]") {
    UsbByteQueue q(100);
    q.set_name("usb sensor SLV-TEST");
    const std::vector<std::uint8_t> first(80, 0x00);
    q.push_stream(first);
    q.push_stream(std::vector<std::uint8_t>(30, 0x00));
    q.push_stream(std::vector<std::uint8_t>(5, 0x00));  // after the overrun: not kept either
    LinkResult last;
    CHECK(read_all(q, last).size() == 80);
    CHECK(last.status == LinkStatus::Overrun);
    CHECK_THAT(last.message, Catch::StartsWith("usb sensor SLV-TEST: the reader fell behind: 100 bytes") && Catch::Contains("queue_bytes"));
    std::vector<std::uint8_t> buffer(8);
    CHECK(q.read(buffer, std::chrono::milliseconds(0)).status == LinkStatus::Overrun);  // it stays
}

TEST_CASE("usb byte queue: a device gone is reported after the bytes before it, with its name", "[usb][queue]") {
    UsbByteQueue q(1 << 10);
    q.set_name("usb sensor SLV-TEST");
    q.push_stream(std::vector<std::uint8_t>(10, 0x00));
    q.fail(LinkStatus::Gone, "the sensor left the bus");
    q.fail(LinkStatus::IoError, "later");  // the first failure is the one reported
    LinkResult last;
    CHECK(read_all(q, last).size() == 10);
    CHECK(last.status == LinkStatus::Gone);
    CHECK(last.message == "usb sensor SLV-TEST: the sensor left the bus");
}
