// The extraction core on generated frames with exact truth: each hard case (pipe out of view, one
// stripe, pipe at the image edge, yaw, roll, marine snow, saturation) gets its stated status and
// never a wrong point.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "slv/stripe/extractor.hpp"
#include "synthetic_frame.hpp"

using namespace slv;

namespace {

// Generator stripe 0 is the upper one: laser 2 in the default layout; stripe 1 is laser 1.
constexpr std::size_t kLaserOfGeneratorStripe[2] = {1, 0};

struct Outcome {
    test::SyntheticFrame frame;
    stripe::FrameResult result;
};

Outcome run(const test::SyntheticFrameParams& params, const stripe::ExtractionSettings& settings = {}) {
    Outcome o{test::generate_synthetic_frame(params), {}};
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    REQUIRE(extractor->configure(settings).ok);
    o.result = extractor->extract(o.frame.image.view());
    return o;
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
    require_no_wrong_point(o, 1.5);
}

TEST_CASE("synthetic: only one stripe visible", "[synthetic]") {
    test::SyntheticFrameParams p;
    p.seed = 103;
    p.stripes[0].enabled = false;
    const Outcome o = run(p);
    REQUIRE(o.result.status == stripe::FrameStatus::OneStripe);
    REQUIRE(o.result.stripes[0].status == stripe::StripeStatus::PipeFound);  // laser 1 (generator stripe 1)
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
        REQUIRE(o.result.status == stripe::FrameStatus::PipeAtImageEdge);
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
