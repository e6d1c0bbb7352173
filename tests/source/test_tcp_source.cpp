// The TCP transport and a live source over it, against a loopback server in the test that plays
// the device (the same byte stream as the serial test's): records out equal the packets in;
// the server closing is the device gone, reported as an event, and the source reconnects by
// itself; a silent server is dropped as silent; a server gone for good gives connect failures
// with a doubling backoff.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "device_stream.hpp"
#include "slv/device/command_writer.hpp"
#include "slv/source/open.hpp"
#include "slv/transport/tcp_link.hpp"

using namespace slv;
using namespace std::chrono_literals;

namespace {

class LoopbackServer {
public:
    LoopbackServer() {
        listen_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        REQUIRE(listen_ >= 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        REQUIRE(::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0);
        REQUIRE(::listen(listen_, 4) == 0);
        socklen_t length = sizeof(a);
        REQUIRE(::getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &length) == 0);
        port_ = ntohs(a.sin_port);
    }
    ~LoopbackServer() { close_listener(); }
    LoopbackServer(const LoopbackServer&) = delete;
    LoopbackServer& operator=(const LoopbackServer&) = delete;

    [[nodiscard]] std::uint16_t port() const { return port_; }
    [[nodiscard]] std::string uri() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
    void close_listener() {
        if (listen_ >= 0) ::close(listen_);
        listen_ = -1;
    }
    // A connection, or -1 after `timeout`.
    [[nodiscard]] int accept_one(std::chrono::milliseconds timeout) const {
        pollfd p{listen_, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return -1;
        return ::accept4(listen_, nullptr, nullptr, SOCK_CLOEXEC);
    }

private:
    int listen_ = -1;
    std::uint16_t port_ = 0;
};

// Reads exactly n bytes (or fewer if the peer stops for `timeout`).
std::vector<std::uint8_t> read_n(int fd, std::size_t n, std::chrono::milliseconds timeout) {
    std::vector<std::uint8_t> out;
    while (out.size() < n) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) break;
        std::uint8_t buffer[256];
        const ssize_t got = ::read(fd, buffer, std::min(sizeof(buffer), n - out.size()));
        if (got <= 0) break;
        out.insert(out.end(), buffer, buffer + got);
    }
    return out;
}

void send_all(int fd, const std::vector<std::uint8_t>& bytes) {
    std::size_t at = 0;
    while (at < bytes.size()) {
        const ssize_t n = ::send(fd, bytes.data() + at, std::min<std::size_t>(bytes.size() - at, 1000), MSG_NOSIGNAL);
        if (n <= 0) return;
        at += static_cast<std::size_t>(n);
    }
}

std::vector<std::uint8_t> device_info_request() {
    device::CommandWriter writer;
    protocol::Command c;
    c.type = protocol::CommandType::GetDeviceInfo;
    return writer.frame(c);
}

}  // namespace

TEST_CASE("tcp source: packets in = records out; the server going away is an event, then the source reconnects", "[source][tcp]") {
    LoopbackServer server;
    random::DeterministicRng rng(5);
    std::uint32_t sequence = 0;
    std::vector<std::uint8_t> part_a = test::device_info_reply("SLV-TCP-1", sequence++);
    const std::vector<std::uint8_t> frames_a = test::frames_stream(0, 10, sequence, rng);
    part_a.insert(part_a.end(), frames_a.begin(), frames_a.end());
    const std::vector<std::uint8_t> cut = test::feature_frame(99, sequence++);
    part_a.insert(part_a.end(), cut.begin(), cut.begin() + 30);  // the server dies mid-packet
    const std::vector<std::uint8_t> part_b = test::frames_stream(10, 10, sequence, rng);
    const std::vector<std::uint8_t> request = device_info_request();
    std::atomic<bool> done{false};
    std::vector<std::uint8_t> first_request;
    std::vector<std::uint8_t> second_request;
    std::thread device([&] {
        const int a = server.accept_one(5000ms);
        if (a < 0) return;
        // Read what the source sent before closing: unread input would turn the close into a reset.
        first_request = read_n(a, request.size(), 2000ms);
        send_all(a, part_a);
        ::close(a);
        const int b = server.accept_one(5000ms);
        if (b < 0) return;
        second_request = read_n(b, request.size(), 2000ms);
        send_all(b, part_b);
        while (!done.load()) std::this_thread::sleep_for(5ms);
        ::close(b);
    });

    source::OpenOptions options;
    options.live.backoff_initial = 20ms;
    std::unique_ptr<source::Source> src = source::open(server.uri(), options);
    CHECK(src->is_live());
    test::Collected c;
    const bool all = test::collect(*src, c, [](const test::Collected& x) { return x.features.size() == 20 && x.profiles.size() == 40; });
    done = true;
    device.join();
    REQUIRE(all);
    for (std::uint32_t k = 0; k < 20; ++k) {
        CHECK(c.features[k].packet == test::feature(k));
        CHECK(c.profiles[2 * k].packet == test::profile(k, 0));
        CHECK(c.profiles[2 * k + 1].packet == test::profile(k, 1));
    }
    // Connected, Disconnected (gone), Connected again; the second link asked for the device info too.
    REQUIRE(c.events.size() == 3);
    CHECK(c.events[0].kind == source::EventKind::Connected);
    CHECK(c.events[1].kind == source::EventKind::Disconnected);
    CHECK(c.events[1].cause == transport::LinkStatus::Gone);
    CHECK_THAT(c.events[1].message, Catch::Contains("127.0.0.1") && Catch::Contains("still running"));
    CHECK(c.events[2].kind == source::EventKind::Connected);
    CHECK(first_request == request);
    CHECK(second_request.size() == request.size());
    const auto info = src->info().device_info;
    CHECK_FALSE(info.has_value());  // asked again on the second link; this server did not answer it
    const source::LiveStatus status = dynamic_cast<source::LiveSource&>(*src).status();
    CHECK(status.connections == 2);
    CHECK(status.disconnects == 1);
    CHECK(status.decoder.rejected_for[static_cast<std::size_t>(protocol::RejectReason::Truncated)] == 1);
    CHECK(status.bytes_received == part_a.size() + part_b.size());
}

