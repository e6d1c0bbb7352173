#pragma once
// Answers the DVL A50's commands as the device does.
// JSON (TCP): {"command":"reset_dead_reckoning" | "calibrate_gyro" | "trigger_ping" | "get_config" |
// "set_config","parameters":{...}} -> {"response_to": ..., "success": ..., "error_message": "",
// "result": null | {...}, "format": "json_v3.1", "type": "response"}.
// Serial: wcr (reset dead reckoning), wcg (calibrate gyro), wcx (trigger ping), wcv (protocol
// version) -> wra / wrn / wrv,...; a wrong optional checksum -> wr!; anything else -> wr?.
// Not modelled: wcs, wcc, wcw, wcp (answered wrn).
#include <string>
#include <string_view>

#include "slv/sim/navigation/dvl_a50.hpp"

namespace slv::sim {

class DvlCommandResponder {
public:
    explicit DvlCommandResponder(DvlA50& dvl) : dvl_(dvl) {}

    std::string respondToJson(std::string_view line);
    std::string respondToSerial(std::string_view line);

private:
    DvlA50& dvl_;
};

} // namespace slv::sim
