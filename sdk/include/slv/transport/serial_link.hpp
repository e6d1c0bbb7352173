#pragma once
// A serial port as a ByteLink: termios raw mode (8N1, no flow control, no line editing) at a
// standard baud rate, opened exclusively (TIOCEXCL and an flock) so that a second user of the
// port is told it is busy instead of sharing its bytes.
#include <cstdint>
#include <optional>
#include <string>

#include "slv/transport/byte_link.hpp"

namespace slv::transport {

inline constexpr std::uint32_t kDefaultBaud = 115200;

struct SerialOptions {
    std::string path;  // /dev/ttyUSB0, /dev/pts/3, ...
    std::uint32_t baud = kDefaultBaud;
};

// Whether termios has a speed for `baud` (50 .. 4000000, the standard rates only).
[[nodiscard]] bool is_supported_baud(std::uint32_t baud);

// Opens and configures the port; status NotFound, PermissionDenied, Busy, BadArgument (not a
// terminal, unsupported baud) or IoError otherwise.
[[nodiscard]] LinkOpen open_serial(const SerialOptions& options);

}  // namespace slv::transport
