// Eq. 5: pipe position (means of the four boundary points) and heading.
#include "slv/features/pipe_pose.hpp"

#include "slv/fixed/atan2.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

namespace {

using slv::features::BoundaryPoints3D;
using slv::features::compute_pipe_pose;
using slv::features::kMaxAbsCoordinateQ16;
using slv::features::PipePoseStatus;
using slv::features::Point3Q16;
using slv::fixed::kHalfPiQ16;
using slv::fixed::kPiQ16;
using slv::fixed::kQuarterPiQ16;

constexpr std::int32_t mm(std::int32_t millimetres) { return millimetres * 65536; }  // |mm| < 8192

// A pipe centred at c whose stripe-1 midpoint is c + d/2 and stripe-2 midpoint c - d/2 (x-y),
// each stripe's ends +-n from its midpoint. Expected: means = c, heading = atan2(d.y, d.x).
BoundaryPoints3D pipe(Point3Q16 c, std::int32_t dx, std::int32_t dy, std::int32_t nx, std::int32_t ny) {
    const Point3Q16 m1{c.x + dx / 2, c.y + dy / 2, c.z};
    const Point3Q16 m2{c.x - dx / 2, c.y - dy / 2, c.z};
    return {{m1.x + nx, m1.y + ny, m1.z}, {m1.x - nx, m1.y - ny, m1.z},
            {m2.x + nx, m2.y + ny, m2.z}, {m2.x - nx, m2.y - ny, m2.z}};
}

}  // namespace

TEST_CASE("pipe pose: straight ahead", "[features][pipe_pose]") {
    // Stripe 1 at x = 550 mm, stripe 2 at x = 350 mm, pipe 75 mm wide centred on y = 0, 450 mm below.
    const auto r = compute_pipe_pose(pipe({mm(450), 0, mm(450)}, mm(200), 0, 0, mm(37)));
    REQUIRE(r.status == PipePoseStatus::Ok);
    CHECK(r.pose.x_mm_q16 == mm(450));
    CHECK(r.pose.y_mm_q16 == 0);
    CHECK(r.pose.z_mm_q16 == mm(450));
    CHECK(r.pose.heading_rad_q16 == 0);
}

TEST_CASE("pipe pose: lateral offset", "[features][pipe_pose]") {
    const auto r = compute_pipe_pose(pipe({mm(450), mm(25) + 32768, mm(450)}, mm(200), 0, 0, mm(37)));  // y = 25.5 mm
    REQUIRE(r.status == PipePoseStatus::Ok);
    CHECK(r.pose.x_mm_q16 == mm(450));
    CHECK(r.pose.y_mm_q16 == 1671168);  // 25.5 * 65536
    CHECK(r.pose.heading_rad_q16 == 0);
}

TEST_CASE("pipe pose: hand-computed asymmetric points", "[features][pipe_pose]") {
    // p1l (550,-40,450) p1r (550,38,452) p2l (350,-42,449) p2r (350,36,451) mm.
    // x = 1800/4 = 450, y = -8/4 = -2, z = 1802/4 = 450.5 mm.
    // phi = atan2((-40+38) - (-42+36), 1100 - 700) = atan2(4, 400) = 0.0099997 rad = 655.34 LSB.
    const BoundaryPoints3D p{{mm(550), mm(-40), mm(450)},
                             {mm(550), mm(38), mm(452)},
                             {mm(350), mm(-42), mm(449)},
                             {mm(350), mm(36), mm(451)}};
    const auto r = compute_pipe_pose(p);
    REQUIRE(r.status == PipePoseStatus::Ok);
    CHECK(r.pose.x_mm_q16 == mm(450));
    CHECK(r.pose.y_mm_q16 == mm(-2));
    CHECK(r.pose.z_mm_q16 == mm(450) + 32768);
    CHECK(r.pose.heading_rad_q16 == 655);
}

