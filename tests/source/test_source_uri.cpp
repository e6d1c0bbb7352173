// open(uri)'s addresses (sdk/source/source_uri.hpp): every scheme parsed into its parts, every
// malformed part named in the error, and open()'s typed errors (bad address, no USB sensor,
// a recording that is not there, a refused connection).
#include <catch2/catch.hpp>

#include <string>

#include "slv/source/open.hpp"
#include "slv/source/source_uri.hpp"

using namespace slv;
using source::parse_source_uri;
using source::UriScheme;

namespace {

// The error of a malformed address, checked to be one.
std::string error_of(const std::string& uri) {
    const source::UriParse p = parse_source_uri(uri);
    CHECK_FALSE(p.uri.has_value());
    return p.error;
}

source::OpenProblem open_problem(const std::string& uri, std::string& message) {
    try {
        (void)source::open(uri);
    } catch (const source::OpenError& e) {
        message = e.what();
        return e.problem();
    }
    FAIL("open(" << uri << ") did not throw");
    return source::OpenProblem::BadUri;
}

}  // namespace

TEST_CASE("source uri: serial with and without a baud", "[source]") {
    source::UriParse p = parse_source_uri("serial:///dev/ttyUSB0?baud=921600");
    REQUIRE(p.uri);
    CHECK(p.uri->scheme == UriScheme::Serial);
    CHECK(p.uri->path == "/dev/ttyUSB0");
    CHECK(p.uri->baud == 921600);
    p = parse_source_uri("serial:///dev/pts/7");
    REQUIRE(p.uri);
    CHECK(p.uri->path == "/dev/pts/7");
    CHECK(p.uri->baud == 115200);
}

TEST_CASE("source uri: serial errors name the part", "[source]") {
    CHECK_THAT(error_of("serial://dev/ttyUSB0"), Catch::Contains("must be absolute"));
    CHECK_THAT(error_of("serial:///dev/ttyUSB0?baud=fast"), Catch::Contains("baud \"fast\" is not a number"));
    CHECK_THAT(error_of("serial:///dev/ttyUSB0?baud=12345"), Catch::Contains("baud 12345 is not a standard rate"));
    CHECK_THAT(error_of("serial:///dev/ttyUSB0?baud="), Catch::Contains("baud \"\""));
    CHECK_THAT(error_of("serial:///dev/ttyUSB0?parity=even"), Catch::Contains("unknown option \"parity\""));
}

TEST_CASE("source uri: tcp, IPv4, names and IPv6", "[source]") {
    source::UriParse p = parse_source_uri("tcp://127.0.0.1:5555");
    REQUIRE(p.uri);
    CHECK(p.uri->scheme == UriScheme::Tcp);
    CHECK(p.uri->host == "127.0.0.1");
    CHECK(p.uri->port == 5555);
    p = parse_source_uri("tcp://sensor.local:1/");
    REQUIRE(p.uri);
    CHECK(p.uri->host == "sensor.local");
    CHECK(p.uri->port == 1);
    p = parse_source_uri("tcp://[::1]:65535");
    REQUIRE(p.uri);
    CHECK(p.uri->host == "::1");
    CHECK(p.uri->port == 65535);
}

TEST_CASE("source uri: tcp errors name the part", "[source]") {
    CHECK_THAT(error_of("tcp://127.0.0.1"), Catch::Contains("no port"));
    CHECK_THAT(error_of("tcp://:5555"), Catch::Contains("no host"));
    CHECK_THAT(error_of("tcp://host:0"), Catch::Contains("the port \"0\""));
    CHECK_THAT(error_of("tcp://host:65536"), Catch::Contains("the port \"65536\""));
    CHECK_THAT(error_of("tcp://host:12ab"), Catch::Contains("the port \"12ab\""));
    CHECK_THAT(error_of("tcp://[::1:5555"), Catch::Contains("no closing ']'"));
    CHECK_THAT(error_of("tcp://[::1]5555"), Catch::Contains("no port after the address"));
    CHECK_THAT(error_of("tcp://a b:5555"), Catch::Contains("the host \"a b\""));
}

