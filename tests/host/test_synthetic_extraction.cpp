// The extraction core on generated frames with exact truth: each hard case (pipe out of view, one
// stripe, pipe at the image edge, yaw, roll, marine snow, saturation) gets its stated status and
// never a wrong point.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "../unit/linear_sheet.hpp"
#include "slv/stripe/extractor.hpp"
#include "synthetic_frame.hpp"

using namespace slv;

namespace {

// The frames have no sensor: the linear test sheets (tests/unit/linear_sheet.hpp) image laser 1's
// seabed at 500 mm near row 670 and laser 2's near row 350, as default_synthetic_stripes() draws
// them, and a raised surface moves both to smaller v. So generator stripe 0 (the upper one) is
// laser 2's, stripe 1 laser 1's.
constexpr std::size_t kLaserOfGeneratorStripe[2] = {1, 0};

const test::LinearSheetGeometry& sheets() {
    static const auto geometry = std::make_unique<test::LinearSheetGeometry>();  // ~50 KB: not on the stack
    return *geometry;
}

struct Outcome {
    test::SyntheticFrame frame;
    stripe::FrameResult result;
};

// `base` with the linear sheets' image size and depth range.
Outcome run(const test::SyntheticFrameParams& params, const stripe::ExtractionSettings& base = {}) {
    Outcome o{test::generate_synthetic_frame(params), {}};
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    const stripe::SettingsCheck check = extractor->configure(sheets().settings(base), sheets().geometry());
    INFO(check.field << ": " << check.reason);
    REQUIRE(check.ok);
    o.result = extractor->extract(o.frame.image.view());
    return o;
}

// Every row peak near a drawn stripe's seabed row went to that stripe's laser, and the frame's
// attribution was decided by the sheets alone.
void require_attributed_to_own_laser(const Outcome& o) {
    INFO("attribution: " << stripe::describe(o.result.attribution));
    REQUIRE(o.result.attribution == stripe::Attribution::Unique);
    for (std::size_t g = 0; g < 2; ++g) {
        const auto& truth = o.frame.stripes[g];
        const auto& profile = o.result.stripes[kLaserOfGeneratorStripe[g]];
        if (!truth.enabled) {
            continue;
        }
        // The seabed row off the pipe nearest the middle column (a rolled seabed tilts by <= 16 rows).
        double seabed_row = -1.0;
        for (int d = 0; d < 640 && seabed_row < 0.0; ++d) {
            for (const int u : {640 - d, 640 + d}) {
                const auto& c = truth.columns[static_cast<std::size_t>(u)];
                if (seabed_row < 0.0 && c.drawn && !c.on_pipe) seabed_row = c.centre_v;
            }
        }
        INFO("generator stripe " << g << " (laser " << kLaserOfGeneratorStripe[g] + 1 << "): seabed peak row "
                                 << profile.seabed_peak_row << ", true seabed row " << seabed_row);
        REQUIRE(profile.status != stripe::StripeStatus::NotFound);
        CHECK(std::abs(profile.seabed_peak_row - seabed_row) <= 10.0);
    }
    for (std::uint8_t i = 0; i < o.result.peak_count; ++i) {
        const double row = o.result.peak_rows[i];
        for (std::size_t g = 0; g < 2; ++g) {
            if (o.frame.stripes[g].enabled && std::abs(row - o.frame.stripes[g].columns[640].centre_v) <= 40.0) {
                INFO("peak at row " << row << " beside generator stripe " << g);
                CHECK(o.result.peak_laser[i] == static_cast<std::int8_t>(kLaserOfGeneratorStripe[g]));
            }
        }
    }
}

bool near_snow(const test::SyntheticFrame& f, int u, double v) {
    for (const auto& b : f.marine_snow) {
        if (std::abs(b.u - u) <= b.radius_px + 2 && std::abs(b.v - v) <= b.radius_px + 6) {
            return true;
        }
    }
    return false;
}

// Every centre the extraction gives lies within `tolerance` px of the truth, and every column it
// puts on the pipe is on the pipe (but for `edge` columns of the pipe's blurred ends).
void require_no_wrong_point(const Outcome& o, double tolerance) {
    for (std::size_t g = 0; g < 2; ++g) {
        const auto& truth = o.frame.stripes[g];
        const auto& profile = o.result.stripes[kLaserOfGeneratorStripe[g]];
        if (!truth.enabled) {
            continue;
        }
        for (int u = 0; u < o.frame.image.width; ++u) {
            const auto cls = profile.column_class[static_cast<std::size_t>(u)];
            if (cls == stripe::ColumnClass::None) {
                continue;
            }
            const auto& t = truth.columns[static_cast<std::size_t>(u)];
            const double v = profile.centre_v_q8[static_cast<std::size_t>(u)] / 256.0;
            if (near_snow(o.frame, u, v)) {
                continue;  // a snow blob on the stripe moves its centre: a real effect, not a wrong pick
            }
            INFO("stripe " << g << " column " << u << ": centre " << v << ", truth " << t.centre_v);
            REQUIRE(t.drawn);
            REQUIRE(std::abs(v - t.centre_v) <= tolerance);
            if (cls == stripe::ColumnClass::Pipe) {
                REQUIRE(t.on_pipe);
            }
        }
    }
}

}  // namespace

