#pragma once
// The addresses open() understands (docs/sdk.md, "Sources"):
//   serial:///dev/ttyUSB0?baud=921600   a serial port (baud defaults to 115200)
//   tcp://127.0.0.1:5555, tcp://[::1]:5555   a TCP server carrying the device's byte stream (QEMU)
//   usb://  usb://SERIAL                  a USB sensor (first found, or by serial number)
//   anything else without "://" (or file:///path): a recording path
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace slv::source {

enum class UriScheme { Serial, Tcp, Usb, Recording };
[[nodiscard]] const char* describe(UriScheme scheme);

struct SourceUri {
    UriScheme scheme = UriScheme::Recording;
    std::string path;        // Serial: the device; Recording: the file
    std::uint32_t baud = 0;  // Serial
    std::string host;        // Tcp (IPv6 without brackets)
    std::uint16_t port = 0;  // Tcp
    std::string usb_serial;  // Usb: empty = the first sensor found
};

struct UriParse {
    std::optional<SourceUri> uri;
    std::string error;  // when !uri: which part is wrong and what is expected
};

[[nodiscard]] UriParse parse_source_uri(std::string_view text);

}  // namespace slv::source
