// Eq. 8 (image centroid) and eq. 7 (frame-to-frame feature verification).
#include "slv/features/feature_check.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

namespace {

using slv::features::BoundaryPoints;
using slv::features::FeatureCheck;
using slv::features::FeatureCheckSettings;
using slv::features::FeatureVerdict;
using slv::features::image_centroid;
using slv::features::ImagePointQ8;

constexpr std::int32_t px(std::int32_t pixels) { return pixels * 256; }

// Four boundary points whose centroid is exactly (u_q8, v_q8): a realistic spread around it.
BoundaryPoints around(std::int32_t u_q8, std::int32_t v_q8) {
    return {{u_q8 - px(60), v_q8 - px(150)}, {u_q8 + px(60), v_q8 - px(148)},
            {u_q8 - px(62), v_q8 + px(149)}, {u_q8 + px(62), v_q8 + px(149)}};
}

FeatureCheck configured(std::int32_t u_t_q8, std::int32_t v_t_q8) {
    FeatureCheck check;
    REQUIRE(check.configure({u_t_q8, v_t_q8}).ok);
    return check;
}

}  // namespace

TEST_CASE("image centroid (eq. 8)", "[features][feature_check]") {
    // Hand-computed: u = (400 + 880 + 390 + 890) / 4 = 640 px, v = (300 + 302 + 700 + 701) / 4 = 500.75 px.
    const BoundaryPoints p{{px(400), px(300)}, {px(880), px(302)}, {px(390), px(700)}, {px(890), px(701)}};
    const ImagePointQ8 c = image_centroid(p);
    CHECK(c.u_q8 == px(640));
    CHECK(c.v_q8 == px(500) + 192);

    SECTION("rounding to nearest, ties away from zero") {
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {2, 1}}).u_q8 == 1);   // 0.5 -> 1
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {2, 1}}).v_q8 == 0);   // 0.25 -> 0
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {3, 5}}).u_q8 == 1);   // 0.75 -> 1
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {3, 5}}).v_q8 == 1);   // 1.25 -> 1
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {-2, -6}}).u_q8 == -1);  // -0.5 -> -1
        CHECK(image_centroid({{0, 0}, {0, 0}, {0, 0}, {-2, -6}}).v_q8 == -2);  // -1.5 -> -2
    }
    SECTION("no overflow at the int32 extremes") {
        const ImagePointQ8 hi{INT32_MAX, INT32_MAX};
        const ImagePointQ8 lo{INT32_MIN, INT32_MIN};
        CHECK(image_centroid({hi, hi, hi, hi}).u_q8 == INT32_MAX);
        CHECK(image_centroid({lo, lo, lo, lo}).v_q8 == INT32_MIN);
        CHECK(image_centroid({hi, hi, lo, lo}).u_q8 == -1);  // -2/4 = -0.5 -> -1
    }
}

TEST_CASE("feature check: configure validates thresholds", "[features][feature_check]") {
    FeatureCheck check;
    CHECK(check.configure(slv::features::kDefaultFeatureCheckSettings).ok);
    CHECK(check.configure({1, 1}).ok);                                   // 1/256 px
    CHECK(check.configure({px(1280), px(1024)}).ok);                     // the whole image
    CHECK(check.settings().u_threshold_q8 == px(1280));

    struct Bad {
        FeatureCheckSettings settings;
        const char* field;
    };
    const Bad bad[] = {
        {{0, px(10)}, "u_threshold_q8"},
        {{-5, px(10)}, "u_threshold_q8"},
        {{px(1280) + 1, px(10)}, "u_threshold_q8"},
        {{INT32_MIN, px(10)}, "u_threshold_q8"},
        {{px(10), 0}, "v_threshold_q8"},
        {{px(10), -1}, "v_threshold_q8"},
        {{px(10), px(1024) + 1}, "v_threshold_q8"},
        {{px(10), INT32_MAX}, "v_threshold_q8"},
    };
    for (const Bad& b : bad) {
        INFO(b.settings.u_threshold_q8 << " " << b.settings.v_threshold_q8);
        const auto r = check.configure(b.settings);
        CHECK_FALSE(r.ok);
        REQUIRE(r.field != nullptr);
        CHECK(std::string(r.field) == b.field);
        REQUIRE(r.reason != nullptr);
        CHECK(std::string(r.reason).find("must be") != std::string::npos);
        // Refused settings leave the previous ones in force.
        CHECK(check.settings().u_threshold_q8 == px(1280));
        CHECK(check.settings().v_threshold_q8 == px(1024));
    }
}

