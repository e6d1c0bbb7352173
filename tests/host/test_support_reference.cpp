// Tests of the reference-frame loader in tests/support (reads shared/reference/frames/).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "reference_frame.hpp"
#include "temp_dir.hpp"

using namespace slv::test;

namespace {

const std::filesystem::path kFrames = std::filesystem::path(SLV_REFERENCE_DIR) / "frames";

void copy_frame_files(const std::filesystem::path& from, const std::filesystem::path& to) {
    for (const char* name : {"frame_0000.json", "frame_0000.pgm", "frame_0000_clean.pgm", "frame_0000_gt.csv"}) {
        std::filesystem::copy_file(from / name, to / name);
        std::filesystem::permissions(to / name, std::filesystem::perms::owner_write, std::filesystem::perm_options::add);
    }
}

}  // namespace

TEST_CASE("Reference frame pb_straight_pipe_parallel loads", "[support][reference]") {
    const ReferenceFrame f = load_reference_frame(kFrames / "pb_straight_pipe_parallel");
    CHECK(f.case_name == "pb_straight_pipe_parallel");
    CHECK(f.image.width == 1280);
    CHECK(f.image.height == 1024);
    CHECK(f.image_clean.width == 1280);
    CHECK(f.image_clean.height == 1024);
    CHECK(f.image != f.image_clean);

    CHECK(f.sensor.image_width == 1280);
    CHECK(f.sensor.image_height == 1024);
    CHECK(f.sensor.intrinsics.fx == 2500.0);
    CHECK(f.sensor.intrinsics.fy == 2500.0);
    CHECK(f.sensor.intrinsics.u0 == 639.5);
    CHECK(f.sensor.intrinsics.v0 == 511.5);
    CHECK(f.sensor.distortion.k1 == 0.0);
    CHECK(f.sensor.port.normal == Vec3{0.0, 0.0, 1.0});
    CHECK(f.sensor.port.d0_mm == 10.0);
    CHECK(f.sensor.port.glass_thickness_mm == 3.0);
    CHECK(f.sensor.port.n_glass == 1.49);
    CHECK(f.sensor.port.n_water == 1.337);
    REQUIRE(f.sensor.lasers.size() == 2);
    CHECK(f.laser(1).origin_mm == Vec3{0.0, -30.0, 0.0});
    CHECK(f.laser(2).origin_mm == Vec3{0.0, -80.0, 0.0});
    CHECK(f.laser(2).fan_half_angle_deg == 30.0);
    CHECK(f.laser(2).sheet_half_width_1e2_mm == 0.5);
    CHECK(f.laser(1).central_dir[2] == Approx(std::cos(8.0 * 3.141592653589793 / 180.0)));
    CHECK_THROWS_AS(f.laser(3), std::out_of_range);

    CHECK(f.T_world_cam[2][3] == 525.0);
    CHECK(f.T_world_cam[0][1] == -1.0);
    CHECK(f.T_world_cam[3][3] == 1.0);

    REQUIRE(f.pipe_relative.size() == 1);
    CHECK(f.pipe_relative[0].pipe == "pipe0");
    CHECK(f.pipe_relative[0].height_above_top_mm == 450.0);
    CHECK(f.pipe_relative[0].axis_tangent_cam == Vec3{0.0, -1.0, 0.0});
    CHECK(f.pipe_relative_json.is_array());
    CHECK(f.pipe_relative_json[0]["lateral_mm"].get<double>() == 0.0);

    REQUIRE(f.ground_truth.size() == 2560);
    for (const int laser : {1, 2}) {
        const auto pipe_columns = std::count_if(f.ground_truth.begin(), f.ground_truth.end(), [&](const ReferenceGtPoint& p) {
            return p.laser == laser && p.object_type == "pipe";
        });
        CHECK(pipe_columns == 514);
    }
    const ReferenceGtPoint& first = f.ground_truth.front();
    CHECK(first.laser == 1);
    CHECK(first.piece == 0);
    CHECK(first.u == 0.0);
    CHECK(first.v == Approx(668.966037072));
    CHECK(first.surface == "seabed");
    CHECK(first.p_cam_mm[2] == Approx(525.0));
    CHECK(first.p_world_mm[0] == Approx(-24.5142676));

    // (u, v) are image coordinates: the clean image is bright at the stated stripe rows.
    for (std::size_t i = 0; i < f.ground_truth.size(); i += 97) {
        const ReferenceGtPoint& p = f.ground_truth[i];
        const int u = static_cast<int>(std::lround(p.u));
        const int v = static_cast<int>(std::lround(p.v));
        CHECK(f.image_clean.at(u, v) > 40);
    }
}

TEST_CASE("A reference frame without a pipe has no pipe_relative", "[support][reference]") {
    const ReferenceFrame f = load_reference_frame(kFrames / "a_flat_seabed_450");
    CHECK(f.pipe_relative.empty());
    CHECK(f.sensor.lasers.size() == 2);
    CHECK(f.ground_truth.size() > 1000);
}

TEST_CASE("Reference frame loading reports missing files and fields", "[support][reference]") {
    const TempDir dir;
    CHECK_THROWS_WITH(load_reference_frame(dir / "nowhere"), Catch::Contains("not a directory"));
    CHECK_THROWS_WITH(load_reference_frame(dir.path()), Catch::Contains("frame_0000.json") && Catch::Contains("missing"));

    copy_frame_files(kFrames / "pb_straight_pipe_parallel", dir.path());
    std::filesystem::remove(dir / "frame_0000_clean.pgm");
    CHECK_THROWS_WITH(load_reference_frame(dir.path()), Catch::Contains("frame_0000_clean.pgm") && Catch::Contains("missing"));

    const TempDir dir2;
    copy_frame_files(kFrames / "pb_straight_pipe_parallel", dir2.path());
    {
        std::ifstream in(dir2 / "frame_0000.json");
        nlohmann::json doc = nlohmann::json::parse(in);
        doc["sensor"]["intrinsics"].erase("fy");
        std::ofstream(dir2 / "frame_0000.json") << doc.dump();
    }
    CHECK_THROWS_WITH(load_reference_frame(dir2.path()), Catch::Contains("missing field 'sensor.intrinsics.fy'"));

    std::ofstream(dir2 / "frame_0000.json") << "{ not json";
    CHECK_THROWS_WITH(load_reference_frame(dir2.path()), Catch::Contains("invalid JSON"));

    std::ofstream(dir2 / "bad_gt.csv") << "laser,piece,u,v\n1,0,0.0,1.0\n";
    CHECK_THROWS_WITH(read_reference_gt_csv(dir2 / "bad_gt.csv"), Catch::Contains("no column 'surface'"));
    std::ofstream(dir2 / "bad_gt2.csv")
        << "laser,piece,u,v,surface,object,object_type,x_cam,y_cam,z_cam,x_world,y_world,z_world\n"
        << "1,0,0.0,1.0,seabed,seabed,seabed,1,2,3,4,5,6\n"
        << "1,0,zero,1.0,seabed,seabed,seabed,1,2,3,4,5,6\n";
    CHECK_THROWS_WITH(read_reference_gt_csv(dir2 / "bad_gt2.csv"),
                      Catch::Contains("line 3") && Catch::Contains("column 'u' is not a number"));
}
