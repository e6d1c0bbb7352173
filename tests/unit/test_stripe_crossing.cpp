// Two pipe stripes followed through each other (crossing_stripes.hpp): a converging sensor's pipe
// whose surface passes the sheets' crossing depth.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "round_pipe_frame.hpp"
#include "slv/stripe/crossing_stripes.hpp"

using namespace slv::stripe;
using slv::test::converging_row_q8;
using slv::test::converging_test_geometry;
using slv::test::round_pipe_depth_q8;

namespace {

// Seabed 760 mm behind the crossing at 665 mm (laser 2's stripe at row 468, laser 1's at 555), a
// pipe of radius 60 mm with its top at 640 mm in front of it: each stripe crosses the other twice.
slv::test::RoundPipeScene crossing_pipe() {
    slv::test::RoundPipeScene scene;
    scene.seabed_mm = 760;
    scene.top_mm = 640;
    scene.radius_mm = 60;
    return scene;
}

CrossingSettings settings_between_seabeds(const slv::test::RoundPipeScene& scene) {
    CrossingSettings s;
    const int upper = (converging_row_q8(1, scene.seabed_mm * 256) + 128) >> 8;
    const int lower = (converging_row_q8(0, scene.seabed_mm * 256) + 128) >> 8;
    s.band = RowRange{static_cast<std::uint16_t>(upper + 8), static_cast<std::uint16_t>(lower - 8)};
    // The pipe peaks' footprints: where the pipe's top lies within 2 rows of the stripes' meeting.
    s.first_column = 528;
    s.last_column = 759;
    return s;
}

bool is_pipe(const CrossingTrack& t, int laser) { return track_is_pipe(t, *converging_test_geometry().geometry().lasers[laser], 64, 3); }

}  // namespace

TEST_CASE("crossing stripes: two stripes that cross twice are followed, and one way of parting them makes both pipes",
          "[stripe][crossing]") {
    const slv::test::RoundPipeScene scene = crossing_pipe();
    const slv::test::FramePainter frame = slv::test::round_pipe_frame(scene);
    static CrossingStripes stripes;
    REQUIRE(follow_crossing_stripes(frame.view(), settings_between_seabeds(scene), stripes));
    CHECK(stripes.merges == 2);
    // Either way of crossing over at each merge, and either laser for track 0.
    int fits = 0;
    unsigned fitting_mask = 0;
    int laser_of_track0 = -1;
    for (unsigned mask = 0; mask < (1U << stripes.merges); ++mask) {
        flip_after_merges(stripes, mask);
        for (int laser = 0; laser < 2; ++laser) {
            if (is_pipe(stripes.tracks[0], laser) && is_pipe(stripes.tracks[1], 1 - laser)) {
                ++fits;
                fitting_mask = mask;
                laser_of_track0 = laser;
            }
        }
        flip_after_merges(stripes, mask);
    }
    REQUIRE(fits == 1);
    CHECK(fitting_mask == 3U);  // crossed over at both merges
    flip_after_merges(stripes, fitting_mask);
    // Every centre lies on its own laser's row over the pipe, and the mixed columns have none.
    for (int t = 0; t < 2; ++t) {
        const CrossingTrack& track = stripes.tracks[static_cast<std::size_t>(t)];
        const int laser = t == 0 ? laser_of_track0 : 1 - laser_of_track0;
        INFO("track " << t << " laser " << laser + 1);
        int centres = 0;
        for (int u = track.first; u <= track.last; ++u) {
            if (track.peak[static_cast<std::size_t>(u)] == 0) continue;
            const std::int32_t z_q8 = round_pipe_depth_q8(scene, u);
            INFO("column " << u);
            REQUIRE(z_q8 > 0);
            const std::int32_t own = converging_row_q8(laser, z_q8);
            const std::int32_t other = converging_row_q8(1 - laser, z_q8);
            REQUIRE(std::abs(track.v_q8[static_cast<std::size_t>(u)] - own) <= 64);  // a quarter pixel
            REQUIRE(std::abs(own - other) >= 6 * 256);                               // never where the two lie close
            ++centres;
        }
        CHECK(centres > 200);
    }
}

TEST_CASE("crossing stripes: one stripe alone cannot be followed as two, and a flat stripe is no pipe", "[stripe][crossing]") {
    slv::test::FramePainter frame(1280, 1024, 8);
    frame.stripe(300, 900, 510 * 256, 3, 180);
    CrossingSettings s;
    s.band = RowRange{480, 540};
    s.first_column = 500;
    s.last_column = 700;
    static CrossingStripes stripes;
    CHECK_FALSE(follow_crossing_stripes(frame.view(), s, stripes));
    // Two flat stripes apart are followed, but neither is a pipe on either sheet.
    frame.stripe(300, 900, 525 * 256, 3, 180);
    REQUIRE(follow_crossing_stripes(frame.view(), s, stripes));
    for (int t = 0; t < 2; ++t) {
        for (int laser = 0; laser < 2; ++laser) CHECK_FALSE(is_pipe(stripes.tracks[static_cast<std::size_t>(t)], laser));
    }
}
