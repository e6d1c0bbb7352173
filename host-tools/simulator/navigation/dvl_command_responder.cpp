#include "slv/sim/navigation/dvl_command_responder.hpp"

#include <cstdlib>

#include "slv/io/json_input.hpp"
#include "slv/navigation/dvl/crc8.hpp"

namespace slv::sim {

using slv::navigation::dvl::crc8; // the SDK's CRC-8 of the serial protocol
using slv::navigation::dvl::with_checksum;

namespace {

using Json = nlohmann::ordered_json;

Json response(std::string_view command, DvlJsonFormat format, const std::string& error, Json result = nullptr)
{
    Json json;
    json["response_to"] = std::string(command);
    json["success"] = error.empty();
    json["error_message"] = error;
    json["result"] = std::move(result);
    json["format"] = std::string(dvlFormatName(format));
    json["type"] = "response";
    return json;
}

Json configJson(const DvlConfig& config)
{
    Json json;
    json["speed_of_sound"] = config.speed_of_sound;
    json["acoustic_enabled"] = config.acoustic_enabled;
    json["dark_mode_enabled"] = config.dark_mode_enabled;
    json["mounting_rotation_offset"] = config.mounting_rotation_offset;
    json["range_mode"] = config.range_mode;
    json["periodic_cycling_enabled"] = config.periodic_cycling_enabled;
    return json;
}

// Validates every parameter first so that a rejected set_config changes nothing.
std::string applyConfig(const Json& parameters, DvlConfig& config)
{
    if (!parameters.is_object()) {
        return "parameters must be an object";
    }
    DvlConfig updated = config;
    for (auto it = parameters.begin(); it != parameters.end(); ++it) {
        const std::string& key = it.key();
        const Json& value = it.value();
        if (key == "speed_of_sound") {
            if (!value.is_number() || value.get<double>() < 1000.0 || value.get<double>() > 2000.0) {
                return "speed_of_sound must be a number in 1000-2000";
            }
            updated.speed_of_sound = value.get<double>();
        } else if (key == "mounting_rotation_offset") {
            if (!value.is_number() || value.get<double>() < 0.0 || value.get<double>() > 360.0) {
                return "mounting_rotation_offset must be a number in 0-360";
            }
            updated.mounting_rotation_offset = value.get<double>();
        } else if (key == "acoustic_enabled" || key == "dark_mode_enabled" || key == "periodic_cycling_enabled") {
            if (!value.is_boolean()) {
                return key + " must be true or false";
            }
            const bool flag = value.get<bool>();
            (key == "acoustic_enabled" ? updated.acoustic_enabled
                                       : key == "dark_mode_enabled" ? updated.dark_mode_enabled
                                                                    : updated.periodic_cycling_enabled) = flag;
        } else if (key == "range_mode") {
            if (!value.is_string()) {
                return "range_mode must be a string";
            }
            updated.range_mode = value.get<std::string>();
        } else {
            return "unknown parameter: " + key;
        }
    }
    config = updated;
    return {};
}

} // namespace

std::string DvlCommandResponder::respondToJson(std::string_view line)
{
    const DvlJsonFormat format = dvl_.params().format;
    Json request;
    try {
        request = io::parse_ordered_json(line, "DVL command");
    } catch (const io::JsonInputError&) {
        return dumpLikeDvl(response("", format, "malformed request"));
    }
    if (!request.is_object() || !request.contains("command") || !request["command"].is_string()) {
        return dumpLikeDvl(response("", format, "malformed request"));
    }
    const std::string command = request["command"].get<std::string>();
    if (command == "reset_dead_reckoning") {
        dvl_.resetDeadReckoning();
        return dumpLikeDvl(response(command, format, ""));
    }
    if (command == "calibrate_gyro") {
        const auto error = dvl_.calibrateGyro();
        return dumpLikeDvl(response(command, format, error.value_or("")));
    }
    if (command == "trigger_ping") {
        return dumpLikeDvl(response(command, format, dvl_.queueTriggeredPing() ? "" : "trigger queue is full"));
    }
    if (command == "get_config") {
        return dumpLikeDvl(response(command, format, "", configJson(dvl_.config())));
    }
    if (command == "set_config") {
        const std::string error =
            request.contains("parameters") ? applyConfig(request["parameters"], dvl_.config()) : "missing parameters";
        return dumpLikeDvl(response(command, format, error));
    }
    return dumpLikeDvl(response(command, format, "unknown command"));
}

std::string DvlCommandResponder::respondToSerial(std::string_view line)
{
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) {
        line.remove_suffix(1);
    }
    std::string_view body = line;
    const std::size_t star = line.find('*');
    if (star != std::string_view::npos) {
        body = line.substr(0, star);
        const std::string given(line.substr(star + 1));
        char* end = nullptr;
        const unsigned long value = std::strtoul(given.c_str(), &end, 16);
        if (given.size() != 2 || end != given.c_str() + 2 || value != crc8(body)) {
            return with_checksum("wr!");
        }
    }
    if (body == "wcr") {
        dvl_.resetDeadReckoning();
        return with_checksum("wra");
    }
    if (body == "wcg") {
        return with_checksum(dvl_.calibrateGyro() ? "wrn" : "wra");
    }
    if (body == "wcx") {
        return with_checksum(dvl_.queueTriggeredPing() ? "wra" : "wrn");
    }
    if (body == "wcv") {
        return with_checksum("wrv,2.5.0"); // serial protocol version of the json_v3.1 releases
    }
    if (body.size() >= 3 && body.substr(0, 2) == "wc") {
        return with_checksum("wrn");
    }
    return with_checksum("wr?");
}

} // namespace slv::sim
