#pragma once
// The read side of the USB link (usb_link.hpp): the bulk stream's bytes handed from the sensor's
// thread to the reader in order, in a bounded queue. Reply frames that came over HID join the
// stream only between two packets (where the boundary parser holds nothing), never inside one. A
// full queue or a device that left is a failure, reported after the bytes before it.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "slv/transport/byte_link.hpp"

namespace slv::protocol {
class PacketParser;
}

namespace slv::transport {

class UsbByteQueue {
public:
    explicit UsbByteQueue(std::size_t capacity);
    ~UsbByteQueue();

    void set_name(std::string name);  // for messages ("usb sensor SLV-0042 (bus 1, address 2)")
    [[nodiscard]] std::string name() const;

    // The sensor's thread: stream bytes in order. Past the capacity: Overrun, nothing more kept.
    void push_stream(std::span<const std::uint8_t> bytes);
    // A whole reply frame: queued now if the stream is between packets, else at the next boundary.
    void push_reply(std::vector<std::uint8_t> frame);
    // The first failure (Gone, ...) is kept; read() reports it once the queue is empty.
    void fail(LinkStatus status, const std::string& message);

    // ByteLink::read's contract: Ok with bytes, Timeout, or the failure.
    [[nodiscard]] LinkResult read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout);

private:
    bool room_for(std::size_t n);  // false (and Overrun set) when n more bytes do not fit
    void put_replies();

    mutable std::mutex mutex_;
    std::condition_variable arrived_;
    std::deque<std::uint8_t> bytes_;
    std::size_t capacity_;
    std::unique_ptr<protocol::PacketParser> boundary_;  // finds the packet boundaries
    std::deque<std::vector<std::uint8_t>> replies_;     // waiting for a boundary
    LinkStatus failure_ = LinkStatus::Ok;
    std::string failure_message_;
    std::string name_ = "usb sensor";
};

}  // namespace slv::transport
