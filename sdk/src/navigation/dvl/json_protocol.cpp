#include "slv/navigation/dvl/json_protocol.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "line_text.hpp"
#include "slv/io/json_input.hpp"

namespace slv::navigation::dvl {

namespace {

using Json = nlohmann::json;

// Thrown inside this file only: the first problem of a line ends its parse.
struct LineError {
    RejectKind kind;
    std::string reason;
};

[[noreturn]] void fail(RejectKind kind, std::string reason) { throw LineError{kind, std::move(reason)}; }

const Json& field(const Json& object, const char* key) {
    const auto it = object.find(key);
    if (it == object.end()) fail(RejectKind::MissingField, std::string("missing field \"") + key + "\"");
    return *it;
}

double finite_number(const Json& value, const std::string& what) {
    if (!value.is_number()) fail(RejectKind::WrongType, what + " must be a number, is " + value.type_name());
    const double number = value.get<double>();
    if (!std::isfinite(number)) fail(RejectKind::BadValue, what + " is not finite");
    return number;
}

double number_field(const Json& object, const char* key) {
    return finite_number(field(object, key), std::string("\"") + key + "\"");
}

std::int64_t integer_value(const Json& value, const std::string& what) {
    if (!value.is_number_integer()) {
        fail(RejectKind::WrongType, what + " must be an integer, is " + (value.is_number() ? "a fraction" : value.type_name()));
    }
    if (value.is_number_unsigned() &&
        value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        fail(RejectKind::BadValue, what + " is out of range");
    }
    return value.get<std::int64_t>();
}

std::int64_t integer_field(const Json& object, const char* key) {
    return integer_value(field(object, key), std::string("\"") + key + "\"");
}

int int_value(const Json& value, const std::string& what) {
    const std::int64_t number = integer_value(value, what);
    if (number < std::numeric_limits<int>::min() || number > std::numeric_limits<int>::max()) {
        fail(RejectKind::BadValue, what + " is out of range");
    }
    return static_cast<int>(number);
}

int int_field(const Json& object, const char* key) {
    return int_value(field(object, key), std::string("\"") + key + "\"");
}

bool bool_value(const Json& value, const std::string& what) {
    if (!value.is_boolean()) fail(RejectKind::WrongType, what + " must be true or false, is " + value.type_name());
    return value.get<bool>();
}

bool bool_field(const Json& object, const char* key) {
    return bool_value(field(object, key), std::string("\"") + key + "\"");
}

std::string string_field(const Json& object, const char* key) {
    const Json& value = field(object, key);
    if (!value.is_string()) {
        fail(RejectKind::WrongType, std::string("\"") + key + "\" must be a string, is " + value.type_name());
    }
    return value.get<std::string>();
}

// Seconds or milliseconds as sent -> microseconds, refusing what is beyond +-2^53 us.
std::int64_t to_microseconds(double value, double us_per_unit, const char* what) {
    const double us = value * us_per_unit;
    if (!(std::fabs(us) <= static_cast<double>(detail::kMaxDeviceTimeUs))) {
        fail(RejectKind::BadValue, std::string("\"") + what + "\" is out of range (at most 2^53 us)");
    }
    return std::llround(us);
}

// A device time in microseconds since 1970: 0..2^53.
std::int64_t device_time_field(const Json& object, const char* key) {
    const std::int64_t us = integer_field(object, key);
    if (us < 0 || us > detail::kMaxDeviceTimeUs) {
        fail(RejectKind::BadValue,
             std::string("\"") + key + "\" is " + std::to_string(us) + ": out of range (microseconds since 1970, 0..2^53)");
    }
    return us;
}

ReportFormat report_format(const Json& object) {
    const std::string name = string_field(object, "format");
    if (name == "json_v3") return ReportFormat::JsonV3;
    if (name == "json_v3.1") return ReportFormat::JsonV3_1;
    if (name == "json_v3.2") return ReportFormat::JsonV3_2;
    // A later minor version only adds (the vendor's semantic versioning): read it as json_v3.2.
    static constexpr std::string_view kPrefix = "json_v3.";
    if (name.size() > kPrefix.size() && name.compare(0, kPrefix.size(), kPrefix) == 0) {
        const std::string minor = name.substr(kPrefix.size());
        if (minor.find_first_not_of("0123456789") == std::string::npos && minor.size() <= 4 && std::stoi(minor) > 2) {
            return ReportFormat::JsonLater;
        }
    }
    fail(RejectKind::UnsupportedFormat,
         "format \"" + name + "\" is not read by this SDK (it reads json_v3, json_v3.1, json_v3.2 and later json_v3.x); "
         "set the DVL's JSON protocol to one of these or update the SDK");
}

Transducer transducer(const Json& entry, std::size_t index) {
    const std::string where = "transducers[" + std::to_string(index) + "]";
    if (!entry.is_object()) fail(RejectKind::WrongType, where + " must be an object, is " + entry.type_name());
    auto member = [&](const char* key) -> const Json& {
        const auto it = entry.find(key);
        if (it == entry.end()) fail(RejectKind::MissingField, "missing field \"" + where + "." + key + "\"");
        return *it;
    };
    Transducer beam;
    beam.id = int_value(member("id"), where + ".id");
    beam.velocity = finite_number(member("velocity"), where + ".velocity");
    beam.distance = finite_number(member("distance"), where + ".distance");
    beam.rssi = finite_number(member("rssi"), where + ".rssi");
    beam.nsd = finite_number(member("nsd"), where + ".nsd");
    beam.beam_valid = bool_value(member("beam_valid"), where + ".beam_valid");
    return beam;
}

VelocityReport velocity_report(const Json& object, std::int64_t receive_time_us) {
    VelocityReport report;
    report.receive_time_us = receive_time_us;
    report.format = report_format(object);
    report.time_since_previous_ms = number_field(object, "time");
    report.time_since_previous_us = to_microseconds(report.time_since_previous_ms, 1e3, "time");
    report.velocity = {number_field(object, "vx"), number_field(object, "vy"), number_field(object, "vz")};
    report.fom = number_field(object, "fom");
    const Json& covariance = field(object, "covariance");
    if (!covariance.is_array() || covariance.size() != 3) {
        fail(covariance.is_array() ? RejectKind::BadValue : RejectKind::WrongType, "\"covariance\" must be a 3 x 3 array");
    }
    for (std::size_t row = 0; row < 3; ++row) {
        const Json& values = covariance[row];
        if (!values.is_array() || values.size() != 3) {
            fail(values.is_array() ? RejectKind::BadValue : RejectKind::WrongType, "\"covariance\" must be a 3 x 3 array");
        }
        for (std::size_t col = 0; col < 3; ++col) {
            report.covariance(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) = finite_number(
                values[col], "covariance[" + std::to_string(row) + "][" + std::to_string(col) + "]");
        }
    }
    report.altitude = number_field(object, "altitude");
    const Json& transducers = field(object, "transducers");
    if (!transducers.is_array()) fail(RejectKind::WrongType, std::string("\"transducers\" must be an array, is ") + transducers.type_name());
    if (transducers.size() != 4) {
        fail(RejectKind::BadValue, "\"transducers\" must hold 4 entries, holds " + std::to_string(transducers.size()));
    }
    for (std::size_t i = 0; i < transducers.size(); ++i) report.transducers.push_back(transducer(transducers[i], i));
    report.velocity_valid = bool_field(object, "velocity_valid");
    report.status = int_field(object, "status");
    if (report.format == ReportFormat::JsonV3_2 || report.format == ReportFormat::JsonLater) {
        report.tracking_mode = string_field(object, "tracking_mode");
    } else if (object.contains("tracking_mode")) {
        report.tracking_mode = string_field(object, "tracking_mode");
    }
    report.time_of_validity_us = device_time_field(object, "time_of_validity");
    report.time_of_transmission_us = device_time_field(object, "time_of_transmission");
    return report;
}

DeadReckoningReport dead_reckoning_report(const Json& object, std::int64_t receive_time_us) {
    DeadReckoningReport report;
    report.receive_time_us = receive_time_us;
    report.format = report_format(object);
    report.ts_s = number_field(object, "ts");
    report.time_us = to_microseconds(report.ts_s, 1e6, "ts");
    report.position = {number_field(object, "x"), number_field(object, "y"), number_field(object, "z")};
    report.std_m = number_field(object, "std");
    report.roll_deg = number_field(object, "roll");
    report.pitch_deg = number_field(object, "pitch");
    report.yaw_deg = number_field(object, "yaw");
    report.status = int_field(object, "status");
    return report;
}

CommandResponse command_response(const Json& object, std::int64_t receive_time_us) {
    CommandResponse response;
    response.receive_time_us = receive_time_us;
    response.response_to = string_field(object, "response_to");
    response.success = bool_field(object, "success");
    response.error_message = string_field(object, "error_message");
    response.result = field(object, "result");
    if (object.contains("format")) response.format = string_field(object, "format");
    return response;
}

Rejection rejection(std::int64_t receive_time_us, RejectKind kind, std::string reason) {
    return Rejection{receive_time_us, kind, std::move(reason)};
}

}  // namespace

JsonLineResult parse_json_line(std::string_view line, std::int64_t receive_time_us, std::size_t max_line_bytes) {
    const std::string_view text = detail::without_line_end(line);
    if (detail::is_blank(text)) return rejection(receive_time_us, RejectKind::Empty, "empty line");
    if (text.size() > max_line_bytes) {
        return rejection(receive_time_us, RejectKind::TooLong,
                         "line of " + std::to_string(text.size()) + " bytes is over the limit of " +
                             std::to_string(max_line_bytes));
    }
    Json object;
    try {
        object = io::parse_json(text, "line");
    } catch (const io::JsonInputError& error) {
        return rejection(receive_time_us, RejectKind::NotJson, std::string("not JSON: ") + error.what());
    }
    if (!object.is_object()) {
        return rejection(receive_time_us, RejectKind::NotAnObject,
                         std::string("a JSON ") + object.type_name() + ", not an object");
    }
    try {
        const Json& type = field(object, "type");
        if (!type.is_string()) fail(RejectKind::WrongType, std::string("\"type\" must be a string, is ") + type.type_name());
        const std::string& name = type.get_ref<const std::string&>();
        if (name == "velocity") return velocity_report(object, receive_time_us);
        if (name == "position_local") return dead_reckoning_report(object, receive_time_us);
        if (name == "response") return command_response(object, receive_time_us);
        if (name == "velocity_water") {
            fail(RejectKind::UnknownType,
                 "water-tracking reports (\"velocity_water\") are not read by this SDK; use bottom tracking");
        }
        fail(RejectKind::UnknownType, "unknown report type \"" + name + "\"");
    } catch (const LineError& error) {
        return rejection(receive_time_us, error.kind, error.reason);
    } catch (const Json::exception& error) {  // not expected: every access is checked first
        return rejection(receive_time_us, RejectKind::BadValue, error.what());
    }
}

// --- Commands ---------------------------------------------------------------------------------

Command reset_dead_reckoning_command() { return {"reset_dead_reckoning", std::nullopt}; }
Command calibrate_gyro_command() { return {"calibrate_gyro", std::nullopt}; }
Command trigger_ping_command() { return {"trigger_ping", std::nullopt}; }
Command get_config_command() { return {"get_config", std::nullopt}; }

Command set_config_command(const DvlConfigUpdate& update) {
    nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
    if (update.speed_of_sound) parameters["speed_of_sound"] = *update.speed_of_sound;
    if (update.acoustic_enabled) parameters["acoustic_enabled"] = *update.acoustic_enabled;
    if (update.dark_mode_enabled) parameters["dark_mode_enabled"] = *update.dark_mode_enabled;
    if (update.mounting_rotation_offset) parameters["mounting_rotation_offset"] = *update.mounting_rotation_offset;
    if (update.range_mode) parameters["range_mode"] = *update.range_mode;
    if (update.periodic_cycling_enabled) parameters["periodic_cycling_enabled"] = *update.periodic_cycling_enabled;
    return {"set_config", std::move(parameters)};
}

std::string encode_command(const Command& command) {
    nlohmann::ordered_json json;
    json["command"] = command.name;
    if (command.parameters) json["parameters"] = *command.parameters;
    return json.dump() + "\n";
}

std::variant<DvlConfig, Rejection> parse_config(const nlohmann::json& result) {
    if (!result.is_object()) {
        return Rejection{0, RejectKind::NotAnObject, std::string("configuration must be an object, is ") + result.type_name()};
    }
    try {
        DvlConfig config;
        config.speed_of_sound = number_field(result, "speed_of_sound");
        config.acoustic_enabled = bool_field(result, "acoustic_enabled");
        config.dark_mode_enabled = bool_field(result, "dark_mode_enabled");
        config.mounting_rotation_offset = number_field(result, "mounting_rotation_offset");
        config.range_mode = string_field(result, "range_mode");
        if (result.contains("periodic_cycling_enabled")) {
            config.periodic_cycling_enabled = bool_field(result, "periodic_cycling_enabled");
        }
        return config;
    } catch (const LineError& error) {
        return Rejection{0, error.kind, error.reason};
    }
}

}  // namespace slv::navigation::dvl
