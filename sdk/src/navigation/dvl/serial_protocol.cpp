#include "slv/navigation/dvl/serial_protocol.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "line_text.hpp"
#include "slv/navigation/dvl/crc8.hpp"

namespace slv::navigation::dvl {

namespace {

struct LineError {
    RejectKind kind;
    std::string reason;
};

[[noreturn]] void fail(RejectKind kind, std::string reason) { throw LineError{kind, std::move(reason)}; }

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = text.find(separator, start);
        parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return parts;
}

// The whole field must be the number: "1.5x", "", "nan", "inf" are refused.
double number(std::string_view text, const char* what) {
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (!text.empty() && *begin == '+') ++begin;  // from_chars does not take a leading '+'
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec == std::errc::result_out_of_range) fail(RejectKind::BadValue, std::string(what) + " is out of range");
    if (text.empty() || ec != std::errc() || ptr != end) {
        fail(RejectKind::WrongType, std::string(what) + " \"" + std::string(text) + "\" is not a number");
    }
    if (!std::isfinite(value)) fail(RejectKind::BadValue, std::string(what) + " is not finite");
    return value;
}

std::int64_t integer(std::string_view text, const char* what) {
    std::int64_t value = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
        fail(ec == std::errc::result_out_of_range ? RejectKind::BadValue : RejectKind::WrongType,
             std::string(what) + " \"" + std::string(text) + "\" is not an integer");
    }
    return value;
}

int small_integer(std::string_view text, const char* what) {
    const std::int64_t value = integer(text, what);
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
        fail(RejectKind::BadValue, std::string(what) + " is out of range");
    }
    return static_cast<int>(value);
}

bool yes_no(std::string_view text, const char* what) {
    if (text == "y") return true;
    if (text == "n") return false;
    fail(RejectKind::BadValue, std::string(what) + " must be y or n, is \"" + std::string(text) + "\"");
}

std::int64_t to_microseconds(double value, double us_per_unit, const char* what) {
    const double us = value * us_per_unit;
    if (!(std::fabs(us) <= static_cast<double>(detail::kMaxDeviceTimeUs))) {
        fail(RejectKind::BadValue, std::string(what) + " is out of range (at most 2^53 us)");
    }
    return std::llround(us);
}

// A device time in microseconds since 1970: 0..2^53.
std::int64_t device_time(std::string_view text, const char* what) {
    const std::int64_t us = integer(text, what);
    if (us < 0 || us > detail::kMaxDeviceTimeUs) {
        fail(RejectKind::BadValue, std::string(what) + " " + std::to_string(us) + " is out of range (microseconds since 1970, 0..2^53)");
    }
    return us;
}

void expect_fields(const std::vector<std::string_view>& fields, std::size_t count, std::string_view code) {
    if (fields.size() != count) {
        fail(RejectKind::BadValue, std::string(code) + " needs " + std::to_string(count) + " fields, has " +
                                       std::to_string(fields.size()));
    }
}

VelocityReport wrz(const std::vector<std::string_view>& f, std::int64_t receive_time_us) {
    expect_fields(f, 11, "wrz");
    VelocityReport report;
    report.receive_time_us = receive_time_us;
    report.format = ReportFormat::Serial;
    report.velocity = {number(f[0], "vx"), number(f[1], "vy"), number(f[2], "vz")};
    report.velocity_valid = yes_no(f[3], "valid");
    report.altitude = number(f[4], "altitude");
    report.fom = number(f[5], "fom");
    const std::vector<std::string_view> covariance = split(f[6], ';');
    if (covariance.size() != 9) {
        fail(RejectKind::BadValue, "covariance needs 9 values, has " + std::to_string(covariance.size()));
    }
    for (std::size_t i = 0; i < 9; ++i) {
        report.covariance(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) =
            number(covariance[i], "covariance value");
    }
    report.time_of_validity_us = device_time(f[7], "time_of_validity");
    report.time_of_transmission_us = device_time(f[8], "time_of_transmission");
    report.time_since_previous_ms = number(f[9], "time");
    report.time_since_previous_us = to_microseconds(report.time_since_previous_ms, 1e3, "time");
    report.status = small_integer(f[10], "status");
    return report;
}

TransducerReport wru(const std::vector<std::string_view>& f, std::int64_t receive_time_us) {
    expect_fields(f, 5, "wru");
    TransducerReport report;
    report.receive_time_us = receive_time_us;
    report.transducer.id = small_integer(f[0], "id");
    report.transducer.velocity = number(f[1], "velocity");
    report.transducer.distance = number(f[2], "distance");
    report.transducer.rssi = number(f[3], "rssi");
    report.transducer.nsd = number(f[4], "nsd");
    return report;
}

