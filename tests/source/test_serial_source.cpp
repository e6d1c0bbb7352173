// The serial transport and a live source over it, through a pseudo-terminal pair (posix_openpt):
// the test holds the master side and plays the device with the shared protocol encoders.
// Packets in = records out with garbage between them; the baud from the URI reaches termios; a
// second open of the port is refused as busy; the peer closing is reported as the device gone.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "device_stream.hpp"
#include "slv/device/command_writer.hpp"
#include "slv/source/open.hpp"
#include "slv/transport/serial_link.hpp"

using namespace slv;
using namespace std::chrono_literals;

namespace {

class Pty {
public:
    Pty() {
        master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
        REQUIRE(master_ >= 0);
        REQUIRE(::grantpt(master_) == 0);
        REQUIRE(::unlockpt(master_) == 0);
        slave_ = ::ptsname(master_);
    }
    ~Pty() { close_master(); }
    Pty(const Pty&) = delete;
    Pty& operator=(const Pty&) = delete;

    [[nodiscard]] int master() const { return master_; }
    [[nodiscard]] const std::string& slave() const { return slave_; }
    void close_master() {
        if (master_ >= 0) ::close(master_);
        master_ = -1;
    }
    // Writes in chunks of 1..700 bytes, as a UART's bursts arrive.
    void write_chunked(const std::vector<std::uint8_t>& bytes, random::DeterministicRng& rng) const {
        std::size_t at = 0;
        while (at < bytes.size()) {
            const auto n = std::min(bytes.size() - at, static_cast<std::size_t>(rng.uniform(1.0, 700.0)));
            const ssize_t w = ::write(master_, bytes.data() + at, n);
            REQUIRE(w > 0);
            at += static_cast<std::size_t>(w);
        }
    }
    // What the source wrote to the device, waiting up to `timeout` for the first byte.
    [[nodiscard]] std::vector<std::uint8_t> read_available(std::chrono::milliseconds timeout) const {
        std::vector<std::uint8_t> out;
        pollfd p{master_, POLLIN, 0};
        int wait = static_cast<int>(timeout.count());
        while (::poll(&p, 1, wait) > 0 && (p.revents & POLLIN) != 0) {
            std::uint8_t buffer[256];
            const ssize_t n = ::read(master_, buffer, sizeof(buffer));
            if (n <= 0) break;
            out.insert(out.end(), buffer, buffer + n);
            wait = 20;
        }
        return out;
    }

private:
    int master_ = -1;
    std::string slave_;
};

std::vector<std::uint8_t> device_info_request() {
    device::CommandWriter writer;
    protocol::Command c;
    c.type = protocol::CommandType::GetDeviceInfo;
    return writer.frame(c);
}

}  // namespace

TEST_CASE("serial source over a pty: packets in = records out, garbage counted, the device info asked for", "[source][serial]") {
    Pty pty;
    std::vector<std::uint8_t> tapped;  // the raw stream as read (LiveOptions::on_bytes)
    source::OpenOptions options;
    options.live.on_bytes = [&](std::span<const std::uint8_t> bytes, std::int64_t) {
        tapped.insert(tapped.end(), bytes.begin(), bytes.end());
    };
    std::unique_ptr<source::Source> src = source::open("serial://" + pty.slave() + "?baud=921600", options);
    REQUIRE(src->is_live());
    CHECK_THAT(src->info().description, Catch::Contains(pty.slave()) && Catch::Contains("921600 baud"));
    // The URI's baud reached the port (a pty's two sides share their termios).
    termios tio{};
    REQUIRE(::tcgetattr(pty.master(), &tio) == 0);
    CHECK(::cfgetospeed(&tio) == B921600);
    CHECK((tio.c_lflag & (ICANON | ECHO)) == 0);  // raw: no line editing, no echo

    random::DeterministicRng rng(11);
    std::uint32_t sequence = 0;
    std::uint64_t garbage = 0;
    std::vector<std::uint8_t> stream = test::device_info_reply("SLV-TEST-7", sequence++);
    const std::vector<std::uint8_t> frames = test::frames_stream(0, 30, sequence, rng, &garbage);
    stream.insert(stream.end(), frames.begin(), frames.end());
    std::thread device([&] { pty.write_chunked(stream, rng); });

    test::Collected c;
    const bool all = test::collect(*src, c, [](const test::Collected& x) { return x.features.size() == 30 && x.profiles.size() == 60; });
    device.join();
    REQUIRE(all);
    for (std::uint32_t k = 0; k < 30; ++k) {
        CHECK(c.features[k].packet == test::feature(k));
        CHECK(c.features[k].header.sequence == 1 + 3 * k);
        CHECK(c.profiles[2 * k].packet == test::profile(k, 0));
        CHECK(c.profiles[2 * k + 1].packet == test::profile(k, 1));
    }
    REQUIRE(c.events.size() == 1);
    CHECK(c.events[0].kind == source::EventKind::Connected);
    REQUIRE(c.replies.size() == 1);
    const auto info = src->info().device_info;
    REQUIRE(info.has_value());
    CHECK(std::string(info->serial, info->serial_length) == "SLV-TEST-7");
    CHECK(info->firmware_minor == 2);
    // The source asked for it: GetDeviceInfo, framed with the host's first sequence number.
    CHECK(pty.read_available(1000ms) == device_info_request());

    const auto& status = dynamic_cast<source::LiveSource&>(*src).status();
    CHECK(status.bytes_received == stream.size());
    CHECK(tapped == stream);
    CHECK(status.decoder.bytes_skipped == garbage);
    CHECK(status.decoder.features == 30);
    CHECK(status.connections == 1);
}

