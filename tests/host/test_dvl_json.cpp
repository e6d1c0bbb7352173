// The DVL A50's TCP JSON protocol (sdk navigation/dvl/json_protocol, line_assembler): the vendor's
// example lines decode to their documented values, the simulator's lines (every format) round
// trip, commands encode like the vendor's examples, and damaged lines are rejected whole.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/navigation/dvl/json_protocol.hpp"
#include "slv/navigation/dvl/line_assembler.hpp"
#include "slv/navigation/pose/navigation_input.hpp"
#include "slv/recording/records.hpp"
#include "slv/sim/navigation/dvl_a50.hpp"
#include "slv/sim/navigation/dvl_protocol.hpp"
#include "slv/sim/vehicle/vehicle_simulator.hpp"

using namespace slv::navigation::dvl;
using Json = nlohmann::json;

namespace {

constexpr std::int64_t kT0 = slv::recording::kSimulatorEpochUs;

std::vector<std::string> vector_lines() {
    std::ifstream in(std::string(SLV_REFERENCE_DIR) + "/vectors/dvl-a50.txt");
    REQUIRE(in.good());
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line[0] != '#') lines.push_back(line);
    }
    return lines;
}

std::string vector_line_starting_with(const std::string& prefix) {
    for (const std::string& line : vector_lines()) {
        if (line.rfind(prefix, 0) == 0) return line;
    }
    FAIL("the vector file has no line starting with " << prefix);
    return {};
}

template <typename T>
T expect(const JsonLineResult& result) {
    if (const auto* rejection = std::get_if<Rejection>(&result)) FAIL("rejected: " << rejection->reason);
    REQUIRE(std::holds_alternative<T>(result));
    return std::get<T>(result);
}

Rejection expect_rejection(const JsonLineResult& result, RejectKind kind) {
    REQUIRE(std::holds_alternative<Rejection>(result));
    const Rejection& rejection = std::get<Rejection>(result);
    INFO(rejection.reason);
    CHECK(rejection.kind == kind);
    CHECK(!rejection.reason.empty());
    return rejection;
}

// float32 values widened to double, as the device (and the simulator) print them.
double f32(double value) { return static_cast<double>(static_cast<float>(value)); }

slv::sim::DvlVelocityReport sample_velocity_report() {
    slv::sim::DvlVelocityReport report;
    report.time_ms = 83.25;
    report.velocity = {0.3125, -0.0421, 0.0087};
    report.fom = 0.0042;
    report.covariance << 1.1e-5, 2e-7, -3e-7, 2e-7, 1.3e-5, 4e-7, -3e-7, 4e-7, 2.9e-6;
    report.altitude = 2.345;
    for (int i = 0; i < 4; ++i) {
        auto& beam = report.transducers[static_cast<std::size_t>(i)];
        beam.id = i;
        beam.velocity = 0.1 * (i + 1);
        beam.distance = 2.5 + 0.01 * i;
        beam.rssi = -40.5 - i;
        beam.nsd = -95.25 + i;
        beam.beam_valid = i != 2;
    }
    report.velocity_valid = true;
    report.status = 0;
    report.tracking_mode = "bottom";
    report.time_of_validity_us = kT0 + 123'456;
    report.time_of_transmission_us = kT0 + 168'001;
    return report;
}

slv::sim::DvlDeadReckoningReport sample_dead_reckoning_report() {
    slv::sim::DvlDeadReckoningReport report;
    report.ts_s = 1767225600.4;
    report.position = {12.125, -3.5, 0.75};
    report.std_m = 0.0123;
    report.roll_deg = 1.5;
    report.pitch_deg = -2.25;
    report.yaw_deg = 179.5;
    report.status = 1;
    return report;
}