DeadReckoningReport wrp(const std::vector<std::string_view>& f, std::int64_t receive_time_us) {
    expect_fields(f, 9, "wrp");
    DeadReckoningReport report;
    report.receive_time_us = receive_time_us;
    report.format = ReportFormat::Serial;
    report.ts_s = number(f[0], "time");
    report.time_us = to_microseconds(report.ts_s, 1e6, "time");
    report.position = {number(f[1], "x"), number(f[2], "y"), number(f[3], "z")};
    report.std_m = number(f[4], "std");
    report.roll_deg = number(f[5], "roll");
    report.pitch_deg = number(f[6], "pitch");
    report.yaw_deg = number(f[7], "yaw");
    report.status = small_integer(f[8], "status");
    return report;
}

LegacyVelocityReport wrx(const std::vector<std::string_view>& f, std::int64_t receive_time_us) {
    expect_fields(f, 8, "wrx");
    LegacyVelocityReport report;
    report.receive_time_us = receive_time_us;
    report.time_since_previous_ms = number(f[0], "time");
    report.time_since_previous_us = to_microseconds(report.time_since_previous_ms, 1e3, "time");
    report.velocity = {number(f[1], "vx"), number(f[2], "vy"), number(f[3], "vz")};
    report.fom = number(f[4], "fom");
    report.altitude = number(f[5], "altitude");
    report.velocity_valid = yes_no(f[6], "valid");
    report.status = small_integer(f[7], "status");
    return report;
}

SerialReply reply(SerialReplyKind kind, const std::vector<std::string_view>& f, std::int64_t receive_time_us,
                  bool fields_allowed) {
    if (!fields_allowed && !f.empty()) fail(RejectKind::BadValue, "this reply carries no fields");
    SerialReply out;
    out.receive_time_us = receive_time_us;
    out.kind = kind;
    for (const std::string_view field : f) out.fields.emplace_back(field);
    return out;
}

}  // namespace

SerialLineResult parse_serial_line(std::string_view line, std::int64_t receive_time_us, std::size_t max_line_bytes) {
    const std::string_view text = detail::without_line_end(line);
    if (detail::is_blank(text)) return Rejection{receive_time_us, RejectKind::Empty, "empty line"};
    if (text.size() > max_line_bytes) {
        return Rejection{receive_time_us, RejectKind::TooLong,
                         "line of " + std::to_string(text.size()) + " bytes is over the limit"};
    }
    try {
        const std::size_t star = text.rfind('*');
        if (star == std::string_view::npos) {
            fail(RejectKind::MissingChecksum, "no \"*xx\" checksum at the end of the line (the DVL always sends one)");
        }
        const std::string_view body = text.substr(0, star);
        const auto given = parse_checksum_hex(text.substr(star + 1));
        if (!given) {
            fail(RejectKind::MissingChecksum,
                 "\"" + std::string(text.substr(star)) + "\" is not a checksum (a '*' and two hex digits end the line)");
        }
        const std::uint8_t computed = crc8(body);
        if (*given != computed) {
            static constexpr char kHex[] = "0123456789abcdef";
            fail(RejectKind::BadChecksum, "checksum " + std::string(text.substr(star + 1)) + " does not match the line (CRC-8 " +
                                              kHex[computed >> 4u] + kHex[computed & 0x0Fu] + ")");
        }
        if (body.find('*') != std::string_view::npos) fail(RejectKind::BadValue, "more than one '*' in the line");
        std::vector<std::string_view> fields = split(body, ',');
        const std::string_view code = fields.front();
        fields.erase(fields.begin());
        if (code == "wrz") return wrz(fields, receive_time_us);
        if (code == "wru") return wru(fields, receive_time_us);
        if (code == "wrp") return wrp(fields, receive_time_us);
        if (code == "wrx") return wrx(fields, receive_time_us);
        if (code == "wra") return reply(SerialReplyKind::Ack, fields, receive_time_us, false);
        if (code == "wrn") return reply(SerialReplyKind::Nack, fields, receive_time_us, false);
        if (code == "wr?") return reply(SerialReplyKind::Malformed, fields, receive_time_us, false);
        if (code == "wr!") return reply(SerialReplyKind::Error, fields, receive_time_us, false);
        if (code == "wrv") return reply(SerialReplyKind::Version, fields, receive_time_us, true);
        fail(RejectKind::UnknownType, "unknown serial message \"" + std::string(code) + "\"");
    } catch (const LineError& error) {
        return Rejection{receive_time_us, error.kind, error.reason};
    }
}

std::string encode_serial_command(std::string_view body) { return with_checksum(body) + "\r\n"; }

}  // namespace slv::navigation::dvl
