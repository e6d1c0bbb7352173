// Triangulation: the exact model against the independent reference frames' ground truth, the
// paper's planar model against the exact one, the lookup table and the device's compact table
// against the direct exact solution over the whole image.
#include <cmath>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "reference_frame.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/triangulation/compact_table_builder.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"
#include "slv/triangulation/planar_sheet_model.hpp"
#include "slv/triangulation/sensor_triangulator.hpp"
#include "slv/triangulation/sheet_lookup_table.hpp"

namespace {

using namespace slv::triangulation;

const char* const kReferenceCases[] = {"a_flat_seabed_450", "pb_straight_pipe_parallel", "d_plate_700"};

slv::test::ReferenceFrame reference(const char* name) {
    return slv::test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + name);
}

Eigen::Vector3d vec(const slv::test::Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

TEST_CASE("exact model: the reference frames' stripe centres triangulate to their true 3D points", "[triangulation]") {
    for (const char* name : kReferenceCases) {
        const auto frame = reference(name);
        const ExactSheetModel exact(frame.geometry);
        const PlanarSheetModel planar(frame.geometry);
        double worst_exact = 0.0, worst_planar = 0.0, sum_planar = 0.0;
        int count = 0;
        for (const auto& gt : frame.ground_truth) {
            const int laser = gt.laser - 1;
            const auto p = exact.triangulate(laser, gt.u, gt.v);
            REQUIRE(p.has_value());
            worst_exact = std::max(worst_exact, (p->point - vec(gt.p_cam_mm)).norm());
            CHECK(p->miss_mm < 1e-6);
            const auto q = planar.triangulate(laser, gt.u, gt.v);
            REQUIRE(q.has_value());
            const double e = (*q - vec(gt.p_cam_mm)).norm();
            worst_planar = std::max(worst_planar, e);
            sum_planar += e * e;
            ++count;
        }
        CAPTURE(name, count, worst_exact, worst_planar, std::sqrt(sum_planar / count));
        REQUIRE(count > 1000);
        // The CSV holds its points to 1e-7 mm or so: the exact model agrees to that.
        CHECK(worst_exact < 1e-5);
        // The planar sheet costs millimetres (refraction.md: 2.7-8.4 mm worst case).
        CHECK(worst_planar > 1.0);
    }
}

TEST_CASE("planar model equals the exact one when the port normal lies in the fan plane", "[triangulation]") {
    slv::optics::SensorGeometry sensor = slv::calibration::default_calibration().geometry;
    // Fan along x, central ray tilted in y-z: the fan plane holds the port normal when the normal
    // is the central direction itself (a port tilted to face the laser).
    const Eigen::Vector3d central = Eigen::Vector3d(0.0, 0.1, 1.0).normalized();
    for (auto& laser : sensor.lasers) {
        laser.central_dir = central;
        laser.fan_dir = Eigen::Vector3d::UnitX();
    }
    sensor.port.normal = central;
    const ExactSheetModel exact(sensor);
    const PlanarSheetModel planar(sensor);
    double worst = 0.0;
    int count = 0;
    for (int v = 0; v < 1024; v += 16)
        for (int u = 0; u < 1280; u += 16) {
            const auto p = exact.triangulate(0, u, v);
            const auto q = planar.triangulate(0, u, v);
            REQUIRE(p.has_value() == q.has_value());
            if (!p || p->point.z() > 3000.0) continue;
            worst = std::max(worst, (p->point - *q).norm());
            ++count;
        }
    CAPTURE(count, worst);
    CHECK(count > 100);
    CHECK(worst < 1e-6);
}

TEST_CASE("lookup table: the exact model over the whole image to micrometres", "[triangulation]") {
    const auto calibration = slv::calibration::default_calibration();
    const ExactSheetModel exact(calibration.geometry);
    for (int laser = 0; laser < 2; ++laser) {
        const SheetLookupTable table(exact, laser, SheetTableSettings{});
        REQUIRE(table.valid_nodes() > 1000);
        double worst = 0.0, worst_within_1m = 0.0;
        int count = 0;
        // Off-node positions: every 7th column, rows at 0.37 px offsets.
        for (int u = 3; u < 1280; u += 7)
            for (double v = 0.37; v < 1023.0; v += 3.37) {
                const auto p = exact.triangulate(laser, u, v);
                const auto q = table.lookup(u, v);
                if (!p || !q) continue;
                const double e = (p->point - q->cast<double>()).norm();
                worst = std::max(worst, e);
                if (p->point.z() < 1000.0) worst_within_1m = std::max(worst_within_1m, e);
                ++count;
            }
        CAPTURE(laser, count, worst, worst_within_1m);
        CHECK(count > 10000);
        CHECK(worst_within_1m < 0.001);
        CHECK(worst < 0.005);  // out to 3 m
    }
}

TEST_CASE("compact device table: within 0.05 mm of the exact model, and checked when loaded", "[triangulation]") {
    const auto calibration = slv::calibration::default_calibration();
    const ExactSheetModel exact(calibration.geometry);
    for (int laser = 0; laser < 2; ++laser) {
        const CompactSheetTable table = build_compact_table(exact, laser);
        REQUIRE(check_table(table) == CompactTableProblem::None);
        CHECK(serialised_size(table) <= 20 * 1024);
        double worst = 0.0;
        int count = 0;
        for (int u = 5; u < 1280; u += 11)
            for (int v_q8 = 100; v_q8 < 1023 * 256; v_q8 += 797) {
                const auto p = exact.triangulate(laser, u, v_q8 / 256.0);
                slv::features::Point3Q16 q{};
                const auto status = lookup_point(table, u * 256, v_q8, q);
                if (!p || p->point.z() < 200.0 || p->point.z() > 1200.0) continue;
                if (status != CompactLookupStatus::Ok) continue;
                const Eigen::Vector3d got(q.x / 65536.0, q.y / 65536.0, q.z / 65536.0);
                worst = std::max(worst, (got - p->point).norm());
                ++count;
            }
        CAPTURE(laser, count, worst);
        CHECK(count > 5000);
        CHECK(worst < 0.05);

        // Storage round trip, damage and truncation.
        auto bytes = serialise(table);
        const CompactSheetTable back = deserialise_compact_table(bytes);
        CHECK(back.checksum == table.checksum);
        CHECK(back.nodes_v == table.nodes_v);
        bytes[bytes.size() / 2] ^= 0x10;
        CHECK_THROWS_WITH(deserialise_compact_table(bytes), Catch::Contains("checksum"));
        bytes.resize(bytes.size() - 5);
        CHECK_THROWS_WITH(deserialise_compact_table(bytes), Catch::Contains("wrong size"));
        // Outside the image or the tabulated rows: no point, a stated status.
        slv::features::Point3Q16 q{};
        CHECK(lookup_point(table, -256, 500 * 256, q) == CompactLookupStatus::OutsideTable);
        CHECK(lookup_point(table, 1280 * 256, 500 * 256, q) == CompactLookupStatus::OutsideTable);
    }
}

TEST_CASE("triangulator refuses a calibration whose sheet the camera cannot see, naming the laser", "[triangulation]") {
    auto calibration = slv::calibration::default_calibration();
    // Laser 2 turned to shine away from the camera's field of view.
    calibration.geometry.lasers[1].central_dir = Eigen::Vector3d(0.0, -0.6, 0.8);
    calibration.geometry.lasers[1].fan_dir = Eigen::Vector3d(1.0, 0.0, 0.0);
    CHECK_THROWS_WITH(SensorTriangulator(calibration, SheetModelKind::Exact), Catch::Contains("laser 2"));
    // The camera's optical centre in laser 1's fan plane: no triangulation baseline.
    calibration = slv::calibration::default_calibration();
    calibration.geometry.lasers[0].origin_mm = {0.0, 0.0, 0.0};
    calibration.geometry.lasers[0].central_dir = {0.0, 0.0, 1.0};
    CHECK_THROWS_WITH(SensorTriangulator(calibration, SheetModelKind::Table), Catch::Contains("laser 1"));
}

TEST_CASE("triangulator: the three models give one point per column of a profile", "[triangulation]") {
    const auto frame = reference("pb_straight_pipe_parallel");
    slv::calibration::SensorCalibration calibration = slv::calibration::default_calibration();
    calibration.geometry = frame.geometry;
    const SensorTriangulator exact(calibration, SheetModelKind::Exact);
    const SensorTriangulator table(calibration, SheetModelKind::Table);
    const SensorTriangulator planar(calibration, SheetModelKind::Planar);
    slv::stripe::StripeProfile profile{};
    int filled = 0;
    for (const auto& gt : frame.ground_truth) {
        if (gt.laser != 1) continue;
        const auto u = static_cast<std::size_t>(gt.u);
        if (profile.column_class[u] != slv::stripe::ColumnClass::None) continue;  // one centre a column
        profile.centre_v_q8[u] = static_cast<std::int32_t>(std::lround(gt.v * 256.0));
        profile.column_class[u] = gt.object_type == "pipe" ? slv::stripe::ColumnClass::Pipe : slv::stripe::ColumnClass::Seabed;
        profile.peak[u] = 200;
        ++filled;
    }
    std::vector<ProfilePoint> a, b, c;
    exact.triangulate_profile(0, profile, a);
    table.triangulate_profile(0, profile, b);
    planar.triangulate_profile(0, profile, c);
    REQUIRE(static_cast<int>(a.size()) == filled);
    REQUIRE(b.size() == a.size());
    REQUIRE(c.size() == a.size());
    double worst_table = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].column == b[i].column);
        worst_table = std::max(worst_table, (a[i].point_cam - b[i].point_cam).norm());
    }
    CHECK(worst_table < 0.002);
}

TEST_CASE("triangulation: a depth range no int holds is printed as it is, not as -2147483648", "[triangulation][robustness]") {
    SheetTableSettings range;
    range.min_depth_mm = 1e12;  // no laser is seen there: the refusal prints the range
    range.max_depth_mm = 2e12;
    try {
        const SensorTriangulator triangulator(slv::calibration::default_calibration(), SheetModelKind::Exact, range);
        FAIL("accepted a range no sheet is seen in");
    } catch (const std::invalid_argument& e) {
        const std::string message = e.what();
        INFO(message);
        CHECK(message.find("-2147483648") == std::string::npos);
        CHECK(message.find("1000000000000") != std::string::npos);
    }
}
