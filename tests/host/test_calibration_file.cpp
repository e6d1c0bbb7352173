// The calibration file (sdk calibration_file.hpp, docs/calibration-format.md): round trip, the
// reference frames' sensor objects, the shipped default file, and every refusal naming its field.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/calibration/sensor_json.hpp"
#include "temp_dir.hpp"

using namespace slv::calibration;
using nlohmann::json;

namespace {

const std::filesystem::path kFrames = std::filesystem::path(SLV_REFERENCE_DIR) / "frames";
// The shipped default file, found beside this source (tests/host -> sdk/data).
const std::filesystem::path kDefaultFile =
    std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "sdk" / "data" /
    "default-calibration.json";

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// The message read_calibration gives for `doc`, written to a file; empty if it is accepted.
std::string refusal_of(const json& doc) {
    slv::test::TempDir dir("slv_calibration");
    const auto path = dir / "calibration.json";
    write_text(path, doc.dump(2));
    try {
        (void)read_calibration(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return {};
}

json default_document() { return calibration_to_json(default_calibration()); }

}  // namespace

TEST_CASE("The default calibration is system.md's sensor and is valid", "[calibration]") {
    const SensorCalibration cal = default_calibration();
    CHECK_FALSE(validate(cal).has_value());
    CHECK(cal.geometry.camera.width == 1280);
    CHECK(cal.geometry.camera.height == 1024);
    CHECK(cal.geometry.camera.fx == 2500.0);
    CHECK(cal.geometry.port.glass_thickness_mm == 3.0);
    CHECK(cal.geometry.port.n_water == 1.337);
    CHECK(cal.lasers[0].wavelength_nm == 450.0);
    CHECK(cal.lasers[1].power_w == 0.08);
    CHECK(cal.exposure_s == 0.001);
    // Camera looking down: the optical axis is the vehicle's z (down), image u is starboard.
    CHECK(cal.T_vehicle_camera.linear() * Eigen::Vector3d::UnitZ() == Eigen::Vector3d::UnitZ());
    CHECK(cal.T_vehicle_camera.linear() * Eigen::Vector3d::UnitX() == Eigen::Vector3d::UnitY());
}

TEST_CASE("A calibration round-trips exactly through its file", "[calibration]") {
    SensorCalibration cal = default_calibration();
    cal.name = "unit 7";
    cal.serial = "SLV-0007";
    cal.geometry.camera.fx = 2503.123456789012;
    cal.geometry.camera.k1 = -0.1234567890123456;
    cal.geometry.camera.p2 = 1e-7 / 3.0;
    cal.geometry.port.n_water = 1.3391;
    cal.lasers[1].power_w = 0.0799999999;
    cal.exposure_s = 0.0004;
    cal.T_vehicle_camera.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    cal.T_vehicle_camera.translation() = Eigen::Vector3d(123.456, -7.0 / 3.0, 1e-3);
    REQUIRE_FALSE(validate(cal).has_value());

    slv::test::TempDir dir("slv_calibration");
    write_calibration(dir / "c.json", cal);
    const SensorCalibration back = read_calibration(dir / "c.json");
    CHECK(same_calibration(cal, back));
    CHECK(same_calibration(cal, parse_calibration(calibration_to_json(cal))));
    // Written again, the file is byte for byte the same.
    write_calibration(dir / "d.json", back);
    std::ifstream a(dir / "c.json"), b(dir / "d.json");
    CHECK(std::string(std::istreambuf_iterator<char>(a), {}) == std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST_CASE("The shipped default calibration file equals default_calibration()", "[calibration]") {
    REQUIRE(std::filesystem::is_regular_file(kDefaultFile));
    CHECK(same_calibration(read_calibration(kDefaultFile), default_calibration()));
}

TEST_CASE("The reference frames' sensor objects are read, the rest defaulted", "[calibration]") {
    for (const char* folder : {"a_flat_seabed_450", "pb_straight_pipe_parallel", "d_plate_700"}) {
        INFO(folder);
        const auto path = kFrames / folder / "frame_0000.json";
        const SensorCalibration cal = read_calibration(path);
        std::ifstream in(path);
        const json sensor = json::parse(in).at("sensor");
        CHECK(cal.geometry.camera.fx == sensor.at("intrinsics").at("fx").get<double>());
        CHECK(cal.geometry.port.d0_mm == sensor.at("port").at("d0_mm").get<double>());
        for (std::size_t i = 0; i < 2; ++i) {
            const json& l = sensor.at("lasers")[i];
            CHECK(cal.geometry.lasers[i].origin_mm.y() == l.at("origin_mm")[1].get<double>());
            CHECK(cal.geometry.lasers[i].central_dir.z() == l.at("central_dir")[2].get<double>());
            CHECK(cal.lasers[i].power_w == l.at("power_W").get<double>());
            CHECK(cal.lasers[i].sheet_half_width_1e2_mm == l.at("sheet_half_width_1e2_mm").get<double>());
        }
        CHECK(cal.exposure_s == sensor.at("imager").at("exposure_s").get<double>());
        CHECK(cal.T_vehicle_camera.matrix() == default_calibration().T_vehicle_camera.matrix());
        // The older entry points read through the same parser.
        CHECK(read_sensor_geometry(path).lasers[1].origin_mm == cal.geometry.lasers[1].origin_mm);
        CHECK(sensor_geometry_from_json(sensor).camera.v0 == cal.geometry.camera.v0);
    }
    // The paper-like pb sensor is the default's geometry.
    const SensorCalibration pb = read_calibration(kFrames / "pb_straight_pipe_parallel" / "frame_0000.json");
    const SensorCalibration def = default_calibration();
    for (std::size_t i = 0; i < 2; ++i) {
        CHECK((pb.geometry.lasers[i].central_dir - def.geometry.lasers[i].central_dir).norm() < 1e-15);
        CHECK(pb.geometry.lasers[i].origin_mm == def.geometry.lasers[i].origin_mm);
    }
}

TEST_CASE("Malformed or impossible calibration files are refused, naming the field", "[calibration]") {
    struct Case {
        const char* what;
        void (*mutate)(json&);
        const char* field;
    };
    const Case cases[] = {
        {"zero fx", [](json& d) { d["intrinsics"]["fx"] = 0.0; }, "intrinsics.fx"},
        {"negative fy", [](json& d) { d["intrinsics"]["fy"] = -2500.0; }, "intrinsics.fy"},
        {"fx as text", [](json& d) { d["intrinsics"]["fx"] = "2500"; }, "intrinsics.fx"},
        {"missing fx", [](json& d) { d["intrinsics"].erase("fx"); }, "intrinsics.fx"},
        {"u0 outside", [](json& d) { d["intrinsics"]["u0"] = 1300.0; }, "intrinsics.u0"},
        {"v0 outside", [](json& d) { d["intrinsics"]["v0"] = -3.0; }, "intrinsics.v0"},
        {"image too wide", [](json& d) { d["image"]["width"] = 2048; }, "image.width"},
        {"image too tall", [](json& d) { d["image"]["height"] = 1080; }, "image.height"},
        {"fractional width", [](json& d) { d["image"]["width"] = 1279.5; }, "image.width"},
        {"non-unit port normal", [](json& d) { d["port"]["normal"] = {0.0, 0.0, 1.1}; }, "port.normal"},
        {"port normal towards camera", [](json& d) { d["port"]["normal"] = {0.0, 0.0, -1.0}; }, "port.normal"},
        {"port normal of two numbers", [](json& d) { d["port"]["normal"] = {0.0, 1.0}; }, "port.normal"},
        {"zero d0", [](json& d) { d["port"]["d0_mm"] = 0.0; }, "port.d0_mm"},
        {"zero glass", [](json& d) { d["port"]["glass_thickness_mm"] = 0.0; }, "port.glass_thickness_mm"},
        {"glass index above 3", [](json& d) { d["port"]["n_glass"] = 3.5; }, "port.n_glass"},
        {"air index below 1", [](json& d) { d["port"]["n_air"] = 0.9; }, "port.n_air"},
        {"water index of glass", [](json& d) { d["port"]["n_water"] = 1.5; }, "port.n_water"},
        {"laser in the port", [](json& d) { d["lasers"][0]["origin_mm"] = {0.0, -30.0, 10.0}; }, "lasers[0].origin_mm"},
        {"laser beyond the port", [](json& d) { d["lasers"][1]["origin_mm"] = {0.0, -80.0, 20.0}; }, "lasers[1].origin_mm"},
        {"non-unit central dir", [](json& d) { d["lasers"][1]["central_dir"] = {0.0, 0.0, 1.0001}; }, "lasers[1].central_dir"},
        {"non-unit fan dir", [](json& d) { d["lasers"][0]["fan_dir"] = {0.5, 0.0, 0.0}; }, "lasers[0].fan_dir"},
        {"fan dir not perpendicular", [](json& d) { d["lasers"][0]["fan_dir"] = {0.0, 1.0, 0.0}; }, "lasers[0].fan_dir"},
        {"laser pointing into the housing",
         [](json& d) {
             d["lasers"][0]["central_dir"] = {0.0, 0.0, -1.0};
         },
         "lasers[0].central_dir"},
        {"laser totally reflected",
         [](json& d) {
             // Air denser than water (allowed index, impossible path): 70 deg incidence reflects.
             d["port"]["n_air"] = 1.45;
             const double t = 70.0 * std::numbers::pi / 180.0;
             d["lasers"][0]["central_dir"] = {0.0, std::sin(t), std::cos(t)};
         },
         "lasers[0].central_dir"},
        {"fan edge missing the port",
         [](json& d) {
             const double t = 60.0 * std::numbers::pi / 180.0;
             d["lasers"][1]["central_dir"] = {std::sin(t), 0.0, std::cos(t)};
             d["lasers"][1]["fan_dir"] = {-std::cos(t), 0.0, std::sin(t)};
             d["lasers"][1]["fan_half_angle_deg"] = 70.0;
         },
         "lasers[1].fan_half_angle_deg"},
        {"zero fan angle", [](json& d) { d["lasers"][0]["fan_half_angle_deg"] = 0.0; }, "lasers[0].fan_half_angle_deg"},
        {"fan angle 85", [](json& d) { d["lasers"][1]["fan_half_angle_deg"] = 85.0; }, "lasers[1].fan_half_angle_deg"},
        {"zero sheet", [](json& d) { d["lasers"][0]["sheet_half_width_1e2_mm"] = 0.0; }, "lasers[0].sheet_half_width_1e2_mm"},
        {"negative power", [](json& d) { d["lasers"][1]["power_W"] = -0.08; }, "lasers[1].power_W"},
        {"three lasers", [](json& d) { d["lasers"].push_back(d["lasers"][0]); }, "lasers"},
        {"zero exposure", [](json& d) { d["imager"]["exposure_s"] = 0.0; }, "imager.exposure_s"},
        {"exposure of 2 s", [](json& d) { d["imager"]["exposure_s"] = 2.0; }, "imager.exposure_s"},
        {"rotation not orthonormal",
         [](json& d) { d["vehicle"]["T_vehicle_camera"]["rotation"][2][2] = 1.01; },
         "vehicle.T_vehicle_camera.rotation"},
        {"rotation a reflection",
         [](json& d) { d["vehicle"]["T_vehicle_camera"]["rotation"][2][2] = -1.0; },
         "vehicle.T_vehicle_camera.rotation"},
        {"newer version", [](json& d) { d["version"] = 2; }, "version"},
        {"version zero", [](json& d) { d["version"] = 0; }, "version"},
        {"other format", [](json& d) { d["format"] = "slv-calibratoin"; }, "format"},
        {"typo in a top-level key", [](json& d) { d["prot"] = d["port"]; }, "prot"},
        {"typo in a nested key",
         [](json& d) {
             d["port"]["d0mm"] = 12.0;
         },
         "port.d0mm"},
        {"typo in a laser key", [](json& d) { d["lasers"][0]["power_w"] = 0.08; }, "lasers[0].power_w"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        json doc = default_document();
        c.mutate(doc);
        const std::string message = refusal_of(doc);
        INFO(message);
        CHECK(message.find("field '" + std::string(c.field) + "'") != std::string::npos);
    }
    json newer = default_document();
    newer["version"] = 2;
    CHECK(refusal_of(newer).find("this build reads version 1") != std::string::npos);
    json water = default_document();
    water["port"]["n_water"] = 1.45;
    CHECK(refusal_of(water).find("not water") != std::string::npos);
}

TEST_CASE("validate() catches what JSON cannot carry, and the writer refuses it", "[calibration]") {
    SensorCalibration cal = default_calibration();
    cal.geometry.camera.fx = std::numeric_limits<double>::quiet_NaN();
    REQUIRE(validate(cal).has_value());
    CHECK(validate(cal)->field == "intrinsics.fx");
    cal = default_calibration();
    cal.geometry.lasers[1].origin_mm.x() = std::numeric_limits<double>::infinity();
    REQUIRE(validate(cal).has_value());
    CHECK(validate(cal)->field == "lasers[1].origin_mm");
    slv::test::TempDir dir("slv_calibration");
    CHECK_THROWS_WITH(write_calibration(dir / "bad.json", cal), Catch::Contains("lasers[1].origin_mm"));
    CHECK_FALSE(std::filesystem::exists(dir / "bad.json"));
}

TEST_CASE("A file that is not JSON, or not there, is refused", "[calibration]") {
    slv::test::TempDir dir("slv_calibration");
    write_text(dir / "broken.json", "{\"format\": \"slv-calibration\", \"version\": 1,");
    CHECK_THROWS_WITH(read_calibration(dir / "broken.json"), Catch::Contains("not valid JSON"));
    CHECK_THROWS_WITH(read_calibration(dir / "absent.json"), Catch::Contains("cannot open"));
    write_text(dir / "array.json", "[1, 2]");
    CHECK_THROWS_WITH(read_calibration(dir / "array.json"), Catch::Contains("must be a JSON object"));
}

// Not run by default: rewrites sdk/data/default-calibration.json from default_calibration(), for
// when the defaults are meant to change (`slv_host_tests "[.write-default-calibration]"`).
TEST_CASE("Write the shipped default calibration file", "[.write-default-calibration]") {
    std::filesystem::create_directories(kDefaultFile.parent_path());
    write_calibration(kDefaultFile, default_calibration());
    CHECK(same_calibration(read_calibration(kDefaultFile), default_calibration()));
}

TEST_CASE("The example in docs/calibration-format.md is a valid file of the default sensor", "[calibration]") {
    const auto doc_path = kDefaultFile.parent_path().parent_path().parent_path() / "docs" / "calibration-format.md";
    std::ifstream in(doc_path);
    REQUIRE(in);
    const std::string text(std::istreambuf_iterator<char>(in), {});
    const std::size_t start = text.find("```json\n");
    REQUIRE(start != std::string::npos);
    const std::size_t end = text.find("```", start + 8);
    const SensorCalibration cal = parse_calibration(json::parse(text.substr(start + 8, end - start - 8)));
    SensorCalibration expected = default_calibration();
    expected.name = cal.name;
    CHECK(same_calibration(cal, expected));
}

TEST_CASE("The default sensor's stripes are in the image at the 45 cm working distance", "[calibration]") {
    const SensorCalibration cal = default_calibration();
    for (int laser = 0; laser < 2; ++laser) {
        const auto row = stripe_row_at_depth(cal.geometry, laser, 450.0);
        REQUIRE(row.has_value());
        CHECK(*row > 0.0);
        CHECK(*row < 1023.0);
    }
    // The extraction is set up from the calibration alone, over a depth range that holds 45 cm.
    std::unique_ptr<ExtractionSetup> setup;
    REQUIRE_NOTHROW(setup = derive_extraction_setup(cal.geometry));
    REQUIRE(setup != nullptr);
    CHECK(setup->depth_range.min_mm < 450.0);
    CHECK(setup->depth_range.max_mm > 450.0);
    CHECK(setup->settings.min_depth_mm < 450);
    CHECK(setup->settings.max_depth_mm > 450);
    CHECK(slv::stripe::check_geometry(setup->geometry(), setup->settings) == slv::stripe::GeometryProblem::None);
}

TEST_CASE("A calibration whose laser never reaches the image is refused, saying why", "[calibration]") {
    SensorCalibration cal = default_calibration();
    // Laser 2 aimed 60 deg outwards, away from the camera's view: its stripe is never in the image.
    auto& laser = cal.geometry.lasers[1];
    const double outwards = laser.origin_mm.y() < 0.0 ? -1.0 : 1.0;
    laser.central_dir = Eigen::Vector3d(0.0, outwards * std::sin(std::numbers::pi / 3.0), std::cos(std::numbers::pi / 3.0));
    REQUIRE_THROWS_AS(derive_extraction_setup(cal.geometry), std::invalid_argument);
    REQUIRE_THROWS_WITH(derive_extraction_setup(cal.geometry), Catch::Contains("both lasers' stripes"));
}

TEST_CASE("An impossible calibration is refused for its own cause, not for a consequence", "[calibration][robustness]") {
    SECTION("laser 2 a copy of laser 1: the stripes can never be told apart") {
        SensorCalibration cal = default_calibration();
        cal.geometry.lasers[1] = cal.geometry.lasers[0];
        CHECK_THROWS_WITH(derive_extraction_setup(cal.geometry),
                          Catch::Contains("within 4 px of each other at every depth") && Catch::Contains("two different lasers"));
    }
    SECTION("a focal length of 5 px: stripes in the image at the port, not a table's depth limit") {
        SensorCalibration cal = default_calibration();
        cal.geometry.camera.fx = 5.0;
        cal.geometry.camera.fy = 5.0;
        CHECK_THROWS_WITH(derive_extraction_setup(cal.geometry),
                          Catch::Contains("closer than the 32 mm") && Catch::Contains("intrinsics (fx, fy") &&
                              !Catch::Contains("compact table"));
    }
    SECTION("the converging sensor, whose stripes cross at one depth, is still accepted") {
        const auto converging = read_calibration(std::string(SLV_SDK_DATA_DIR) + "/converging-calibration.json");
        REQUIRE_NOTHROW(derive_extraction_setup(converging.geometry));
    }
}

TEST_CASE("Hostile calibration files are refused naming the file, the field and what to do", "[calibration][robustness]") {
    slv::test::TempDir dir("slv_calibration");
    const auto path = dir / "hostile.json";
    std::string text = default_document().dump();

    SECTION("a number beyond double's range") {
        const std::size_t fx = text.find("\"fx\":");
        REQUIRE(fx != std::string::npos);
        const std::size_t end = text.find_first_of(",}", fx);
        text.replace(fx, end - fx, "\"fx\":1e999");
        write_text(path, text);
        CHECK_THROWS_WITH(read_calibration(path),
                          Catch::Contains("hostile.json") && Catch::Contains("intrinsics.fx") && Catch::Contains("write a finite number"));
    }
    SECTION("a string where a number belongs") {
        json doc = default_document();
        doc["lasers"][1]["origin_mm"][2] = "0";
        write_text(path, doc.dump());
        CHECK_THROWS_WITH(read_calibration(path), Catch::Contains("hostile.json") && Catch::Contains("lasers[1].origin_mm[2]") &&
                                                      Catch::Contains("must be a number"));
    }
    SECTION("nesting 200,000 levels deep") {
        const std::size_t depth = 200'000;
        write_text(path, R"({"format":"slv-calibration","name":)" + std::string(depth, '[') + std::string(depth, ']') + "}");
        CHECK_THROWS_WITH(read_calibration(path), Catch::Contains("hostile.json") && Catch::Contains("nested deeper than 64"));
    }
}