TEST_CASE("pipe pose: heading in every quadrant", "[features][pipe_pose]") {
    struct Case {
        std::int32_t dx_mm, dy_mm;
        std::int32_t heading_q16;  // round(atan2(dy, dx) * 2^16), hand-computed
    };
    const Case cases[] = {
        {200, 0, 0},                    // 0
        {100, 100, kQuarterPiQ16},      // 45 deg
        {200, 100, 30386},              // atan(0.5) = 0.4636476 rad = 30385.61 LSB
        {0, 100, kHalfPiQ16},           // 90 deg
        {-100, 100, 154416},            // 135 deg = 154415.56 LSB
        {-200, 100, 175502},            // pi - 0.4636476 = 175501.81 LSB
        {-200, 0, kPiQ16},              // 180 deg: +pi
        {-200, -100, -175502},          // third quadrant
        {-100, -100, -154416},          // -135 deg
        {0, -100, -kHalfPiQ16},         // -90 deg
        {200, -100, -30386},            // fourth quadrant
        {100, -100, -kQuarterPiQ16},    // -45 deg
        {-1000, 3, 205691},             // just below +pi: 205690.81 LSB
        {-1000, -3, -205691},           // just above -pi
    };
    for (const Case& c : cases) {
        INFO("dx=" << c.dx_mm << " dy=" << c.dy_mm);
        // Ends offset perpendicular to the pipe direction, as on a real pipe.
        const auto r = compute_pipe_pose(pipe({mm(300), mm(-20), mm(400)}, mm(c.dx_mm), mm(c.dy_mm), mm(-c.dy_mm) / 5,
                                              mm(c.dx_mm) / 5));
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.heading_rad_q16 == c.heading_q16);
        CHECK(r.pose.x_mm_q16 == mm(300));
        CHECK(r.pose.y_mm_q16 == mm(-20));
        CHECK(r.pose.z_mm_q16 == mm(400));
    }
    // 30 deg with a non-integer direction: d/2 = (100 cos 30, 100 sin 30) mm = (5675584, 3276800) LSB,
    // atan2(3276800, 5675584) = 34314.57 LSB.
    const auto r = compute_pipe_pose(pipe({mm(300), 0, mm(400)}, 2 * 5675584, 2 * 3276800, 0, mm(30)));
    REQUIRE(r.status == PipePoseStatus::Ok);
    CHECK(r.pose.heading_rad_q16 == 34315);
}

TEST_CASE("pipe pose: degenerate heading", "[features][pipe_pose]") {
    SECTION("both stripes' midpoints at the same x-y, different depth") {
        const BoundaryPoints3D p{{mm(100), mm(-40), mm(450)},
                                 {mm(100), mm(40), mm(450)},
                                 {mm(100), mm(-40), mm(500)},
                                 {mm(100), mm(40), mm(500)}};
        const auto r = compute_pipe_pose(p);
        CHECK(r.status == PipePoseStatus::DegenerateHeading);
        CHECK(r.pose.x_mm_q16 == mm(100));  // means are still filled in
        CHECK(r.pose.y_mm_q16 == 0);
        CHECK(r.pose.z_mm_q16 == mm(475));
        CHECK(r.pose.heading_rad_q16 == 0);
    }
    SECTION("crossed ends with coinciding midpoints") {
        const BoundaryPoints3D p{{0, mm(10), 0}, {mm(20), mm(-10), 0}, {mm(20), mm(10), 0}, {0, mm(-10), 0}};
        CHECK(compute_pipe_pose(p).status == PipePoseStatus::DegenerateHeading);
    }
    SECTION("all points at the origin") {
        CHECK(compute_pipe_pose(BoundaryPoints3D{}).status == PipePoseStatus::DegenerateHeading);
    }
    SECTION("one LSB apart is not degenerate") {
        const BoundaryPoints3D p{{1, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        const auto r = compute_pipe_pose(p);
        CHECK(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.heading_rad_q16 == 0);
        CHECK(r.pose.x_mm_q16 == 0);  // 1/4 LSB rounds to 0
    }
}

TEST_CASE("pipe pose: rounding of the means (ties away from zero)", "[features][pipe_pose]") {
    struct Case {
        std::int32_t a, b, c, d;
        std::int32_t mean;
    };
    const Case cases[] = {
        {-1, -1, -1, -3, -2},  // -6/4 = -1.5  -> -2
        {-1, -1, -1, -2, -1},  // -5/4 = -1.25 -> -1
        {-1, -1, -2, -3, -2},  // -7/4 = -1.75 -> -2
        {0, 0, 0, -2, -1},     // -0.5 -> -1
        {0, 0, 0, -1, 0},      // -0.25 -> 0
        {0, 0, 0, 2, 1},       // +0.5 -> 1
        {1, 1, 1, 3, 2},       // +1.5 -> 2
        {1, 1, 1, 2, 1},       // +1.25 -> 1
    };
    for (const Case& c : cases) {
        INFO(c.a << " " << c.b << " " << c.c << " " << c.d);
        // The values go into y and z; stripe 1 is 100 mm ahead in x so the heading stays defined.
        const BoundaryPoints3D p{{mm(100) + c.a, c.a, c.a}, {mm(100) + c.b, c.b, c.b}, {c.c, c.c, c.c}, {c.d, c.d, c.d}};
        const auto r = compute_pipe_pose(p);
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.z_mm_q16 == c.mean);
        CHECK(r.pose.y_mm_q16 == c.mean);
    }
}

TEST_CASE("pipe pose: edges of the coordinate range", "[features][pipe_pose]") {
    constexpr std::int32_t kMax = kMaxAbsCoordinateQ16;  // 2^29 - 1 = 8191.99998 mm
    static_assert(kMax == 536870911);

    SECTION("all four at +max and at -max: sums reach +-(2^31 - 4) without overflow") {
        const Point3Q16 hi{kMax, kMax, kMax};
        const auto r = compute_pipe_pose({hi, hi, hi, hi});
        CHECK(r.status == PipePoseStatus::DegenerateHeading);
        CHECK(r.pose.x_mm_q16 == kMax);
        CHECK(r.pose.y_mm_q16 == kMax);
        CHECK(r.pose.z_mm_q16 == kMax);
        const Point3Q16 lo{-kMax, -kMax, -kMax};
        const auto s = compute_pipe_pose({lo, lo, lo, lo});
        CHECK(s.pose.x_mm_q16 == -kMax);
        CHECK(s.pose.z_mm_q16 == -kMax);
    }
    SECTION("stripes at opposite corners: differences reach +-(2^31 - 4)") {
        const Point3Q16 hi{kMax, kMax, kMax};
        const Point3Q16 lo{-kMax, -kMax, -kMax};
        auto r = compute_pipe_pose({hi, hi, lo, lo});
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.heading_rad_q16 == kQuarterPiQ16);
        CHECK(r.pose.x_mm_q16 == 0);
        r = compute_pipe_pose({lo, lo, hi, hi});
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.heading_rad_q16 == -154416);  // -135 deg
        const Point3Q16 a{-kMax, kMax, 0};
        const Point3Q16 b{kMax, -kMax, 0};
        r = compute_pipe_pose({a, a, b, b});
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.heading_rad_q16 == 154416);  // +135 deg
    }
    SECTION("8191.99 mm is accepted") {
        const std::int32_t v = 536870257;  // round(8191.99 * 65536)
        const auto r = compute_pipe_pose({{v, -v, v}, {v, -v, v}, {v, -v, v}, {v - 1, -v, -v}});
        REQUIRE(r.status == PipePoseStatus::Ok);
        CHECK(r.pose.x_mm_q16 == 536870257);  // 536870256.75 -> nearest
        CHECK(r.pose.y_mm_q16 == -v);
        CHECK(r.pose.z_mm_q16 == 268435129);  // 2v/4 = 268435128.5 -> away from zero
    }
}

