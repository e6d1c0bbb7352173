#pragma once
// A TCP client connection as a ByteLink (QEMU's UART served on a socket, a serial-to-Ethernet
// bridge). The peer closing or resetting the connection reads as Gone.
#include <chrono>
#include <cstdint>
#include <string>

#include "slv/transport/byte_link.hpp"

namespace slv::transport {

struct TcpOptions {
    std::string host;  // name or numeric address (IPv6 without brackets)
    std::uint16_t port = 0;
    std::chrono::milliseconds connect_timeout{2000};
};

// Resolves and connects within connect_timeout; NotFound (no such host, refused), Timeout
// (no answer), BadArgument (port 0, empty host) or IoError otherwise.
[[nodiscard]] LinkOpen open_tcp(const TcpOptions& options);

}  // namespace slv::transport
