#pragma once
// What can go wrong on the USB link (docs/usb.md, "Errors and events"): a typed code with
// describe(), and the exception the USB transport throws, whose message says what to do.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace slv::transport {

enum class UsbErrorCode : std::uint8_t {
    NotFound,          // no sensor with the ids (and serial) on the bus
    PermissionDenied,  // the device node cannot be opened by this user
    Busy,              // another program (or handle) has claimed the interface
    Gone,              // the device left the bus
    Timeout,           // no reply to a command in time
    BadReply,          // a reply that does not decode or answers another command
    Refused,           // the device answered with a status other than ok
    Io,                // any other libusb / hidapi failure
    Closed,            // the sensor was closed
};

[[nodiscard]] const char* describe(UsbErrorCode code);

class UsbError : public std::runtime_error {
public:
    UsbError(UsbErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
    [[nodiscard]] UsbErrorCode code() const { return code_; }

private:
    UsbErrorCode code_;
};

}  // namespace slv::transport
