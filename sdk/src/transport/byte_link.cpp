#include "slv/transport/byte_link.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstring>

#include "byte_link_fd.hpp"

namespace slv::transport {

const char* describe(LinkStatus status) {
    switch (status) {
        case LinkStatus::Ok: return "ok";
        case LinkStatus::Timeout: return "timed out: nothing arrived in time";
        case LinkStatus::Gone: return "the device went away (unplugged, closed or reset by the peer)";
        case LinkStatus::PermissionDenied: return "permission denied: the user may not open the device";
        case LinkStatus::Busy: return "busy: another program holds the device";
        case LinkStatus::NotFound: return "not found: no such device, host or port";
        case LinkStatus::Silent: return "silent: connected, but the device sends nothing";
        case LinkStatus::BadArgument: return "bad argument: the link cannot be used as asked";
        case LinkStatus::Closed: return "closed: the link was closed by this program";
        case LinkStatus::Overrun: return "overrun: the reader fell behind and the link's queue is full";
        case LinkStatus::IoError: return "input/output error";
    }
    return "unknown link status";
}

namespace detail {

std::string error_text(int error_number) {
    std::array<char, 256> buffer{};
    return ::strerror_r(error_number, buffer.data(), buffer.size());  // GNU: returns the message
}

FdLink::FdLink(int fd, std::string name, std::string gone_advice) : fd_(fd), name_(std::move(name)), gone_advice_(std::move(gone_advice)) {}

FdLink::~FdLink() { close(); }

void FdLink::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

LinkResult FdLink::gone(const std::string& why) const { return {LinkStatus::Gone, 0, name_ + ": " + why + "; " + gone_advice_}; }

LinkResult FdLink::failure(int error_number, const char* doing) const {
    // EIO: a pseudo-terminal whose other side closed, a USB serial adapter pulled out.
    if (error_number == EIO || error_number == ENODEV || error_number == ENXIO || error_number == ECONNRESET || error_number == EPIPE ||
        error_number == ENOTCONN || error_number == ESHUTDOWN) {
        return gone(std::string(doing) + " failed: " + error_text(error_number));
    }
    return {LinkStatus::IoError, 0, name_ + ": " + doing + " failed: " + error_text(error_number) + "; close and open the source again"};
}

namespace {

using Clock = std::chrono::steady_clock;

// poll() for `events` until the deadline, retrying on EINTR: > 0 ready, 0 timeout, < 0 errno.
int wait_for(int fd, short events, Clock::time_point deadline, short& revents) {
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        pollfd p{fd, events, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(left, 0)));
        if (ready < 0) {
            if (errno == EINTR) continue;
            return -errno;
        }
        revents = p.revents;
        return ready;
    }
}

}  // namespace

LinkResult FdLink::read(std::span<std::uint8_t> into, std::chrono::milliseconds timeout) {
    if (fd_ < 0) return {LinkStatus::Closed, 0, name_ + ": read after close; open the source again"};
    if (into.empty()) return {LinkStatus::BadArgument, 0, name_ + ": read into an empty buffer"};
    short revents = 0;
    const int ready = wait_for(fd_, POLLIN, Clock::now() + timeout, revents);
    if (ready < 0) return failure(-ready, "poll");
    if (ready == 0) return {LinkStatus::Timeout, 0, {}};
    if ((revents & POLLNVAL) != 0) return {LinkStatus::Closed, 0, name_ + ": the descriptor is no longer open"};
    // POLLHUP with bytes still buffered: read them first; the hang-up shows as EOF or EIO next.
    while (true) {
        const ssize_t n = ::read(fd_, into.data(), into.size());
        if (n > 0) return {LinkStatus::Ok, static_cast<std::size_t>(n), {}};
        if (n == 0) return gone("end of stream (the other side closed)");
        if (errno == EINTR) continue;
        if (errno == EAGAIN) return {LinkStatus::Timeout, 0, {}};
        return failure(errno, "read");
    }
}

LinkResult FdLink::write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout) {
    if (fd_ < 0) return {LinkStatus::Closed, 0, name_ + ": write after close; open the source again"};
    const Clock::time_point deadline = Clock::now() + timeout;
    std::size_t done = 0;
    while (done < bytes.size()) {
        short revents = 0;
        const int ready = wait_for(fd_, POLLOUT, deadline, revents);
        if (ready < 0) return failure(-ready, "poll");
        if (ready == 0) {
            return {LinkStatus::Timeout, done,
                    name_ + ": could not write " + std::to_string(bytes.size() - done) + " of " + std::to_string(bytes.size()) +
                        " bytes in time; the device does not take its input (flow control, a stalled peer)"};
        }
        if ((revents & (POLLERR | POLLHUP)) != 0 && (revents & POLLOUT) == 0) {
            LinkResult r = gone("hung up while writing");
            r.bytes = done;
            return r;
        }
        // send() with MSG_NOSIGNAL on sockets: a reset peer must not raise SIGPIPE.
        struct stat st {};
        const bool socket = ::fstat(fd_, &st) == 0 && S_ISSOCK(st.st_mode);
        const ssize_t n = socket ? ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL)
                                 : ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n < 0 && errno != EINTR && errno != EAGAIN) {
            LinkResult r = failure(errno, "write");
            r.bytes = done;
            return r;
        }
    }
    return {LinkStatus::Ok, done, {}};
}

}  // namespace detail
}  // namespace slv::transport