void check_velocity_matches(const VelocityReport& got, const slv::sim::DvlVelocityReport& sent) {
    CHECK(got.time_since_previous_ms == f32(sent.time_ms));
    CHECK(got.time_since_previous_us == std::llround(f32(sent.time_ms) * 1000.0));
    for (int i = 0; i < 3; ++i) CHECK(got.velocity[i] == f32(sent.velocity[i]));
    CHECK(got.fom == f32(sent.fom));
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) CHECK(got.covariance(r, c) == f32(sent.covariance(r, c)));
    }
    CHECK(got.altitude == f32(sent.altitude));
    REQUIRE(got.transducers.size() == 4);
    for (std::size_t i = 0; i < 4; ++i) {
        CHECK(got.transducers[i].id == sent.transducers[i].id);
        CHECK(got.transducers[i].velocity == f32(sent.transducers[i].velocity));
        CHECK(got.transducers[i].distance == f32(sent.transducers[i].distance));
        CHECK(got.transducers[i].rssi == f32(sent.transducers[i].rssi));
        CHECK(got.transducers[i].nsd == f32(sent.transducers[i].nsd));
        CHECK(got.transducers[i].beam_valid == sent.transducers[i].beam_valid);
    }
    CHECK(got.velocity_valid == sent.velocity_valid);
    CHECK(got.status == sent.status);
    CHECK(got.time_of_validity_us == sent.time_of_validity_us);
    CHECK(got.time_of_transmission_us == sent.time_of_transmission_us);
}

std::string velocity_line(slv::sim::DvlJsonFormat format = slv::sim::DvlJsonFormat::V3_1) {
    return slv::sim::velocityReportJsonLine(sample_velocity_report(), format);
}

}  // namespace