TEST_CASE("serial link: the baud, a port that is not a terminal, a busy port", "[source][serial]") {
    Pty pty;
    transport::LinkOpen bad_baud = transport::open_serial({pty.slave(), 12345});
    CHECK_FALSE(bad_baud.ok());
    CHECK(bad_baud.status == transport::LinkStatus::BadArgument);
    CHECK_THAT(bad_baud.message, Catch::Contains("baud 12345"));
    CHECK(transport::is_supported_baud(460800));
    CHECK_FALSE(transport::is_supported_baud(0));

    transport::LinkOpen not_tty = transport::open_serial({"/dev/null", 115200});
    CHECK(not_tty.status == transport::LinkStatus::BadArgument);
    CHECK_THAT(not_tty.message, Catch::Contains("/dev/null is not a serial port"));

    transport::LinkOpen first = transport::open_serial({pty.slave(), 115200});
    REQUIRE(first.ok());
    transport::LinkOpen second = transport::open_serial({pty.slave(), 115200});
    CHECK_FALSE(second.ok());
    CHECK(second.status == transport::LinkStatus::Busy);
    CHECK_THAT(second.message, Catch::Contains("busy"));
    try {
        (void)source::open("serial://" + pty.slave());
        FAIL("a busy port opened");
    } catch (const source::OpenError& e) {
        CHECK(e.problem() == source::OpenProblem::LinkFailed);
        CHECK(e.link_status() == transport::LinkStatus::Busy);
    }
    // Released: the port opens again.
    first.link->close();
    CHECK(first.link->read(std::span<std::uint8_t>(), 0ms).status == transport::LinkStatus::Closed);
    first.link.reset();
    CHECK(transport::open_serial({pty.slave(), 115200}).ok());
}

TEST_CASE("serial source: the peer closing is the device gone, a cut packet truncated, then reconnect attempts", "[source][serial]") {
    Pty pty;
    source::OpenOptions options;
    options.live.request_device_info = false;
    options.live.backoff_initial = 20ms;
    std::unique_ptr<source::Source> src = source::open("serial://" + pty.slave(), options);
    auto& live = dynamic_cast<source::LiveSource&>(*src);
    random::DeterministicRng rng(3);
    std::uint32_t sequence = 0;
    std::vector<std::uint8_t> stream = test::frames_stream(0, 5, sequence, rng);
    const std::vector<std::uint8_t> cut = test::feature_frame(5, sequence++);
    stream.insert(stream.end(), cut.begin(), cut.begin() + 40);   // the device dies mid-packet
    std::thread device([&] { pty.write_chunked(stream, rng); });  // the pty holds less than the stream

    test::Collected c;
    const bool all = test::collect(*src, c, [&](const test::Collected&) { return live.status().bytes_received == stream.size(); });
    device.join();
    REQUIRE(all);
    pty.close_master();
    REQUIRE(test::collect(*src, c, [](const test::Collected& x) { return test::count_events(x, source::EventKind::ConnectFailed) >= 2; }));
    REQUIRE(c.events.size() >= 4);
    CHECK(c.events[0].kind == source::EventKind::Connected);
    CHECK(c.events[1].kind == source::EventKind::Disconnected);
    CHECK(c.events[1].cause == transport::LinkStatus::Gone);
    CHECK_THAT(c.events[1].message, Catch::Contains(pty.slave()) && Catch::Contains("check the cable"));
    CHECK(c.events[2].kind == source::EventKind::ConnectFailed);
    CHECK_THAT(c.events[2].message, Catch::Contains(pty.slave()) && Catch::Contains("next attempt in 20 ms"));
    CHECK_THAT(c.events[3].message, Catch::Contains("next attempt in 40 ms"));  // the backoff doubles
    CHECK(c.features.size() == 5);
    const source::LiveStatus status = live.status();
    CHECK_FALSE(status.connected);
    CHECK(status.disconnects == 1);
    CHECK(status.decoder.rejected_for[static_cast<std::size_t>(protocol::RejectReason::Truncated)] == 1);
}