TEST_CASE("feature check: first frame has no reference", "[features][feature_check]") {
    FeatureCheck check = configured(px(4), px(4));
    CHECK_FALSE(check.has_reference());
    const auto r = check.check(around(px(640), px(500)));
    CHECK(r.verdict == FeatureVerdict::NoReference);
    CHECK(r.centroid.u_q8 == px(640));
    CHECK(r.centroid.v_q8 == px(500));
    CHECK(r.du_q8 == 0);
    CHECK(r.dv_q8 == 0);
    CHECK(check.has_reference());
}

TEST_CASE("feature check: thresholds are strict (eq. 7 uses <)", "[features][feature_check]") {
    const std::int32_t u_t = px(3);      // 3 px
    const std::int32_t v_t = px(2) + 1;  // 2 + 1/256 px
    const std::int32_t u0 = px(640);
    const std::int32_t v0 = px(500);
    struct Case {
        std::int32_t du, dv;
        FeatureVerdict verdict;
    };
    const Case cases[] = {
        {0, 0, FeatureVerdict::Accepted},
        {u_t - 1, 0, FeatureVerdict::Accepted},
        {u_t, 0, FeatureVerdict::Rejected},  // exactly at the threshold
        {-(u_t - 1), 0, FeatureVerdict::Accepted},
        {-u_t, 0, FeatureVerdict::Rejected},
        {0, v_t - 1, FeatureVerdict::Accepted},
        {0, v_t, FeatureVerdict::Rejected},
        {0, -(v_t - 1), FeatureVerdict::Accepted},
        {0, -v_t, FeatureVerdict::Rejected},
        {u_t - 1, -(v_t - 1), FeatureVerdict::Accepted},  // both just inside
        {u_t - 1, v_t, FeatureVerdict::Rejected},         // either one is enough to reject
        {u_t, v_t - 1, FeatureVerdict::Rejected},
    };
    for (const Case& c : cases) {
        INFO("du=" << c.du << " dv=" << c.dv);
        FeatureCheck check = configured(u_t, v_t);
        REQUIRE(check.check(around(u0, v0)).verdict == FeatureVerdict::NoReference);
        const auto r = check.check(around(u0 + c.du, v0 + c.dv));
        CHECK(r.verdict == c.verdict);
        CHECK(r.du_q8 == c.du);
        CHECK(r.dv_q8 == c.dv);
        CHECK(r.centroid.u_q8 == u0 + c.du);
        CHECK(r.centroid.v_q8 == v0 + c.dv);
    }
}