TEST_CASE("DVL JSON: the vendor's dead-reckoning example decodes to its documented values", "[dvl]") {
    const std::string line = vector_line_starting_with("{\"ts\"");
    const auto report = expect<DeadReckoningReport>(parse_json_line(line, kT0 + 5));
    CHECK(report.receive_time_us == kT0 + 5);
    CHECK(report.format == ReportFormat::JsonV3_1);
    CHECK(report.ts_s == 49056.809);
    CHECK(report.time_us == 49'056'809'000);  // seconds on the DVL's clock, in microseconds
    CHECK(report.position.x() == Approx(12.43563613697886467).epsilon(1e-15));
    CHECK(report.position.y() == Approx(64.617631152402609587).epsilon(1e-15));
    CHECK(report.position.z() == Approx(1.767641898933798075).epsilon(1e-15));
    CHECK(report.std_m == Approx(0.001959984190762043).epsilon(1e-15));
    CHECK(report.roll_deg == 0.6173566579818726);
    CHECK(report.pitch_deg == 0.6173566579818726);
    CHECK(report.yaw_deg == 0.6173566579818726);
    CHECK(report.status == 0);
}

TEST_CASE("DVL JSON: commands encode like the vendor's examples", "[dvl]") {
    CHECK(encode_command(reset_dead_reckoning_command()) == vector_line_starting_with("{\"command\":\"reset_dead_reckoning\"") + "\n");
    CHECK(encode_command(calibrate_gyro_command()) == vector_line_starting_with("{\"command\":\"calibrate_gyro\"") + "\n");
    DvlConfigUpdate update;
    update.speed_of_sound = 1480.0;
    const std::string set = encode_command(set_config_command(update));
    REQUIRE(set.back() == '\n');
    CHECK(Json::parse(set) == Json::parse(vector_line_starting_with("{\"command\":\"set_config\"")));
    CHECK(Json::parse(encode_command(get_config_command())) == Json{{"command", "get_config"}});
    CHECK(Json::parse(encode_command(trigger_ping_command())) == Json{{"command", "trigger_ping"}});
    // Commands are what the host sends, not what the DVL reports.
    expect_rejection(parse_json_line(vector_line_starting_with("{\"command\""), 0), RejectKind::MissingField);
}

TEST_CASE("DVL JSON: the simulator's reports round-trip in json_v3, v3.1 and v3.2", "[dvl]") {
    using slv::sim::DvlJsonFormat;
    const auto sent = sample_velocity_report();
    for (const auto& [format, expected] : {std::pair{DvlJsonFormat::V3, ReportFormat::JsonV3},
                                          std::pair{DvlJsonFormat::V3_1, ReportFormat::JsonV3_1},
                                          std::pair{DvlJsonFormat::V3_2, ReportFormat::JsonV3_2}}) {
        INFO(slv::sim::dvlFormatName(format));
        const auto velocity = expect<VelocityReport>(parse_json_line(velocity_line(format) + "\n", kT0 + 170'000));
        CHECK(velocity.receive_time_us == kT0 + 170'000);
        CHECK(velocity.format == expected);
        check_velocity_matches(velocity, sent);
        CHECK(velocity.tracking_mode.has_value() == (format == DvlJsonFormat::V3_2));
        if (velocity.tracking_mode) CHECK(*velocity.tracking_mode == "bottom");

        const auto dr_sent = sample_dead_reckoning_report();
        const std::string dr_line = slv::sim::deadReckoningReportJsonLine(dr_sent, format);
        const auto dr = expect<DeadReckoningReport>(parse_json_line(dr_line + "\r\n", kT0 + 401'000));
        CHECK(dr.format == expected);
        CHECK(dr.ts_s == dr_sent.ts_s);
        CHECK(dr.time_us == kT0 + 400'000);
        CHECK(dr.position == dr_sent.position);
        CHECK(dr.std_m == dr_sent.std_m);
        CHECK(dr.roll_deg == f32(dr_sent.roll_deg));
        CHECK(dr.pitch_deg == f32(dr_sent.pitch_deg));
        CHECK(dr.yaw_deg == f32(dr_sent.yaw_deg));
        CHECK(dr.status == dr_sent.status);
    }
}

TEST_CASE("DVL JSON: every line of a simulated run parses, with its device times", "[dvl]") {
    slv::sim::VehicleSimulator vehicle;
    slv::sim::DvlA50Params params;
    params.format = slv::sim::DvlJsonFormat::V3_2;
    slv::sim::DvlA50 dvl(params, 7);
    vehicle.setCommand({0.3, 0.0, 0.0, 0.0});
    std::vector<slv::sim::DvlOutputLine> lines;
    vehicle.runFor(3'000'000, [&](const slv::sim::VehicleState& state) {
        dvl.update(state);
        for (auto& line : dvl.takeTransmittedLines()) lines.push_back(std::move(line));
    });
    int velocities = 0;
    int positions = 0;
    for (const auto& line : lines) {
        INFO(line.json_line);
        const JsonLineResult result = parse_json_line(line.json_line, line.receive_time_us);
        const Json json = Json::parse(line.json_line);  // the independent reading
        if (line.kind == slv::sim::DvlOutputLine::Kind::Velocity) {
            const auto report = expect<VelocityReport>(result);
            ++velocities;
            CHECK(report.receive_time_us == line.receive_time_us);
            CHECK(report.time_of_transmission_us == line.transmission_time_us);
            CHECK(report.time_of_validity_us == json["time_of_validity"].get<std::int64_t>());
            CHECK(report.time_of_validity_us < report.time_of_transmission_us);
            CHECK(report.time_of_transmission_us < report.receive_time_us);
            CHECK(report.velocity.x() == json["vx"].get<double>());
            CHECK(report.fom == json["fom"].get<double>());
            CHECK(report.altitude == json["altitude"].get<double>());
            CHECK(report.velocity_valid == json["velocity_valid"].get<bool>());
        } else {
            const auto report = expect<DeadReckoningReport>(result);
            ++positions;
            CHECK(report.ts_s == json["ts"].get<double>());
            CHECK(report.time_us == std::llround(json["ts"].get<double>() * 1e6));
            CHECK(report.time_us < report.receive_time_us);
            CHECK(report.position.x() == json["x"].get<double>());
            CHECK(report.yaw_deg == json["yaw"].get<double>());
        }
    }
    CHECK(velocities >= 20);
    CHECK(positions >= 10);
}

TEST_CASE("DVL JSON: command responses and the configuration", "[dvl]") {
    const auto response = expect<CommandResponse>(parse_json_line(
        R"({"response_to": "get_config", "success": true, "error_message": "", "result": {"speed_of_sound": 1475.0, "acoustic_enabled": true, "dark_mode_enabled": false, "mounting_rotation_offset": 0.0, "range_mode": "auto", "periodic_cycling_enabled": true}, "format": "json_v3.1", "type": "response"})",
        kT0 + 9));
    CHECK(response.receive_time_us == kT0 + 9);
    CHECK(response.response_to == "get_config");
    CHECK(response.success);
    CHECK(response.error_message.empty());
    CHECK(response.format == "json_v3.1");
    const auto parsed = parse_config(response.result);
    REQUIRE(std::holds_alternative<DvlConfig>(parsed));
    const DvlConfig& config = std::get<DvlConfig>(parsed);
    CHECK(config.speed_of_sound == 1475.0);
    CHECK(config.acoustic_enabled);
    CHECK_FALSE(config.dark_mode_enabled);
    CHECK(config.mounting_rotation_offset == 0.0);
    CHECK(config.range_mode == "auto");
    CHECK(config.periodic_cycling_enabled == std::optional<bool>(true));

    const auto refused = expect<CommandResponse>(parse_json_line(
        R"({"response_to":"set_config","success":false,"error_message":"speed_of_sound must be a number in 1000-2000","result":null,"type":"response"})",
        0));
    CHECK_FALSE(refused.success);
    CHECK(refused.error_message == "speed_of_sound must be a number in 1000-2000");
    CHECK(refused.result.is_null());
    CHECK(std::holds_alternative<Rejection>(parse_config(Json{{"speed_of_sound", "fast"}})));
    expect_rejection(parse_json_line(R"({"response_to":"x","success":"yes","error_message":"","result":null,"type":"response"})", 0),
                     RejectKind::WrongType);
    expect_rejection(parse_json_line(R"({"response_to":"x","success":true,"error_message":"","type":"response"})", 0),
                     RejectKind::MissingField);
}

TEST_CASE("DVL JSON: a line missing any required field is rejected whole", "[dvl]") {
    for (const auto& [line, format] :
         {std::pair{velocity_line(slv::sim::DvlJsonFormat::V3_2), "velocity"},
          std::pair{slv::sim::deadReckoningReportJsonLine(sample_dead_reckoning_report(), slv::sim::DvlJsonFormat::V3_1),
                    "position_local"}}) {
        const Json full = Json::parse(line);
        for (auto it = full.begin(); it != full.end(); ++it) {
            INFO(format << " without " << it.key());
            Json damaged = full;
            damaged.erase(it.key());
            const JsonLineResult result = parse_json_line(damaged.dump(), 0);
            REQUIRE(std::holds_alternative<Rejection>(result));
            const RejectKind kind = std::get<Rejection>(result).kind;
            CHECK((kind == RejectKind::MissingField));
            CHECK(std::get<Rejection>(result).reason.find(it.key()) != std::string::npos);
        }
    }
    // Inside a transducer, too.
    Json damaged = Json::parse(velocity_line());
    damaged["transducers"][3].erase("nsd");
    expect_rejection(parse_json_line(damaged.dump(), 0), RejectKind::MissingField);
}

TEST_CASE("DVL JSON: a field of the wrong type, a non-finite or out-of-range value is rejected", "[dvl]") {
    const Json full = Json::parse(velocity_line(slv::sim::DvlJsonFormat::V3_2));
    for (auto it = full.begin(); it != full.end(); ++it) {
        INFO("mistyped " << it.key());
        Json damaged = full;
        // A string where a number, bool or array is due; a number where a string is due.
        damaged[it.key()] = it.value().is_string() ? Json(12) : Json("12");
        expect_rejection(parse_json_line(damaged.dump(), 0), RejectKind::WrongType);
    }
    auto rejected_as = [&](const std::function<void(Json&)>& damage, RejectKind kind) {
        Json damaged = full;
        damage(damaged);
        expect_rejection(parse_json_line(damaged.dump(), 0), kind);
    };
    rejected_as([](Json& j) { j["status"] = 0.5; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["time_of_validity"] = 1.7e15; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["time_of_validity"] = std::uint64_t{18'000'000'000'000'000'000u}; }, RejectKind::BadValue);
    rejected_as([](Json& j) { j["velocity_valid"] = 1; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["transducers"].erase(0); }, RejectKind::BadValue);
    rejected_as([](Json& j) { j["transducers"][1]["beam_valid"] = "true"; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["transducers"][0] = 5; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["covariance"][2] = Json::array({1, 2}); }, RejectKind::BadValue);
    rejected_as([](Json& j) { j["covariance"][1][1] = nullptr; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["covariance"] = 0.0; }, RejectKind::WrongType);
    rejected_as([](Json& j) { j["format"] = "json_v2"; }, RejectKind::UnsupportedFormat);
    rejected_as([](Json& j) { j["format"] = "json_v4"; }, RejectKind::UnsupportedFormat);
    rejected_as([](Json& j) { j["type"] = "velocity_water"; }, RejectKind::UnknownType);
    rejected_as([](Json& j) { j["type"] = "imu"; }, RejectKind::UnknownType);
    // json_v3.2 must carry tracking_mode.
    rejected_as([](Json& j) { j.erase("tracking_mode"); }, RejectKind::MissingField);

    // A later minor version is read as json_v3.2.
    Json later = full;
    later["format"] = "json_v3.7";
    CHECK(expect<VelocityReport>(parse_json_line(later.dump(), 0)).format == ReportFormat::JsonLater);

    // NaN and Infinity are not JSON; a number too large for a double is not finite.
    std::string line = velocity_line();
    const std::string vx = "\"vx\": ";
    const std::size_t at = line.find(vx) + vx.size();
    const std::size_t end = line.find(',', at);
    for (const char* value : {"NaN", "nan", "Infinity", "-Infinity", "1e999"}) {
        INFO(value);
        std::string damaged = line;
        damaged.replace(at, end - at, value);
        const JsonLineResult result = parse_json_line(damaged, 0);
        REQUIRE(std::holds_alternative<Rejection>(result));
        const RejectKind kind = std::get<Rejection>(result).kind;
        CHECK((kind == RejectKind::NotJson || kind == RejectKind::BadValue));
    }
}

TEST_CASE("DVL JSON: garbage, cut lines, non-objects and overlong lines are rejected", "[dvl]") {
    const std::string line = velocity_line();
    // Every cut of a line is rejected (an object's closing brace is its last byte).
    for (std::size_t length = 1; length < line.size(); ++length) {
        INFO("cut at " << length);
        const JsonLineResult result = parse_json_line(line.substr(0, length), 0);
        REQUIRE(std::holds_alternative<Rejection>(result));
        CHECK(std::get<Rejection>(result).kind == RejectKind::NotJson);
    }
    expect_rejection(parse_json_line("\x01\x02\xff garbage", 0), RejectKind::NotJson);
    expect_rejection(parse_json_line("wrz,0.1*00", 0), RejectKind::NotJson);
    expect_rejection(parse_json_line(line + line, 0), RejectKind::NotJson);
    expect_rejection(parse_json_line("[1, 2, 3]", 0), RejectKind::NotAnObject);
    expect_rejection(parse_json_line("42", 0), RejectKind::NotAnObject);
    expect_rejection(parse_json_line("{}", 0), RejectKind::MissingField);
    expect_rejection(parse_json_line("  \r\n", 0), RejectKind::Empty);
    expect_rejection(parse_json_line("{\"type\": \"velocity\", \"pad\": \"" + std::string(kDefaultMaxLineBytes, 'x') + "\"}", 0),
                     RejectKind::TooLong);
}

TEST_CASE("DVL line assembler: partial lines wait for their line end, overlong lines are discarded and counted", "[dvl]") {
    const std::string a = velocity_line();
    const std::string b = slv::sim::deadReckoningReportJsonLine(sample_dead_reckoning_report(), slv::sim::DvlJsonFormat::V3_1);
    const std::string stream = a + "\n" + b + "\r\n";
    // Split at every position: the same two lines, whole.
    for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
        LineAssembler assembler;
        std::vector<std::string> lines = assembler.push(std::string_view(stream).substr(0, cut));
        for (std::string& line : assembler.push(std::string_view(stream).substr(cut))) lines.push_back(std::move(line));
        INFO("cut at " << cut);
        REQUIRE(lines.size() == 2);
        CHECK(lines[0] == a);
        CHECK(lines[1] == b);
        CHECK(assembler.pending_bytes() == 0);
    }
    // Byte by byte.
    LineAssembler bytewise;
    std::vector<std::string> lines;
    for (const char c : stream) {
        for (std::string& line : bytewise.push(std::string_view(&c, 1))) lines.push_back(std::move(line));
    }
    CHECK(lines == std::vector<std::string>{a, b});

    // A line over the limit is dropped up to its line end; the next line is whole.
    LineAssembler small(64);
    CHECK(small.push(std::string(50, 'x')).empty());
    CHECK(small.push(std::string(50, 'y')).empty());
    CHECK(small.push(std::string(500, 'z')).empty());
    CHECK(small.overlong_lines() == 0);
    CHECK(small.push("zz\r\n{\"ok\": 1}\n") == std::vector<std::string>{"{\"ok\": 1}"});
    CHECK(small.overlong_lines() == 1);
    CHECK(small.overlong_bytes() == 602);
    // CR alone ends a line (serial); empty lines are dropped.
    CHECK(small.push("a\rb\n\n\r\nc") == std::vector<std::string>{"a", "b"});
    CHECK(small.pending_bytes() == 1);
    CHECK(small.drop_partial() == 1);
    CHECK(small.pending_bytes() == 0);
}

TEST_CASE("DVL JSON: device times outside 0..2^53 us are refused, INT64_MIN included", "[dvl][robustness]") {
    Json object = Json::parse(velocity_line());
    for (const char* key : {"time_of_transmission", "time_of_validity"}) {
        for (const std::int64_t hostile : {std::numeric_limits<std::int64_t>::min(), std::int64_t{-1}, (std::int64_t{1} << 53) + 1,
                                           std::numeric_limits<std::int64_t>::max()}) {
            Json line = object;
            line[key] = hostile;
            const Rejection rejection = expect_rejection(parse_json_line(line.dump() + "\n", kT0), RejectKind::BadValue);
            CHECK_THAT(rejection.reason, Catch::Contains(key) && Catch::Contains("out of range"));
        }
    }
}

TEST_CASE("DVL clock estimate: hostile times are left out and counted, never overflow", "[dvl][robustness]") {
    slv::navigation::NavigationInput input;
    VelocityReport hostile;
    hostile.receive_time_us = std::numeric_limits<std::int64_t>::max();
    hostile.time_of_transmission_us = std::numeric_limits<std::int64_t>::min();
    input.velocities.push_back(hostile);
    VelocityReport sane;
    sane.receive_time_us = kT0 + 50'000;
    sane.time_of_transmission_us = kT0;
    input.velocities.push_back(sane);
    DeadReckoningReport hostile_dr;
    hostile_dr.receive_time_us = std::numeric_limits<std::int64_t>::min();
    hostile_dr.time_us = std::numeric_limits<std::int64_t>::max();
    input.dead_reckoning.push_back(hostile_dr);
    const slv::navigation::DeviceClock clock = slv::navigation::estimate_device_clock(input);
    CHECK(clock.reports == 1);
    CHECK(clock.out_of_range == 2);
    CHECK(clock.median_latency_us == 50'000);
    CHECK(clock.trusted);
    CHECK_THAT(clock.describe(), Catch::Contains("2 reports with a time beyond"));
}

TEST_CASE("DVL lines: a receive time beyond 2^53 us is a rejection, not a report", "[dvl][robustness]") {
    slv::navigation::NavigationInput input;
    slv::navigation::NavigationReadReport report;
    CHECK_FALSE(slv::navigation::add_dvl_line(input, velocity_line(), std::numeric_limits<std::int64_t>::min(), &report));
    CHECK(input.velocities.empty());
    CHECK(report.rejected_lines == 1);
    REQUIRE(report.first_rejections.size() == 1);
    CHECK_THAT(report.first_rejections[0].reason, Catch::Contains("receive time"));
}

TEST_CASE("DVL JSON: a line nested deeper than 64 levels is refused as not JSON", "[dvl][robustness]") {
    const std::string deep = std::string(5000, '[') + std::string(5000, ']') + "\n";
    const Rejection rejection = expect_rejection(parse_json_line(deep, kT0, 1 << 20), RejectKind::NotJson);
    CHECK_THAT(rejection.reason, Catch::Contains("nested deeper than 64"));
}
