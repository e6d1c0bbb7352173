#include "slv/source/source_uri.hpp"

#include <charconv>

#include "slv/transport/serial_link.hpp"

namespace slv::source {

namespace {

UriParse bad(std::string text, std::string_view uri) { return {std::nullopt, "source \"" + std::string(uri) + "\": " + std::move(text)}; }

template <typename T>
bool parse_number(std::string_view s, T& out) {
    if (s.empty()) return false;
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), out);
    return error == std::errc{} && end == s.data() + s.size();
}

UriParse parse_serial(std::string_view rest, std::string_view uri) {
    SourceUri u;
    u.scheme = UriScheme::Serial;
    u.baud = transport::kDefaultBaud;
    const std::size_t q = rest.find('?');
    u.path = std::string(rest.substr(0, q));
    if (u.path.empty() || u.path.front() != '/') {
        return bad("the device path \"" + u.path + "\" must be absolute (serial:///dev/ttyUSB0?baud=921600: three slashes)", uri);
    }
    if (q == std::string_view::npos) return {u, {}};
    std::string_view query = rest.substr(q + 1);
    while (!query.empty()) {
        const std::size_t amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
        const std::size_t eq = pair.find('=');
        const std::string_view key = pair.substr(0, eq);
        const std::string_view value = eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1);
        if (key != "baud") return bad("unknown option \"" + std::string(key) + "\" (serial knows only baud=N)", uri);
        if (!parse_number(value, u.baud)) return bad("baud \"" + std::string(value) + "\" is not a number", uri);
        if (!transport::is_supported_baud(u.baud)) {
            return bad("baud " + std::to_string(u.baud) + " is not a standard rate (e.g. 115200, 460800, 921600)", uri);
        }
    }
    return {u, {}};
}

UriParse parse_tcp(std::string_view rest, std::string_view uri) {
    SourceUri u;
    u.scheme = UriScheme::Tcp;
    if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
    std::string_view port;
    if (!rest.empty() && rest.front() == '[') {
        const std::size_t close = rest.find(']');
        if (close == std::string_view::npos) return bad("the IPv6 address has no closing ']'", uri);
        u.host = std::string(rest.substr(1, close - 1));
        if (close + 1 >= rest.size() || rest[close + 1] != ':') return bad("no port after the address (tcp://[::1]:5555)", uri);
        port = rest.substr(close + 2);
    } else {
        const std::size_t colon = rest.rfind(':');
        if (colon == std::string_view::npos) return bad("no port (tcp://host:port, e.g. tcp://127.0.0.1:5555)", uri);
        u.host = std::string(rest.substr(0, colon));
        port = rest.substr(colon + 1);
    }
    if (u.host.empty()) return bad("no host before the port (tcp://host:port)", uri);
    if (u.host.find_first_of("/?#@ ") != std::string::npos) return bad("the host \"" + u.host + "\" holds characters no host has", uri);
    std::uint32_t p = 0;
    if (!parse_number(port, p) || p == 0 || p > 65535) {
        return bad("the port \"" + std::string(port) + "\" is not a number from 1 to 65535", uri);
    }
    u.port = static_cast<std::uint16_t>(p);
    return {u, {}};
}

UriParse parse_usb(std::string_view rest, std::string_view uri) {
    SourceUri u;
    u.scheme = UriScheme::Usb;
    if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
    for (const char c : rest) {
        const bool ok = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '-' || c == '_';
        if (!ok) return bad("the serial number \"" + std::string(rest) + "\" may hold only letters, digits, '-' and '_'", uri);
    }
    u.usb_serial = std::string(rest);
    return {u, {}};
}

}  // namespace

const char* describe(UriScheme scheme) {
    switch (scheme) {
        case UriScheme::Serial: return "serial port";
        case UriScheme::Tcp: return "TCP connection";
        case UriScheme::Usb: return "USB sensor";
        case UriScheme::Recording: return "recording";
    }
    return "unknown scheme";
}

UriParse parse_source_uri(std::string_view text) {
    if (text.empty()) return bad("empty: give serial:///dev/ttyX?baud=N, tcp://host:port, usb://[serial] or a recording's path", text);
    const std::size_t sep = text.find("://");
    if (sep == std::string_view::npos) {
        SourceUri u;
        u.path = std::string(text);
        return {u, {}};
    }
    const std::string_view scheme = text.substr(0, sep);
    const std::string_view rest = text.substr(sep + 3);
    if (scheme == "serial") return parse_serial(rest, text);
    if (scheme == "tcp") return parse_tcp(rest, text);
    if (scheme == "usb") return parse_usb(rest, text);
    if (scheme == "file") {
        if (rest.empty() || rest.front() != '/') return bad("a file:// path must be absolute (file:///data/survey.slvrec)", text);
        SourceUri u;
        u.path = std::string(rest);
        return {u, {}};
    }
    return bad("unknown scheme \"" + std::string(scheme) + "\" (serial, tcp, usb, file, or a plain path)", text);
}

}  // namespace slv::source