TEST_CASE("tcp source: a silent server is dropped as silent, then connected again", "[source][tcp]") {
    LoopbackServer server;
    std::atomic<bool> done{false};
    std::thread device([&] {
        std::vector<int> held;
        while (!done.load()) {
            const int fd = server.accept_one(50ms);
            if (fd >= 0) held.push_back(fd);  // accepted, never written to
        }
        for (const int fd : held) ::close(fd);
    });
    source::OpenOptions options;
    options.live.silence_timeout = 300ms;
    options.live.backoff_initial = 20ms;
    options.live.request_device_info = false;
    const auto opened_at = std::chrono::steady_clock::now();
    std::unique_ptr<source::Source> src = source::open(server.uri(), options);
    test::Collected c;
    const bool seen = test::collect(
        *src, c, [](const test::Collected& x) { return x.events.size() >= 3; }, 5000ms);
    const auto elapsed = std::chrono::steady_clock::now() - opened_at;
    done = true;
    device.join();
    REQUIRE(seen);
    CHECK(c.events[0].kind == source::EventKind::Connected);
    CHECK(c.events[1].kind == source::EventKind::Disconnected);
    CHECK(c.events[1].cause == transport::LinkStatus::Silent);
    CHECK_THAT(c.events[1].message, Catch::Contains("no byte for 300 ms"));
    CHECK(c.events[2].kind == source::EventKind::Connected);
    CHECK(elapsed >= 300ms);  // not before the silence timeout
}

TEST_CASE("tcp source: a server gone for good gives connect failures with a doubling backoff", "[source][tcp]") {
    auto server = std::make_unique<LoopbackServer>();
    std::thread device([&] {
        const int fd = server->accept_one(5000ms);
        if (fd >= 0) ::close(fd);
    });
    source::OpenOptions options;
    options.live.backoff_initial = 10ms;
    options.live.backoff_max = 40ms;
    options.live.request_device_info = false;
    std::unique_ptr<source::Source> src = source::open(server->uri(), options);
    device.join();
    server->close_listener();
    test::Collected c;
    REQUIRE(test::collect(*src, c, [](const test::Collected& x) { return test::count_events(x, source::EventKind::ConnectFailed) >= 4; }));
    CHECK(c.events[1].kind == source::EventKind::Disconnected);
    CHECK(c.events[1].cause == transport::LinkStatus::Gone);
    for (std::size_t k = 2; k < 6; ++k) {
        CHECK(c.events[k].kind == source::EventKind::ConnectFailed);
        CHECK(c.events[k].cause == transport::LinkStatus::NotFound);
        CHECK_THAT(c.events[k].message, Catch::Contains("Connection refused"));
    }
    CHECK_THAT(c.events[2].message, Catch::Contains("next attempt in 10 ms"));
    CHECK_THAT(c.events[3].message, Catch::Contains("next attempt in 20 ms"));
    CHECK_THAT(c.events[4].message, Catch::Contains("next attempt in 40 ms"));
    CHECK_THAT(c.events[5].message, Catch::Contains("next attempt in 40 ms"));  // capped at backoff_max
}

TEST_CASE("tcp link: bad arguments and writes", "[source][tcp]") {
    CHECK(transport::open_tcp({"", 5555}).status == transport::LinkStatus::BadArgument);
    CHECK(transport::open_tcp({"127.0.0.1", 0}).status == transport::LinkStatus::BadArgument);
    const transport::LinkOpen unknown = transport::open_tcp({"no-such-host.invalid", 5555});
    CHECK(unknown.status == transport::LinkStatus::NotFound);
    CHECK_THAT(unknown.message, Catch::Contains("cannot resolve no-such-host.invalid"));

    LoopbackServer server;
    transport::LinkOpen link = transport::open_tcp({"127.0.0.1", server.port()});
    REQUIRE(link.ok());
    const int peer = server.accept_one(2000ms);
    REQUIRE(peer >= 0);
    const std::vector<std::uint8_t> bytes{1, 2, 3, 4, 5};
    const transport::LinkResult w = link.link->write(bytes, 500ms);
    CHECK(w.ok());
    CHECK(w.bytes == 5);
    CHECK(read_n(peer, 5, 1000ms) == bytes);
    std::uint8_t buffer[8];
    CHECK(link.link->read(buffer, 20ms).status == transport::LinkStatus::Timeout);
    ::close(peer);
    const transport::LinkResult eof = link.link->read(buffer, 1000ms);
    CHECK(eof.status == transport::LinkStatus::Gone);
    CHECK_THAT(eof.message, Catch::Contains("end of stream"));
}