TEST_CASE("feature check: t-1 is the previous measurement, accepted or not", "[features][feature_check]") {
    FeatureCheck check = configured(px(5), px(5));

    SECTION("a lasting jump (pipe bend) is re-acquired after one consistent pair") {
        CHECK(check.check(around(px(600), px(500))).verdict == FeatureVerdict::NoReference);
        CHECK(check.check(around(px(602), px(501))).verdict == FeatureVerdict::Accepted);
        CHECK(check.check(around(px(604), px(501))).verdict == FeatureVerdict::Accepted);
        auto r = check.check(around(px(700), px(510)));  // the pipe's image moves by 96 px
        CHECK(r.verdict == FeatureVerdict::Rejected);
        CHECK(r.du_q8 == px(96));
        CHECK(r.dv_q8 == px(9));
        r = check.check(around(px(703), px(511)));  // consistent with the new position
        CHECK(r.verdict == FeatureVerdict::Accepted);
        CHECK(r.du_q8 == px(3));
        CHECK(check.check(around(px(706), px(512))).verdict == FeatureVerdict::Accepted);
    }
    SECTION("a single outlier costs two frames, then tracking resumes") {
        CHECK(check.check(around(px(600), px(500))).verdict == FeatureVerdict::NoReference);
        CHECK(check.check(around(px(601), px(500))).verdict == FeatureVerdict::Accepted);
        auto r = check.check(around(px(900), px(300)));
        CHECK(r.verdict == FeatureVerdict::Rejected);
        r = check.check(around(px(602), px(500)));  // back: a jump relative to the outlier
        CHECK(r.verdict == FeatureVerdict::Rejected);
        CHECK(r.du_q8 == -px(298));
        CHECK(r.dv_q8 == px(200));
        CHECK(check.check(around(px(603), px(500))).verdict == FeatureVerdict::Accepted);
    }
    SECTION("slow drift is always accepted") {
        CHECK(check.check(around(px(100), px(100))).verdict == FeatureVerdict::NoReference);
        for (int i = 1; i <= 200; ++i) {
            const auto r = check.check(around(px(100) + i * px(4), px(100) + i * px(2)));
            REQUIRE(r.verdict == FeatureVerdict::Accepted);
        }
    }
}

TEST_CASE("feature check: missing frames and reset clear the reference", "[features][feature_check]") {
    FeatureCheck check = configured(px(5), px(5));
    CHECK(check.check(around(px(600), px(500))).verdict == FeatureVerdict::NoReference);
    CHECK(check.check(around(px(601), px(500))).verdict == FeatureVerdict::Accepted);

    SECTION("mark_missing") {
        check.mark_missing();
        CHECK_FALSE(check.has_reference());
        // Even a far-away centroid is not judged against the frame before the gap.
        auto r = check.check(around(px(900), px(100)));
        CHECK(r.verdict == FeatureVerdict::NoReference);
        CHECK(r.du_q8 == 0);
        CHECK(r.dv_q8 == 0);
        CHECK(check.check(around(px(901), px(100))).verdict == FeatureVerdict::Accepted);
        // Several missing frames in a row behave like one.
        check.mark_missing();
        check.mark_missing();
        CHECK(check.check(around(px(901), px(100))).verdict == FeatureVerdict::NoReference);
    }
    SECTION("reset keeps the settings") {
        check.reset();
        CHECK_FALSE(check.has_reference());
        CHECK(check.settings().u_threshold_q8 == px(5));
        CHECK(check.check(around(px(601), px(500))).verdict == FeatureVerdict::NoReference);
        CHECK(check.check(around(px(606), px(500))).verdict == FeatureVerdict::Rejected);  // |5 px| is not < 5 px
    }
    SECTION("reconfiguring keeps the reference") {
        REQUIRE(check.configure({px(1), px(1)}).ok);
        CHECK(check.has_reference());
        CHECK(check.check(around(px(603), px(500))).verdict == FeatureVerdict::Rejected);  // 2 px >= 1 px
    }
}

TEST_CASE("feature check: deltas saturate, verdict uses the exact difference", "[features][feature_check]") {
    FeatureCheck check = configured(px(1280), px(1024));
    const ImagePointQ8 lo{INT32_MIN, INT32_MIN};
    const ImagePointQ8 hi{INT32_MAX, INT32_MAX};
    CHECK(check.check({lo, lo, lo, lo}).verdict == FeatureVerdict::NoReference);
    auto r = check.check({hi, hi, hi, hi});
    CHECK(r.verdict == FeatureVerdict::Rejected);
    CHECK(r.du_q8 == INT32_MAX);
    CHECK(r.dv_q8 == INT32_MAX);
    r = check.check({lo, lo, lo, lo});
    CHECK(r.verdict == FeatureVerdict::Rejected);
    CHECK(r.du_q8 == INT32_MIN);
}
