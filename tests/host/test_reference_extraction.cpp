// The extraction core against frames of an independent physical model of the sensor
// (../shared/reference/frames), set up from each frame's own calibration alone (no working
// distance: the extraction attributes the stripes to the lasers by the calibration's sheets).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "reference_frame.hpp"
#include "slv/evaluation/stripe_score.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/stripe/sheet_geometry.hpp"

using namespace slv;

namespace {

struct Case {
    test::ReferenceFrame frame;
    std::unique_ptr<extraction::SensorExtractor> extractor;  // from the frame's calibration only
};

Case load(const std::string& name) {
    Case c{test::load_reference_frame(std::string(SLV_REFERENCE_DIR) + "/frames/" + name), nullptr};
    REQUIRE_NOTHROW(c.extractor = std::make_unique<extraction::SensorExtractor>(c.frame.geometry));
    return c;
}

evaluation::ColumnTruth truth_rows(const std::vector<test::ReferenceGtPoint>& gt, int laser) {
    evaluation::ColumnTruth rows(image::kMaxWidth);
    for (const auto& g : gt) {
        const long u = std::lround(g.u);
        if (g.laser == laser && u >= 0 && u < image::kMaxWidth) {
            rows[static_cast<std::size_t>(u)].push_back(g.v);
        }
    }
    return rows;
}

evaluation::StripeScore score(const stripe::StripeProfile& p, const std::vector<test::ReferenceGtPoint>& gt, int laser) {
    return evaluation::score_stripe(p, truth_rows(gt, laser), truth_rows(gt, 3 - laser));
}

void check_accuracy(const std::string& name) {
    Case c = load(name);
    for (const bool clean : {true, false}) {
        const stripe::FrameResult& r = c.extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
        INFO(name << (clean ? " clean" : " noisy") << ": " << stripe::describe(r.status) << ", attribution "
                  << stripe::describe(r.attribution));
        CHECK(r.attribution == stripe::Attribution::Unique);
        for (int laser = 1; laser <= 2; ++laser) {
            const stripe::StripeProfile& p = r.stripes[static_cast<std::size_t>(laser - 1)];
            const evaluation::StripeScore s = score(p, c.frame.ground_truth, laser);
            INFO("laser " << laser << ": found " << s.found << "/" << s.visible << ", far " << s.far << ", on the other "
                          << "laser's sheet " << s.wrong_sheet << ", rms " << s.rms() << " px; dropped: "
                          << p.columns_off_sheet << " centres off the sheet, " << int{p.pieces_behind_seabed}
                          << " pieces behind the seabed");
            CHECK(s.found >= 0.98 * s.visible);
            CHECK(s.far == 0);
            CHECK(s.wrong_sheet == 0);
            CHECK(s.rms() <= (clean ? 0.05 : 0.3));
        }
    }
}

// The ground-truth row of a laser at the middle column (the stripes curve slightly).
double middle_row(const Case& c, int laser) {
    for (const auto& g : c.frame.ground_truth) {
        if (g.laser == laser && std::lround(g.u) == 640) {  // seabed, or the 3 mm plate
            return g.v;
        }
    }
    return -1.0;
}

// The rows the ground truth puts a laser's stripe at off the pipe (seabed, plate): it curves slightly.
struct RowRange {
    double top = 1e9;
    double bottom = -1e9;
};
RowRange seabed_rows(const Case& c, int laser) {
    RowRange r;
    for (const auto& g : c.frame.ground_truth) {
        if (g.laser == laser && g.object_type != "pipe") {
            r.top = std::min(r.top, g.v);
            r.bottom = std::max(r.bottom, g.v);
        }
    }
    return r;
}

}  // namespace

TEST_CASE("reference frames: >= 98 % of columns, none > 2 px off, RMS within bounds", "[reference][extraction]") {
    check_accuracy("pb_straight_pipe_parallel");
    check_accuracy("a_flat_seabed_450");
    check_accuracy("d_plate_700");
}

