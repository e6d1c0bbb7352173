#include "slv/transport/tcp_link.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <memory>
#include <utility>

#include "byte_link_fd.hpp"

namespace slv::transport {

namespace {

using Clock = std::chrono::steady_clock;

// Waits for a non-blocking connect: 0 or an errno value (ETIMEDOUT when the deadline passes).
int wait_for_connect(int fd, Clock::time_point deadline) {
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) return ETIMEDOUT;
        pollfd p{fd, POLLOUT, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(left));
        if (ready < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        if (ready == 0) return ETIMEDOUT;
        int error = 0;
        socklen_t length = sizeof(error);
        if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) != 0) return errno;
        return error;
    }
}

}  // namespace

LinkOpen open_tcp(const TcpOptions& options) {
    const std::string where = options.host + ":" + std::to_string(options.port);
    if (options.host.empty()) return {nullptr, LinkStatus::BadArgument, "tcp: no host given"};
    if (options.port == 0) return {nullptr, LinkStatus::BadArgument, "tcp " + where + ": port 0 cannot be connected to"};
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const int resolved = ::getaddrinfo(options.host.c_str(), std::to_string(options.port).c_str(), &hints, &found);
    if (resolved != 0) {
        return {nullptr, LinkStatus::NotFound,
                "tcp: cannot resolve " + options.host + ": " + ::gai_strerror(resolved) + "; check the host name"};
    }
    const Clock::time_point deadline = Clock::now() + options.connect_timeout;
    int last_error = 0;
    for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
        const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) {
            last_error = errno;
            continue;
        }
        int error = 0;
        if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0) error = errno == EINPROGRESS ? wait_for_connect(fd, deadline) : errno;
        if (error == 0) {
            const int one = 1;
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
            ::freeaddrinfo(found);
            auto link = std::make_unique<detail::FdLink>(fd, "tcp " + where,
                                                         "check that the device (or QEMU) is still running and serving that port");
            return {std::move(link), LinkStatus::Ok, {}};
        }
        ::close(fd);
        last_error = error;
        if (error == ETIMEDOUT) break;
    }
    ::freeaddrinfo(found);
    if (last_error == ETIMEDOUT) {
        return {nullptr, LinkStatus::Timeout,
                "tcp " + where + ": no answer within " + std::to_string(options.connect_timeout.count()) +
                    " ms; check the address and the network"};
    }
    if (last_error == EACCES || last_error == EPERM) {
        return {nullptr, LinkStatus::PermissionDenied, "tcp " + where + ": " + detail::error_text(last_error) + "; check the firewall"};
    }
    if (last_error == ECONNREFUSED || last_error == ENETUNREACH || last_error == EHOSTUNREACH) {
        return {
            nullptr, LinkStatus::NotFound,
            "tcp " + where + ": " + detail::error_text(last_error) + "; check that the device (or QEMU) is running and serving that port"};
    }
    return {nullptr, LinkStatus::IoError, "tcp " + where + ": " + detail::error_text(last_error)};
}

}  // namespace slv::transport
