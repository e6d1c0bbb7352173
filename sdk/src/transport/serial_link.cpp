#include "slv/transport/serial_link.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <memory>
#include <utility>

#include "byte_link_fd.hpp"

namespace slv::transport {

namespace {

struct BaudSpeed {
    std::uint32_t baud;
    speed_t speed;
};
constexpr std::array<BaudSpeed, 30> kSpeeds{
    {{50, B50},           {75, B75},           {110, B110},         {134, B134},         {150, B150},         {200, B200},
     {300, B300},         {600, B600},         {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
     {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},   {230400, B230400},
     {460800, B460800},   {500000, B500000},   {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
     {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000}}};

const BaudSpeed* find_speed(std::uint32_t baud) {
    for (const BaudSpeed& s : kSpeeds) {
        if (s.baud == baud) return &s;
    }
    return nullptr;
}

LinkOpen refused(LinkStatus status, std::string message) { return {nullptr, status, std::move(message)}; }

LinkOpen open_failure(int error_number, const std::string& path) {
    const std::string what = "cannot open serial port " + path + ": " + detail::error_text(error_number);
    switch (error_number) {
        case ENOENT:
        case ENODEV:
        case ENXIO: return refused(LinkStatus::NotFound, what + "; check the path and that the device is plugged in");
        case EACCES:
        case EPERM:
            return refused(LinkStatus::PermissionDenied,
                           what + "; add the user to the port's group (usually dialout) or run with access to " + path);
        case EBUSY: return refused(LinkStatus::Busy, what + "; another program holds the port: close it (a terminal, ModemManager)");
        default: return refused(LinkStatus::IoError, what);
    }
}

}  // namespace

bool is_supported_baud(std::uint32_t baud) { return find_speed(baud) != nullptr; }

LinkOpen open_serial(const SerialOptions& options) {
    const BaudSpeed* speed = find_speed(options.baud);
    if (speed == nullptr) {
        return refused(LinkStatus::BadArgument, "serial port " + options.path + ": baud " + std::to_string(options.baud) +
                                                    " is not a standard rate (50 .. 4000000, e.g. 115200, 921600)");
    }
    if (options.path.empty()) return refused(LinkStatus::BadArgument, "serial port: no device path given");
    const int fd = ::open(options.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return open_failure(errno, options.path);
    auto link = std::make_unique<detail::FdLink>(fd, "serial " + options.path + " at " + std::to_string(options.baud) + " baud",
                                                 "check the cable and the device's power, then open the source again");
    // flock as well as TIOCEXCL: TIOCEXCL does not stop root, the lock does.
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int error_number = errno;
        if (error_number == EWOULDBLOCK) {
            return refused(LinkStatus::Busy, "serial port " + options.path +
                                                 " is busy: another program (or another source in this one) has it open; close that first");
        }
        return open_failure(error_number, options.path);
    }
    termios tio{};
    if (::tcgetattr(fd, &tio) != 0) {
        const int error_number = errno;
        if (error_number == ENOTTY) {
            return refused(LinkStatus::BadArgument, options.path + " is not a serial port (no terminal settings); check the path");
        }
        return open_failure(error_number, options.path);
    }
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
    tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    tio.c_cc[VMIN] = 0;  // reads are non-blocking; poll() waits
    tio.c_cc[VTIME] = 0;
    if (::cfsetispeed(&tio, speed->speed) != 0 || ::cfsetospeed(&tio, speed->speed) != 0 || ::tcsetattr(fd, TCSANOW, &tio) != 0) {
        const int error_number = errno;
        return refused(LinkStatus::BadArgument, "serial port " + options.path + ": cannot set raw mode at " + std::to_string(options.baud) +
                                                    " baud: " + detail::error_text(error_number));
    }
    if (::ioctl(fd, TIOCEXCL) != 0) {
        const int error_number = errno;
        return open_failure(error_number, options.path);
    }
    ::tcflush(fd, TCIFLUSH);  // bytes from before the open belong to nobody
    return {std::move(link), LinkStatus::Ok, {}};
}

}  // namespace slv::transport
