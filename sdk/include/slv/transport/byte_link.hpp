#pragma once
// A bidirectional byte stream to the sensor (docs/sdk.md, "Sources"): serial port, TCP socket
// (QEMU's UART), USB (usb_link.hpp). One thread uses a link at a time; every failure is a typed status
// with a message that says what to do, never an exception from read or write.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace slv::transport {

enum class LinkStatus {
    Ok,
    Timeout,           // read: nothing arrived in time (not an error by itself)
    Gone,              // the device or the peer went away (unplugged, EOF, reset)
    PermissionDenied,  // the OS refused to open it
    Busy,              // another program holds the port
    NotFound,          // no such device, host or port
    Silent,            // connected, but nothing arrived for too long (the source's judgement)
    BadArgument,       // the request itself is wrong (unsupported baud, not a tty, bad address)
    Closed,            // used after close()
    Overrun,           // the link's queue filled because nobody read: bytes after it were not kept
    IoError,           // any other OS error (the message holds its text)
};
[[nodiscard]] const char* describe(LinkStatus status);

struct LinkResult {
    LinkStatus status = LinkStatus::Ok;
    std::size_t bytes = 0;  // read: bytes stored; write: bytes written (all of them when Ok)
    std::string message;    // empty when Ok or Timeout; otherwise what failed and what to do
    [[nodiscard]] bool ok() const { return status == LinkStatus::Ok; }
};

class ByteLink {
public:
    virtual ~ByteLink() = default;
    // Waits up to `timeout` for bytes; Ok with bytes > 0, Timeout with bytes == 0, or an error.
    virtual LinkResult read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout) = 0;
    // Writes every byte (waiting up to `timeout` for room), or reports why not.
    virtual LinkResult write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout) = 0;
    // Releases the device; later reads and writes say Closed. Idempotent.
    virtual void close() = 0;
    // What it is connected to, for messages ("serial /dev/ttyUSB0 at 921600 baud").
    [[nodiscard]] virtual std::string name() const = 0;
};

// An attempt to open a link: the link, or why there is none.
struct LinkOpen {
    std::unique_ptr<ByteLink> link;
    LinkStatus status = LinkStatus::Ok;
    std::string message;
    [[nodiscard]] bool ok() const { return link != nullptr; }
};

}  // namespace slv::transport
