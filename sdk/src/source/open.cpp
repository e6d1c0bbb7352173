#include "slv/source/open.hpp"

#include <utility>

#include "slv/transport/serial_link.hpp"
#include "slv/transport/tcp_link.hpp"
#include "slv/transport/usb_link.hpp"

namespace slv::source {

const char* describe(OpenProblem problem) {
    switch (problem) {
        case OpenProblem::BadUri: return "the source's address is malformed";
        case OpenProblem::LinkFailed: return "the device could not be connected";
        case OpenProblem::RecordingUnusable: return "the recording cannot be read";
    }
    return "unknown open problem";
}

namespace {

std::unique_ptr<Source> open_live(std::string uri, LiveSource::Connector connector, const LiveOptions& options) {
    transport::LinkOpen first = connector();
    if (!first.ok()) throw OpenError(OpenProblem::LinkFailed, first.message, first.status);
    std::string description = first.link->name();
    return std::make_unique<LiveSource>(std::move(uri), std::move(description), std::move(connector), options, std::move(first.link));
}

}  // namespace

std::unique_ptr<Source> open(std::string_view uri, const OpenOptions& options) {
    const UriParse parsed = parse_source_uri(uri);
    if (!parsed.uri) throw OpenError(OpenProblem::BadUri, parsed.error);
    const SourceUri& u = *parsed.uri;
    switch (u.scheme) {
        case UriScheme::Serial: {
            const transport::SerialOptions serial{u.path, u.baud};
            return open_live(
                std::string(uri), [serial] { return transport::open_serial(serial); }, options.live);
        }
        case UriScheme::Tcp: {
            const transport::TcpOptions tcp{u.host, u.port, options.live.connect_timeout};
            return open_live(
                std::string(uri), [tcp] { return transport::open_tcp(tcp); }, options.live);
        }
        case UriScheme::Usb: {
            // No serial: the first sensor, at every reconnection too (whichever one is plugged then).
            transport::UsbLinkOptions usb;
            usb.serial = u.usb_serial;
            return open_live(
                std::string(uri), [usb] { return transport::open_usb(usb); }, options.live);
        }
        case UriScheme::Recording: try { return std::make_unique<RecordingSource>(u.path, options.replay, std::string(uri));
            } catch (const std::invalid_argument& e) {
                throw OpenError(OpenProblem::BadUri, e.what());
            } catch (const std::runtime_error& e) {
                throw OpenError(OpenProblem::RecordingUnusable, e.what());
            }
    }
    throw OpenError(OpenProblem::BadUri, "source \"" + std::string(uri) + "\": unknown scheme");
}

}  // namespace slv::source