TEST_CASE("reference frames: each calibration's sheet tables image the true stripes at their true depth",
          "[reference][layout]") {
    for (const char* name : {"pb_straight_pipe_parallel", "a_flat_seabed_450", "d_plate_700"}) {
        const Case c = load(name);
        const stripe::SheetGeometry geometry = c.extractor->setup().geometry();
        const stripe::ExtractionSettings& settings = c.extractor->settings();
        INFO(name << ": depth range " << settings.min_depth_mm << ".." << settings.max_depth_mm << " mm");
        // The true seabed (camera height) lies inside the derived range: a frame like this one is seen.
        CHECK(c.frame.T_world_cam[2][3] > settings.min_depth_mm);
        CHECK(c.frame.T_world_cam[2][3] < settings.max_depth_mm);
        for (int laser = 1; laser <= 2; ++laser) {
            int points = 0, on_sheet = 0, wrong_depth = 0;
            double worst = 0.0;
            for (const auto& g : c.frame.ground_truth) {
                if (g.laser != laser) continue;
                ++points;
                const std::int32_t z = stripe::sheet_depth_mm(geometry, settings, laser - 1,
                                                              static_cast<std::int32_t>(std::lround(g.u * 256.0)),
                                                              static_cast<std::int32_t>(std::lround(g.v * 256.0)));
                if (z < 0) continue;
                ++on_sheet;
                const double error = std::abs(z - g.p_cam_mm[2]);
                worst = std::max(worst, error);
                wrong_depth += error > 1.0 ? 1 : 0;  // whole mm, rounded, of a table good to 0.04 mm
            }
            INFO("laser " << laser << ": " << on_sheet << " of " << points << " true centres on its sheet, worst depth "
                          << worst << " mm");
            CHECK(points > 1000);
            CHECK(on_sheet >= 0.98 * points);
            CHECK(wrong_depth == 0);
        }
    }
}

TEST_CASE("reference frames: the row peaks are attributed to the laser whose stripe they are", "[reference][layout]") {
    // Which way a raised surface moves each laser's stripe on its sheet: nearer at smaller v (up)
    // or at larger v (down), read at the middle column 40 rows either side of the seabed stripe.
    const auto nearer_above = [](const Case& c, int laser, double seabed_row) {
        const stripe::SheetGeometry geometry = c.extractor->setup().geometry();
        const auto z = [&](double v) {
            return stripe::sheet_depth_mm(geometry, c.extractor->settings(), laser - 1, 640 << 8,
                                          static_cast<std::int32_t>(std::lround(v * 256.0)));
        };
        const std::int32_t up = z(seabed_row - 40.0), down = z(seabed_row + 40.0), at = z(seabed_row);
        INFO("laser " << laser << ": depth " << up << " mm 40 rows up, " << at << " at the seabed row, " << down
                      << " 40 rows down");
        REQUIRE(at > 0);
        REQUIRE((up > 0 || down > 0));
        return up > 0 && up < at;
    };
    // Each laser's seabed peak lies on that laser's true stripe rows (within a row), its region holds them.
    const auto check_attribution = [](const Case& c, const stripe::FrameResult& r) {
        INFO(c.frame.case_name << ": " << stripe::describe(r.status) << ", " << stripe::describe(r.attribution));
        REQUIRE(r.attribution == stripe::Attribution::Unique);
        CHECK(r.unattributed_peaks == 0);
        CHECK(r.contested_peaks == 0);
        for (int laser = 1; laser <= 2; ++laser) {
            const stripe::StripeProfile& s = r.stripes[static_cast<std::size_t>(laser - 1)];
            const RowRange truth = seabed_rows(c, laser);
            INFO("laser " << laser << ": seabed peak row " << s.seabed_peak_row << " (truth " << truth.top << "-"
                          << truth.bottom << "), region " << s.region_top << "-" << s.region_bottom << ", seabed depth "
                          << s.seabed_peak_depth_mm << " mm");
            REQUIRE(s.status != stripe::StripeStatus::NotFound);
            CHECK(s.seabed_peak_row >= truth.top - 1.0);
            CHECK(s.seabed_peak_row <= truth.bottom + 1.0);
            CHECK(s.region_top <= truth.top);
            CHECK(s.region_bottom >= truth.bottom);
        }
        // Every peak given to a laser lies inside that laser's region, and never inside the other's.
        for (std::uint8_t i = 0; i < r.peak_count; ++i) {
            INFO("peak " << int{i} << " at row " << r.peak_rows[i] << ": laser " << r.peak_laser[i] + 1);
            REQUIRE(r.peak_laser[i] >= 0);
            const stripe::StripeProfile& own = r.stripes[static_cast<std::size_t>(r.peak_laser[i])];
            const stripe::StripeProfile& other = r.stripes[static_cast<std::size_t>(1 - r.peak_laser[i])];
            CHECK(r.peak_rows[i] >= own.region_top);
            CHECK(r.peak_rows[i] <= own.region_bottom);
            CHECK((r.peak_rows[i] < other.region_top || r.peak_rows[i] > other.region_bottom));
        }
    };

    // Parallel mounting: both pipes above their seabed segments ("first and third", paper Fig. 4).
    {
        const Case c = load("pb_straight_pipe_parallel");
        CHECK(nearer_above(c, 1, seabed_rows(c, 1).bottom));  // seabed rows 669-671
        CHECK(nearer_above(c, 2, seabed_rows(c, 2).bottom));  // 348-354
        for (const bool clean : {true, false}) {
            const stripe::FrameResult& r = c.extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
            check_attribution(c, r);
            for (int laser = 1; laser <= 2; ++laser) {
                const stripe::StripeProfile& s = r.stripes[static_cast<std::size_t>(laser - 1)];
                INFO("laser " << laser << (clean ? " clean" : " noisy") << ": pipe peak row " << s.pipe_peak_row
                              << ", seabed peak row " << s.seabed_peak_row);
                REQUIRE(s.has_pipe_peak);
                CHECK(s.pipe_peak_row < s.seabed_peak_row);
            }
            // The upper stripe is laser 2's, the lower laser 1's.
            CHECK(r.stripes[1].region_bottom < r.stripes[0].region_top);
        }
    }
    // Converging mounting: a raised surface moves laser 1's stripe up and laser 2's down ("first
    // and fourth"); laser 1's stripe is the upper one.
    for (const char* name : {"a_flat_seabed_450", "d_plate_700"}) {
        const Case c = load(name);
        INFO(name);
        CHECK(nearer_above(c, 1, middle_row(c, 1)));
        CHECK_FALSE(nearer_above(c, 2, middle_row(c, 2)));
        for (const bool clean : {true, false}) {
            const stripe::FrameResult& r = c.extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
            check_attribution(c, r);
            CHECK(r.stripes[0].region_bottom < r.stripes[1].region_top);
            for (const auto& s : r.stripes) {
                CHECK(std::abs(s.seabed_peak_depth_mm - c.frame.T_world_cam[2][3]) <= 10.0);
            }
        }
    }
}

