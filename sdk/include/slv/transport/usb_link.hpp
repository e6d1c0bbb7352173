#pragma once
// The sensor over USB as a ByteLink (docs/usb.md, "As a source"), so that a LiveSource reads it as
// it reads a serial port: read() returns the bulk IN stream's bytes in order, from a bounded queue
// filled on the UsbSensor's thread; write() sends a command frame over HID and puts the device's
// reply frame into the same byte stream, between two packets (never inside one), where a serial
// device would have sent it. The sensor does not reconnect by itself here: the LiveSource does,
// through its Connector (open_usb again).
#include <cstddef>
#include <cstdint>
#include <string>

#include "slv/transport/byte_link.hpp"
#include "slv/transport/usb_descriptors.hpp"
#include "slv/transport/usb_error.hpp"

namespace slv::transport {

struct UsbLinkOptions {
    std::string serial;  // empty: the first sensor found
    std::uint16_t vendor_id = kPlaceholderVendorId;
    std::uint16_t product_id = kPlaceholderProductId;
    // Bytes the link holds for a reader that falls behind (about 2 s of the full stream at 90
    // frames/s); beyond it, read() says Overrun instead of dropping bytes silently.
    std::size_t queue_bytes = 4u << 20;
    bool start_streaming = true;  // features and profiles, sent once the sensor is open
};

// The LinkStatus a UsbError code is reported as.
[[nodiscard]] LinkStatus link_status_of(UsbErrorCode code);

// Opens the sensor (UsbSensor) and, if asked, starts its stream. NotFound, PermissionDenied,
// Busy, Gone or IoError with UsbSensor's message (what to do) when it cannot.
[[nodiscard]] LinkOpen open_usb(const UsbLinkOptions& options);

}  // namespace slv::transport