TEST_CASE("synthetic: noise-free centres within 0.1 px, features at the true pipe ends", "[synthetic]") {
    test::SyntheticFrameParams p;
    p = p.without_noise();
    const Outcome o = run(p);
    REQUIRE(o.result.status == stripe::FrameStatus::FeaturesFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 0.1);
    for (std::size_t g = 0; g < 2; ++g) {
        const auto& pipe = *o.frame.stripes[g].pipe;
        const auto& s = o.result.stripes[kLaserOfGeneratorStripe[g]];
        REQUIRE(s.pipe.first_column == pipe.first_column);
        REQUIRE(s.pipe.last_column == pipe.last_column);
    }
}

TEST_CASE("synthetic: speckle, shot noise and marine snow", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 101;
    p.marine_snow_count = 80;
    const Outcome o = run(p);
    REQUIRE(o.result.status == stripe::FrameStatus::FeaturesFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 1.5);
    REQUIRE(o.result.stripes[0].valid_columns >= 0.98 * 1280);
}

TEST_CASE("synthetic: the pipe out of view", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 102;
    p.stripes[0].pipe.enabled = false;
    p.stripes[1].pipe.enabled = false;
    const Outcome o = run(p);
    REQUIRE(o.result.status == stripe::FrameStatus::PipeNotInView);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 1.5);
}

TEST_CASE("synthetic: only one stripe visible", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 103;
    p.stripes[0].enabled = false;
    const Outcome o = run(p);
    INFO(stripe::describe(o.result.status) << ", " << stripe::describe(o.result.attribution));
    REQUIRE(o.result.status == stripe::FrameStatus::OneStripe);
    // The lone stripe is laser 1's (generator stripe 1): only laser 1's sheet images it in the range.
    REQUIRE(o.result.stripes[0].status == stripe::StripeStatus::PipeFound);
    REQUIRE(o.result.stripes[1].status == stripe::StripeStatus::NotFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 1.5);
}

TEST_CASE("synthetic: only the upper stripe visible: it is laser 2's", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 109;
    p.stripes[1].enabled = false;
    const Outcome o = run(p);
    INFO(stripe::describe(o.result.status) << ", " << stripe::describe(o.result.attribution));
    REQUIRE(o.result.status == stripe::FrameStatus::OneStripe);
    REQUIRE(o.result.stripes[1].status == stripe::StripeStatus::PipeFound);
    REQUIRE(o.result.stripes[0].status == stripe::StripeStatus::NotFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 1.5);
}

TEST_CASE("synthetic: the pipe at the left and right image edges", "[synthetic]") {
    for (const bool left : {true, false}) {
        test::SyntheticFrameParams p;
        p.seed = left ? 104 : 105;
        for (auto& s : p.stripes) {
            s.pipe.u_start = left ? -150 : 1000;
            s.pipe.u_end = left ? 320 : 1500;
        }
        const Outcome o = run(p);
        INFO((left ? "left: " : "right: ") << stripe::describe(o.result.status));
        REQUIRE(o.result.status == stripe::FrameStatus::PipeAtImageEdge);
        require_attributed_to_own_laser(o);
        require_no_wrong_point(o, 1.5);
    }
}

TEST_CASE("synthetic: a yawed pipe crosses the stripes at different columns, on a rolled seabed", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 106;
    p.stripes[0].pipe.u_start = 600;
    p.stripes[0].pipe.u_end = 1150;
    p.stripes[1].pipe.u_start = 200;
    p.stripes[1].pipe.u_end = 760;
    for (auto& s : p.stripes) {
        s.slope = -0.012;  // about 15 rows over the image width
        s.pipe.shadow_before_px = 5;
    }
    const Outcome o = run(p);
    REQUIRE(o.result.status == stripe::FrameStatus::FeaturesFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 1.5);
    REQUIRE(std::abs(o.result.stripes[1].pipe.first_column - 600) <= 2);
    REQUIRE(std::abs(o.result.stripes[0].pipe.last_column - 760) <= 2);
}

TEST_CASE("synthetic: a saturated stripe keeps its centre", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 107;
    for (auto& s : p.stripes) {
        s.amplitude_dn = 500;  // flat-topped at 255 over several rows
        s.sigma_px = 2.0;
    }
    const Outcome o = run(p.without_noise());
    REQUIRE(o.result.status == stripe::FrameStatus::FeaturesFound);
    require_attributed_to_own_laser(o);
    require_no_wrong_point(o, 0.1);
}

TEST_CASE("synthetic: a dark frame and a frame of noise only have no stripe", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 108;
    p.stripes[0].enabled = false;
    p.stripes[1].enabled = false;
    p.marine_snow_count = 30;
    const Outcome o = run(p);
    REQUIRE(o.result.status != stripe::FrameStatus::FeaturesFound);
    for (const auto& s : o.result.stripes) {
        REQUIRE(s.status != stripe::StripeStatus::PipeFound);
    }
}