TEST_CASE("pipe pose: out-of-range coordinates are refused", "[features][pipe_pose]") {
    const std::int32_t bad_values[] = {std::int32_t{1} << 29, -(std::int32_t{1} << 29), INT32_MAX, INT32_MIN};
    for (int point = 0; point < 4; ++point) {
        for (int axis = 0; axis < 3; ++axis) {
            for (const std::int32_t bad : bad_values) {
                BoundaryPoints3D p = pipe({mm(450), 0, mm(450)}, mm(200), 0, 0, mm(37));
                Point3Q16* points[] = {&p.p1l, &p.p1r, &p.p2l, &p.p2r};
                std::int32_t* coords[] = {&points[point]->x, &points[point]->y, &points[point]->z};
                *coords[axis] = bad;
                INFO("point " << point << " axis " << axis << " value " << bad);
                const auto r = compute_pipe_pose(p);
                CHECK(r.status == PipePoseStatus::CoordinateOutOfRange);
                CHECK(r.pose.x_mm_q16 == 0);
                CHECK(r.pose.y_mm_q16 == 0);
                CHECK(r.pose.z_mm_q16 == 0);
                CHECK(r.pose.heading_rad_q16 == 0);
            }
        }
    }
}

TEST_CASE("pipe pose: describe", "[features][pipe_pose]") {
    using slv::features::describe;
    CHECK(std::string(describe(PipePoseStatus::Ok)) == "ok");
    CHECK(std::string(describe(PipePoseStatus::CoordinateOutOfRange)).find("8192") != std::string::npos);
    CHECK(std::string(describe(PipePoseStatus::DegenerateHeading)).find("heading") != std::string::npos);
    CHECK(describe(static_cast<PipePoseStatus>(200)) != nullptr);
}