TEST_CASE("source uri: usb, recordings, unknown schemes", "[source]") {
    source::UriParse p = parse_source_uri("usb://");
    REQUIRE(p.uri);
    CHECK(p.uri->scheme == UriScheme::Usb);
    CHECK(p.uri->usb_serial.empty());
    p = parse_source_uri("usb://SLV-0042");
    REQUIRE(p.uri);
    CHECK(p.uri->usb_serial == "SLV-0042");
    CHECK_THAT(error_of("usb://SLV 42"), Catch::Contains("the serial number \"SLV 42\""));

    p = parse_source_uri("data/survey.slvrec");
    REQUIRE(p.uri);
    CHECK(p.uri->scheme == UriScheme::Recording);
    CHECK(p.uri->path == "data/survey.slvrec");
    p = parse_source_uri("file:///data/survey.slvrec");
    REQUIRE(p.uri);
    CHECK(p.uri->path == "/data/survey.slvrec");
    CHECK_THAT(error_of("file://survey.slvrec"), Catch::Contains("must be absolute"));
    CHECK_THAT(error_of("http://sensor/stream"), Catch::Contains("unknown scheme \"http\""));
    CHECK_THAT(error_of(""), Catch::Contains("empty"));
}

TEST_CASE("open: typed errors for a bad address, USB, a missing recording, a refused connection", "[source]") {
    std::string message;
    CHECK(open_problem("tcp://127.0.0.1", message) == source::OpenProblem::BadUri);
    CHECK_THAT(message, Catch::Contains("no port"));
    // No sensor on this machine's bus (tests/usb opens the emulated one).
    CHECK(open_problem("usb://SLV-0042", message) == source::OpenProblem::LinkFailed);
    CHECK_THAT(message, Catch::Contains("with serial SLV-0042") && Catch::Contains("check the cable"));
    CHECK(open_problem("/nonexistent/survey.slvrec", message) == source::OpenProblem::RecordingUnusable);
    CHECK_THAT(message, Catch::Contains("/nonexistent/survey.slvrec"));
    CHECK(open_problem("serial:///nonexistent/ttyS99", message) == source::OpenProblem::LinkFailed);
    CHECK_THAT(message, Catch::Contains("/nonexistent/ttyS99") && Catch::Contains("check the path"));
    // Port 1 on the loopback: nobody listens (tcpmux is not served here).
    try {
        (void)source::open("tcp://127.0.0.1:1");
        FAIL("connected to port 1");
    } catch (const source::OpenError& e) {
        CHECK(e.problem() == source::OpenProblem::LinkFailed);
        CHECK(e.link_status() == transport::LinkStatus::NotFound);
        CHECK_THAT(std::string(e.what()), Catch::Contains("127.0.0.1:1") && Catch::Contains("is running"));
    }
}

TEST_CASE("every status has a describe()", "[source]") {
    for (int s = 0; s <= static_cast<int>(transport::LinkStatus::IoError); ++s) {  // IoError is the last
        CHECK(std::string(transport::describe(static_cast<transport::LinkStatus>(s))) != "unknown link status");
    }
    for (int k = 0; k <= static_cast<int>(source::EventKind::EndOfStream); ++k) {
        CHECK(std::string(source::describe(static_cast<source::EventKind>(k))) != "unknown event");
    }
    CHECK(std::string(source::describe(source::OpenProblem::LinkFailed)) == "the device could not be connected");
    CHECK(std::string(source::describe(source::NextStatus::Busy)) != "unknown next status");
    CHECK(std::string(source::describe(source::Pacing::AsFastAsPossible)) == "as fast as possible");
    CHECK(std::string(source::describe(UriScheme::Tcp)) == "TCP connection");
}