TEST_CASE("straight pipe: both pipe segments and the four feature points are found", "[reference][features]") {
    Case c = load("pb_straight_pipe_parallel");
    for (const bool clean : {true, false}) {
        const stripe::FrameResult& r = c.extractor->extract((clean ? c.frame.image_clean : c.frame.image).view());
        INFO((clean ? "clean: " : "noisy: ") << stripe::describe(r.status));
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
            // The walk to the silhouette ends (pipe_ends.hpp) takes the faint last columns of the
            // grazing flank: the ends lie within a column of the truth.
            CHECK(std::abs(u - end_u) <= 1.0);
            // At the silhouette column the flank drops 2-3 rows a column and the column's pixels see
            // only the part of it inside the silhouette: the centre lies a fraction of a column
            // inside along the curve, 0.28 (laser 1) / 0.58-0.63 px (laser 2) off the truth at the
            // column's middle on the clean frame, up to 1.23 px on the noisy one (was 0.2 / 1.0
            // while the ends lay 2-3 columns inside, on brighter columns).
            CHECK(std::abs(points[i].v_q8 / 256.0 - v_true) <= (clean ? 0.75 : 1.5));
        }
    }
}

TEST_CASE("flat seabed and plate: no pipe is reported where there is none", "[reference][features]") {
    for (const char* name : {"a_flat_seabed_450", "d_plate_700"}) {
        Case c = load(name);
        const stripe::FrameResult& r = c.extractor->extract(c.frame.image.view());
        INFO(name << ": " << stripe::describe(r.status));
        REQUIRE(r.status == stripe::FrameStatus::PipeNotInView);
        for (const auto& stripe : r.stripes) {
            for (std::size_t u = 0; u < 1280; ++u) {
                REQUIRE(stripe.column_class[u] != stripe::ColumnClass::Pipe);
            }
        }
    }
}
