// The extraction core against frames of an independent physical model of the sensor
// (../shared/reference/frames), with settings derived from each frame's own calibration.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "reference_frame.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/evaluation/stripe_score.hpp"
#include "slv/stripe/extractor.hpp"

using namespace slv;

namespace {

struct Case {
    test::ReferenceFrame frame;
    stripe::ExtractionSettings settings;
};

Case load(const std::string& name) {
    Case c{test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + name), {}};
    calibration::SurveyGeometry survey;
    survey.working_distance_mm = c.frame.T_world_cam[2][3];  // camera height above the seabed, looking down
    const auto settings = calibration::derive_extraction_settings(c.frame.geometry, survey);
    REQUIRE(settings.has_value());
    c.settings = *settings;
    return c;
}

evaluation::StripeScore score(const stripe::StripeProfile& p, const std::vector<test::ReferenceGtPoint>& gt, int laser) {
    evaluation::ColumnTruth rows(image::kMaxWidth);
    for (const auto& g : gt) {
        const long u = std::lround(g.u);
        if (g.laser == laser && u >= 0 && u < image::kMaxWidth) {
            rows[static_cast<std::size_t>(u)].push_back(g.v);
        }
    }
    return evaluation::score_stripe(p, rows);
}

void check_accuracy(const std::string& name) {
    const Case c = load(name);
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    REQUIRE(extractor->configure(c.settings).ok);
    for (const bool clean : {true, false}) {
        const stripe::FrameResult& r = extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
        for (int laser = 1; laser <= 2; ++laser) {
            const evaluation::StripeScore s = score(r.stripes[static_cast<std::size_t>(laser - 1)], c.frame.ground_truth, laser);
            INFO(name << (clean ? " clean" : " noisy") << " laser " << laser << ": found " << s.found << "/"
                      << s.visible << ", far " << s.far << ", rms " << s.rms() << " px");
            CHECK(s.found >= 0.98 * s.visible);
            CHECK(s.far == 0);
            CHECK(s.rms() <= (clean ? 0.05 : 0.3));
        }
    }
}

}  // namespace

TEST_CASE("reference frames: >= 98 % of columns, none > 2 px off, RMS within bounds", "[reference][extraction]") {
    check_accuracy("pb_straight_pipe_parallel");
    check_accuracy("a_flat_seabed_450");
    check_accuracy("d_plate_700");
}

TEST_CASE("reference frames: the layout derived from each calibration matches the image", "[reference][layout]") {
    // The ground-truth row of a laser at the middle column (the stripes curve slightly).
    const auto middle_row = [](const Case& c, int laser) {
        for (const auto& g : c.frame.ground_truth) {
            if (g.laser == laser && std::lround(g.u) == 640) {  // seabed, or the 3 mm plate
                return g.v;
            }
        }
        return -1.0;
    };
    // Parallel mounting: both pipes above their seabed segments ("first and third", paper Fig. 4).
    Case c = load("pb_straight_pipe_parallel");
    REQUIRE(c.settings.layout.lasers[0].pipe_side == stripe::PipeSide::Above);
    REQUIRE(c.settings.layout.lasers[1].pipe_side == stripe::PipeSide::Above);
    // The pipe covers the middle column here: compare with the seabed rows at the image border.
    REQUIRE(std::abs(c.settings.layout.lasers[0].nominal_row - 670) <= 3);  // ground truth 669-671
    REQUIRE(std::abs(c.settings.layout.lasers[1].nominal_row - 351) <= 4);  // 348-354
    // Converging mounting: laser 1's pipe above, laser 2's below ("first and fourth").
    for (const char* name : {"a_flat_seabed_450", "d_plate_700"}) {
        c = load(name);
        INFO(name);
        REQUIRE(c.settings.layout.lasers[0].pipe_side == stripe::PipeSide::Above);
        REQUIRE(c.settings.layout.lasers[1].pipe_side == stripe::PipeSide::Below);
        REQUIRE(std::abs(c.settings.layout.lasers[0].nominal_row - middle_row(c, 1)) <= 1.5);
        REQUIRE(std::abs(c.settings.layout.lasers[1].nominal_row - middle_row(c, 2)) <= 1.5);
    }
}

TEST_CASE("straight pipe: both pipe segments and the four feature points are found", "[reference][features]") {
    const Case c = load("pb_straight_pipe_parallel");
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    REQUIRE(extractor->configure(c.settings).ok);
    for (const bool clean : {true, false}) {
        const stripe::FrameResult& r = extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
        REQUIRE(r.status == stripe::FrameStatus::FeaturesFound);
        const features::ImagePointQ8 points[4] = {r.boundary.p1l, r.boundary.p1r, r.boundary.p2l, r.boundary.p2r};
        for (int i = 0; i < 4; ++i) {
            const int laser = i < 2 ? 1 : 2;
            // The ground-truth pipe segment of this laser: its first or last column.
            double end_u = i % 2 == 0 ? 1e9 : -1e9;
            for (const auto& g : c.frame.ground_truth) {
                if (g.laser == laser && g.object_type == "pipe") {
                    end_u = i % 2 == 0 ? std::min(end_u, g.u) : std::max(end_u, g.u);
                }
            }
            const double u = points[i].u_q8 / 256.0;
            double v_true = 0.0;
            for (const auto& g : c.frame.ground_truth) {
                if (g.laser == laser && g.object_type == "pipe" && std::lround(g.u) == std::lround(u)) {
                    v_true = g.v;
                }
            }
            INFO("point " << i << (clean ? " clean" : " noisy") << ": u " << u << " (pipe end " << end_u << "), v "
                          << points[i].v_q8 / 256.0 << " (truth " << v_true << ")");
            // The faint last columns of a grazing pipe flank may be lost: the ends lie within 4 columns.
            CHECK(std::abs(u - end_u) <= 4.0);
            CHECK(std::abs(points[i].v_q8 / 256.0 - v_true) <= (clean ? 0.2 : 1.0));
        }
    }
}

TEST_CASE("flat seabed and plate: no pipe is reported where there is none", "[reference][features]") {
    for (const char* name : {"a_flat_seabed_450", "d_plate_700"}) {
        const Case c = load(name);
        auto extractor = std::make_unique<stripe::StripeExtractor>();
        REQUIRE(extractor->configure(c.settings).ok);
        const stripe::FrameResult& r = extractor->extract(c.frame.image.view());
        INFO(name << ": " << stripe::describe(r.status));
        REQUIRE(r.status == stripe::FrameStatus::PipeNotInView);
        for (const auto& stripe : r.stripes) {
            for (std::size_t u = 0; u < 1280; ++u) {
                REQUIRE(stripe.column_class[u] != stripe::ColumnClass::Pipe);
            }
        }
    }
}
