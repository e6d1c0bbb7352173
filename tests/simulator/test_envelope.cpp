// The envelope sweeps (host-tools/envelope, slv-envelope): a reduced sweep over both mountings and
// every sweep that must hold the product's bounds ("[envelope]": slv_simulator_tests "[envelope]";
// it fails until the extraction meets them), and the scoring itself on hand-made inputs ("[sim]").
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/envelope/frame_score.hpp"
#include "slv/envelope/mounting.hpp"
#include "slv/envelope/report.hpp"
#include "slv/envelope/runner.hpp"
#include "slv/envelope/summary.hpp"
#include "slv/envelope/sweeps.hpp"
#include "slv/envelope/truth.hpp"

using namespace slv;
using namespace slv::envelope;

namespace {

// The product's bounds on the envelope (issue: features in at least 99 % of the frames where the
// truth says both ends of the pipe are in view on both stripes, none where it cannot be seen, no
// centre on the wrong sheet, clean centres within 0.02 px RMS, boundary points within one column).
// The noisy centres' target (0.15 px RMS) is reported by slv-envelope, not held here.
struct EnvelopeBounds {
    double min_features_found_rate = 0.99;  // on expected frames, clean and noisy images
    int max_false_features = 0;             // on not-visible frames
    int max_wrong_sheet_centres = 0;
    double max_clean_centre_rms_px = 0.02;
    double min_boundary_within_1_column = 0.95;  // of the boundary points of expected frames with features
};
constexpr EnvelopeBounds kBounds{};

// The reduced sweep: every sweep of slv-envelope for both mountings, two frames (the ends of its
// grid) for the main ones, one (its middle) for the rest: 22 frames a mounting, 44 in all, about
// 4 s in a release build and 35 s under AddressSanitizer (host-asan, -O1) on two idle cores.
struct ReducedSweep {
    const char* name;
    int frames;
};
constexpr ReducedSweep kReducedSweeps[] = {
    {"altitude", 2},  {"yaw", 2},    {"lateral", 2},         {"diameter", 2},      {"free-span", 2},
    {"rising-leg", 1}, {"roll", 2},  {"pitch", 1},           {"slope", 1},         {"bend-horizontal", 1},
    {"bend-vertical", 1}, {"burial", 1}, {"turbid", 1},      {"marine-snow", 1},   {"no-pipe", 2},
};

const std::filesystem::path kConvergingFile =
    std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "sdk" / "data" / "converging-calibration.json";
const std::filesystem::path kConvergingReference =
    std::filesystem::path(SLV_REFERENCE_DIR) / "frames" / "a_flat_seabed_450" / "frame_0000.json";

std::vector<Sweep> sweeps_of(const std::vector<ReducedSweep>& chosen) {
    std::vector<Sweep> sweeps;
    for (const ReducedSweep& r : chosen) {
        const SweepDefinition* d = find_sweep(r.name);
        REQUIRE(d != nullptr);
        SweepOptions options;
        options.frames_per_sweep = r.frames;
        for (const Mounting m : all_mountings()) sweeps.push_back(build_sweep(*d, m, options));
    }
    return sweeps;
}

void check_image_bounds(const SweepSummary& all, const ImageSummary& image, const char* name) {
    INFO(describe(all.mounting) << " mounting, " << name << " images");
    CHECK(all.found_rate(image) >= kBounds.min_features_found_rate);
    CHECK(image.false_features <= kBounds.max_false_features);
    CHECK(image.wrong_sheet <= kBounds.max_wrong_sheet_centres);
    CHECK(image.boundary_within_1_fraction() >= kBounds.min_boundary_within_1_column);
}

// --- hand-made inputs for the scoring ---

constexpr int kWidth = 1280;
constexpr int kHeight = 1024;
// Rows on exact Q23.8 values, so that a profile copying them has no rounding error at all.
double row_of(int laser, int u) { return (laser == 1 ? 600.0 : 300.0) + static_cast<double>(u % 7) / 4.0; }

// Both lasers across the whole image; the pipe on laser l from first[l] to last[l] (raised 40 rows).
std::vector<TruthPoint> hand_truth(std::array<int, 2> first, std::array<int, 2> last, bool laser2_pipe = true) {
    std::vector<TruthPoint> points;
    for (int laser = 1; laser <= 2; ++laser) {
        const auto l = static_cast<std::size_t>(laser - 1);
        for (int u = 0; u < kWidth; ++u) {
            const bool pipe = (laser == 1 || laser2_pipe) && u >= first[l] && u <= last[l];
            points.push_back({laser, static_cast<double>(u), row_of(laser, u) - (pipe ? 40.0 : 0.0), pipe});
        }
    }
    return points;
}

// A profile whose centres are the given laser's truth rows.
void copy_truth(stripe::StripeProfile& profile, const FrameTruth& truth, std::size_t from_laser) {
    for (std::size_t u = 0; u < static_cast<std::size_t>(kWidth); ++u) {
        const auto& rows = truth.rows[from_laser][u];
        if (rows.empty()) continue;
        profile.centre_v_q8[u] = static_cast<std::int32_t>(std::lround(rows.front() * 256.0));
        profile.column_class[u] = stripe::ColumnClass::Seabed;
    }
    profile.status = stripe::StripeStatus::PipeFound;
}

// The converging sweeps run with or without the modelled DVL hint, summed over all frames.
SweepSummary converging_run(const std::vector<Sweep>& sweeps, bool dvl_hint, std::size_t frames) {
    RunOptions options;
    options.dvl_hint = dvl_hint;
    const std::vector<FrameRecord> records = run_sweeps(sweeps, options);
    REQUIRE(records.size() == frames);
    return total(summarise(records), Mounting::Converging);
}

features::ImagePointQ8 q8(double u, double v) {
    return {static_cast<std::int32_t>(std::lround(u * 256.0)), static_cast<std::int32_t>(std::lround(v * 256.0))};
}

}  // namespace

TEST_CASE("envelope: a reduced sweep over both mountings holds the product's bounds", "[envelope]") {
    const std::vector<ReducedSweep> reduced(std::begin(kReducedSweeps), std::end(kReducedSweeps));
    // Every sweep slv-envelope knows is in the reduced one.
    REQUIRE(reduced.size() == sweep_definitions().size());
    int frames_per_mounting = 0;
    for (const ReducedSweep& r : reduced) frames_per_mounting += r.frames;
    const std::vector<FrameRecord> records = run_sweeps(sweeps_of(reduced), RunOptions{});
    const std::vector<SweepSummary> summaries = summarise(records);
    // The table on stdout (Catch would wrap it at 80 columns): ctest shows it with the failure.
    std::printf("%s\n%s", text_table(summaries).c_str(), failure_statuses(summaries).c_str());
    for (const Mounting m : all_mountings()) {
        const SweepSummary all = total(summaries, m);
        REQUIRE(all.frames == frames_per_mounting);
        check_image_bounds(all, all.clean, "clean");
        check_image_bounds(all, all.noisy, "noisy");
        INFO(describe(m) << " mounting");
        CHECK(all.clean.centres().rms() <= kBounds.max_clean_centre_rms_px);
    }
}

// The paper's parallel lasers hold every bound on half of every sweep's frames (290 expected
// frames, seed 1; about 40 s on two cores in a release build). In ctest for the release build only
// ("[envelope-parallel]", test envelope_parallel): under the sanitizers it would take ten minutes.
TEST_CASE("envelope: with parallel lasers, half of every sweep's frames hold all of the product's bounds", "[envelope-parallel]") {
    std::vector<Sweep> sweeps;
    SweepOptions options;
    options.scale = 0.5;
    for (const SweepDefinition& d : sweep_definitions()) sweeps.push_back(build_sweep(d, Mounting::Parallel, options));
    const std::vector<SweepSummary> summaries = summarise(run_sweeps(sweeps, RunOptions{}));
    std::printf("%s\n%s", text_table(summaries).c_str(), failure_statuses(summaries).c_str());
    const SweepSummary all = total(summaries, Mounting::Parallel);
    REQUIRE(all.expected >= 250);  // enough frames that one miss in a hundred shows
    check_image_bounds(all, all.clean, "clean");
    check_image_bounds(all, all.noisy, "noisy");
    CHECK(all.clean.centres().rms() <= kBounds.max_clean_centre_rms_px);
}

// The bounds the extraction already holds, in CI (ctest runs everything but "[envelope]"): on the
// reduced sweep, no features where the pipe cannot be seen (both mountings, the converging one with
// the modelled DVL hint as well) and no centre on the wrong sheet with parallel lasers. Converging
// sheets are held to no wrong sheet where it is hardest, around their crossing (the next test).
TEST_CASE("envelope: the reduced sweep never finds features where the pipe cannot be seen, parallel lasers never use the wrong sheet",
          "[sim][envelope-safety]") {
    const std::vector<ReducedSweep> reduced(std::begin(kReducedSweeps), std::end(kReducedSweeps));
    std::map<Mounting, int> found_without_hint;
    for (const bool dvl_hint : {false, true}) {
        RunOptions options;
        options.dvl_hint = dvl_hint;
        const std::vector<SweepSummary> summaries = summarise(run_sweeps(sweeps_of(reduced), options));
        for (const Mounting m : all_mountings()) {
            const SweepSummary all = total(summaries, m);
            INFO(describe(m) << " mounting, " << (dvl_hint ? "with" : "without") << " the DVL hint");
            CHECK(all.clean.false_features == 0);
            CHECK(all.noisy.false_features == 0);
            if (m == Mounting::Parallel) {
                CHECK(all.clean.wrong_sheet == 0);
                CHECK(all.noisy.wrong_sheet == 0);
            }
            // The hint decides only frames the rows leave ambiguous: it may add features, never lose them.
            const int found = all.clean.expected_found + all.noisy.expected_found;
            if (!dvl_hint) {
                found_without_hint[m] = found;
            } else {
                CHECK(found >= found_without_hint[m]);
            }
        }
    }
}

TEST_CASE("envelope scoring: truth classes from the pipe's runs", "[sim][envelope-scoring]") {
    CHECK(frame_truth(hand_truth({100, 110}, {300, 310}), kWidth, kHeight).summary.truth_class == TruthClass::Expected);
    // An end within 16 columns of the border: neither expected nor not visible.
    CHECK(frame_truth(hand_truth({10, 110}, {300, 310}), kWidth, kHeight).summary.truth_class == TruthClass::Edge);
    CHECK(frame_truth(hand_truth({100, 110}, {300, kWidth - 10}), kWidth, kHeight).summary.truth_class == TruthClass::Edge);
    CHECK(frame_truth(hand_truth({kEdgeMarginColumns, 110}, {300, kWidth - 1 - kEdgeMarginColumns}), kWidth, kHeight)
              .summary.truth_class == TruthClass::Expected);
    // A run ending at the top of the image (the stripe on the pipe leaves it there) is at the edge too.
    std::vector<TruthPoint> leaving = hand_truth({100, 110}, {300, 310});
    for (auto& p : leaving)
        if (p.laser == 2 && p.u == 310.0) p.v = 10.0;
    CHECK(frame_truth(leaving, kWidth, kHeight).summary.truth_class == TruthClass::Edge);
    // One laser without a pipe point: the pipe cannot be seen.
    CHECK(frame_truth(hand_truth({100, 110}, {300, 310}, false), kWidth, kHeight).summary.truth_class == TruthClass::NotVisible);

    // A gap of more than kPipeRunGap columns splits the pipe into runs; the widest one gives the ends.
    std::vector<TruthPoint> points = hand_truth({100, 110}, {300, 310});
    for (auto& p : points)
        if (p.laser == 1 && p.u >= 150 && p.u < 150 + kPipeRunGap + 1) p.on_pipe = false;
    const FrameTruth split = frame_truth(points, kWidth, kHeight);
    CHECK(split.summary.lasers[0].pipe_runs == 2);
    CHECK(split.summary.lasers[0].first_column == 150 + kPipeRunGap + 1);
    CHECK(split.summary.lasers[0].last_column == 300);
    CHECK(split.summary.lasers[1].pipe_runs == 1);
    CHECK(split.summary.lasers[1].first_row == row_of(2, 110) - 40.0);
}

TEST_CASE("envelope scoring: centres, wrong sheet, boundary points and eq. 5's lateral effect", "[sim][envelope-scoring]") {
    const FrameTruth truth = frame_truth(hand_truth({100, 110}, {300, 310}), kWidth, kHeight);
    const calibration::SensorCalibration cal = mounting_calibration(Mounting::Parallel);
    const LateralPosition lateral(cal.geometry, cal.T_vehicle_camera);
    auto result = std::make_unique<stripe::FrameResult>();

    SECTION("a profile that copies the truth: RMS 0, every column found, nothing on the wrong sheet") {
        copy_truth(result->stripes[0], truth, 0);
        copy_truth(result->stripes[1], truth, 1);
        result->status = stripe::FrameStatus::PipeNotInView;
        const ImageScore s = score_image(*result, truth, &lateral);
        for (const auto& laser : s.lasers) {
            CHECK(laser.visible == kWidth);
            CHECK(laser.found == kWidth);
            CHECK(laser.far == 0);
            CHECK(laser.wrong_sheet == 0);
            CHECK(laser.rms() == 0.0);
        }
        CHECK_FALSE(s.boundary.has_value());  // no features reported
    }
    SECTION("a profile that copies the other laser's truth is on the wrong sheet in every column") {
        copy_truth(result->stripes[0], truth, 1);
        copy_truth(result->stripes[1], truth, 0);
        const ImageScore s = score_image(*result, truth, &lateral);
        CHECK(s.lasers[0].wrong_sheet == kWidth);
        CHECK(s.lasers[1].wrong_sheet == kWidth);
        CHECK(s.lasers[0].far == kWidth);
        CHECK(s.wrong_sheet() == 2 * kWidth);
    }
    SECTION("a centre near both lasers' truth is on its own sheet") {
        copy_truth(result->stripes[0], truth, 0);
        const FrameTruth crossing = [&] {
            std::vector<TruthPoint> points = hand_truth({100, 110}, {300, 310});
            for (auto& p : points)
                if (p.laser == 2) p.v = row_of(1, static_cast<int>(p.u)) + 1.0 - (p.on_pipe ? 40.0 : 0.0);
            return frame_truth(points, kWidth, kHeight);
        }();
        CHECK(score_image(*result, crossing, &lateral).lasers[0].wrong_sheet == 0);
    }
    SECTION("boundary points 3 columns off are reported as 3, and move eq. 5's lateral position") {
        copy_truth(result->stripes[0], truth, 0);
        copy_truth(result->stripes[1], truth, 1);
        result->status = stripe::FrameStatus::FeaturesFound;
        const auto& t = truth.summary.lasers;
        result->boundary = {q8(t[0].first_column, t[0].first_row), q8(t[0].last_column, t[0].last_row),
                            q8(t[1].first_column, t[1].first_row), q8(t[1].last_column, t[1].last_row)};
        const ImageScore exact = score_image(*result, truth, &lateral);
        REQUIRE(exact.boundary.has_value());
        CHECK(exact.boundary->error_columns == std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
        REQUIRE(exact.boundary->lateral_effect_mm.has_value());
        CHECK(*exact.boundary->lateral_effect_mm == 0.0);

        // All four 3 columns to the right (+u, starboard): 3 columns each, the pipe seen to starboard.
        result->boundary.p1l.u_q8 += 3 * 256;
        result->boundary.p1r.u_q8 += 3 * 256;
        result->boundary.p2l.u_q8 += 3 * 256;
        result->boundary.p2r.u_q8 += 3 * 256;
        const ImageScore shifted = score_image(*result, truth, &lateral);
        REQUIRE(shifted.boundary.has_value());
        CHECK(shifted.boundary->error_columns == std::array<double, 4>{3.0, 3.0, 3.0, 3.0});
        CHECK(shifted.boundary->inward_columns(0) == 3.0);
        CHECK(shifted.boundary->inward_columns(1) == -3.0);
        REQUIRE(shifted.boundary->lateral_effect_mm.has_value());
        CHECK(*shifted.boundary->lateral_effect_mm > 0.1);
        CHECK(*shifted.boundary->lateral_effect_mm < 3.0);  // a few tenths of a mm per column at these depths

        SweepSummary summary;
        FrameRecord record;
        record.truth = truth.summary;
        record.clean = shifted;
        record.noisy = exact;
        summary.add(record);
        CHECK(summary.clean.boundary_points == 4);
        CHECK(summary.clean.boundary_abs_max == 3.0);
        CHECK(summary.clean.boundary_within_1 == 0);
        CHECK(summary.noisy.boundary_within_1_fraction() == 1.0);
        CHECK(summary.found_rate(summary.clean) == 1.0);
        CHECK(frame_failures(record) == "clean: boundary 3 columns off");
    }
    SECTION("no features where the pipe cannot be seen; features there are false") {
        const FrameTruth hidden = frame_truth(hand_truth({100, 110}, {300, 310}, false), kWidth, kHeight);
        result->status = stripe::FrameStatus::FeaturesFound;
        FrameRecord record;
        record.truth = hidden.summary;
        record.clean = score_image(*result, hidden, &lateral);
        record.noisy = record.clean;
        CHECK_FALSE(record.clean.boundary.has_value());
        SweepSummary summary;
        summary.add(record);
        CHECK(summary.not_visible == 1);
        CHECK(summary.clean.false_features == 1);
        CHECK(breaks_frame_bounds(record));
    }
}

TEST_CASE("envelope: the converging mounting's shipped calibration is the reference frame's sensor",
          "[sim][envelope-scoring]") {
    const calibration::SensorCalibration shipped = calibration::read_calibration(kConvergingFile);
    calibration::SensorCalibration reference = calibration::read_calibration(kConvergingReference);
    reference.name = shipped.name;
    CHECK(calibration::same_calibration(shipped, reference));
    CHECK(calibration::same_calibration(mounting_calibration(Mounting::Converging), shipped));  // the built-in copy
    CHECK(shipped.T_vehicle_camera.isApprox(calibration::default_calibration().T_vehicle_camera, 0.0));
    // The field at 500 mm is about 190 mm wide: the flat port narrows the view by n_water.
    CHECK(field_half_width_mm(shipped.geometry, 500.0) > 85.0);
    CHECK(field_half_width_mm(shipped.geometry, 500.0) < 100.0);
}

// Not run by default: rewrites sdk/data/converging-calibration.json from the reference frame's
// sensor (`slv_simulator_tests "[.write-converging-calibration]"`).
TEST_CASE("Write the shipped converging calibration file", "[.write-converging-calibration]") {
    calibration::SensorCalibration c = calibration::read_calibration(kConvergingReference);
    c.name = "slv converging (the sensor of reference frame a_flat_seabed_450)";
    calibration::write_calibration(kConvergingFile, c);
    CHECK(calibration::same_calibration(calibration::read_calibration(kConvergingFile), c));
}

TEST_CASE("envelope: the records do not depend on the threading, the cases come from the seed", "[sim][envelope-scoring]") {
    const std::vector<Sweep> sweeps = sweeps_of({{"yaw", 1}, {"no-pipe", 1}});
    RunOptions one;
    one.threads = 1;
    RunOptions two;
    two.threads = 2;
    const auto a = run_sweeps(sweeps, one);
    const auto b = run_sweeps(sweeps, two);
    REQUIRE(a.size() == 4);
    REQUIRE(b.size() == a.size());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(record_json(a[i]) == record_json(b[i]));
    // The cases come from the seed: the same seed the same scenes, another seed other draws.
    SweepOptions seed1;
    SweepOptions seed2;
    seed2.seed = 2;
    const Sweep first = build_sweep(*find_sweep("diameter"), Mounting::Parallel, seed1);
    CHECK(build_sweep(*find_sweep("diameter"), Mounting::Parallel, seed1).cases.back().scene == first.cases.back().scene);
    CHECK(build_sweep(*find_sweep("diameter"), Mounting::Parallel, seed2).cases.back().scene != first.cases.back().scene);
    CHECK(static_cast<int>(first.cases.size()) == find_sweep("diameter")->frames);
}

// Converging sheets cross about 675 mm from the camera: a pipe standing in front of the crossing on
// a seabed behind it makes the stripes cross in the image, a seabed at the crossing puts both
// stripes on one row, and a surface near it can be either laser's. Before a6a5f3e such frames put
// thousands of centres on the wrong sheet (docs/accuracy.md), and at a6a5f3e one of these 18 still
// did with the hint (a pipe read as a trough on the other sheet): now such frames are refused.
// Since 55ce597 stripes that cross in the image are read in two bands of rows per laser where the
// hint decides for that reading, and these frames hold that to no wrong sheet as well.
TEST_CASE("envelope: converging sheets around their crossing never put a centre on the wrong sheet",
          "[sim][envelope-safety]") {
    std::vector<Sweep> sweeps;
    for (const char* name : {"free-span", "rising-leg", "diameter"}) {
        SweepDefinition d = *find_sweep(name);
        d.height_reference = HeightReference::Seabed;
        d.swept = Parameter::Height;
        d.swept_range = {640.0, 760.0};
        d.ranges.top_mm = {60.0, 280.0};
        d.ranges.min_clearance_diameters = 1.0;
        SweepOptions options;
        options.frames_per_sweep = 6;
        sweeps.push_back(build_sweep(d, Mounting::Converging, options));
    }
    for (const bool dvl_hint : {false, true}) {
        const SweepSummary all = converging_run(sweeps, dvl_hint, 18);
        INFO((dvl_hint ? "with" : "without") << " the DVL hint");
        CHECK(all.clean.wrong_sheet == 0);
        CHECK(all.noisy.wrong_sheet == 0);
        CHECK(all.clean.false_features == 0);
        CHECK(all.noisy.false_features == 0);
    }
}

// The frames of the seed-2 envelope that put centres on the wrong sheet at 0d05b01: a support's top
// taken for a seabed with the hint's help (free-span #40), the other laser's pipe taken for the
// seabed where a 192 mm pipe's top lies at the seabed's mirror depth (diameter #60, with the hint),
// and a rising leg standing 330 mm over the seabed on one sheet (rising-leg #47, with and without
// the hint), whose seabed-traded mirror was the only reading within max_pipe_height_mm.
TEST_CASE("envelope: the seed-2 frames that used the wrong sheet at 0d05b01 do not", "[sim][envelope-safety]") {
    SweepOptions seed2;
    seed2.seed = 2;
    std::vector<Sweep> sweeps;
    for (const auto& [name, index] : {std::pair{"free-span", 40}, std::pair{"diameter", 60}, std::pair{"rising-leg", 47}}) {
        Sweep s = build_sweep(*find_sweep(name), Mounting::Converging, seed2);
        REQUIRE(static_cast<int>(s.cases.size()) > index);
        s.cases = {s.cases[static_cast<std::size_t>(index)]};
        sweeps.push_back(std::move(s));
    }
    for (const bool dvl_hint : {false, true}) {
        const SweepSummary all = converging_run(sweeps, dvl_hint, 3);
        INFO((dvl_hint ? "with" : "without") << " the DVL hint");
        CHECK(all.clean.wrong_sheet == 0);
        CHECK(all.noisy.wrong_sheet == 0);
    }
}

// Seed 2's free span #23 (camera 668 mm above the seabed, near the sheets' crossing; the pipe's top
// 194 mm over it): one row peak is both lasers' seabed, read with the seabed left open. Towards one
// image edge the two seabed stripes part, and on laser 2's sheet laser 1's is a raised piece: before
// those pieces were dropped, 104 (clean) and 20 (noisy) of its centres were laser 1's light.
TEST_CASE("envelope: a seabed at the crossing whose two stripes part puts no centre on the wrong sheet", "[sim][envelope-safety]") {
    SweepOptions seed2;
    seed2.seed = 2;
    Sweep s = build_sweep(*find_sweep("free-span"), Mounting::Converging, seed2);
    REQUIRE(s.cases.size() > 23);
    s.cases = {s.cases[23]};
    const SweepSummary all = converging_run({s}, false, 1);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 1);
    CHECK(all.noisy.expected_found == 1);
}

// Seed 1's frames that the seabeds-open pipe search in front of the other seabed peak finds
// (diameter #58 and #59: 187 and 190 mm pipes in front of the sheets' crossing on a seabed behind
// it; rising-leg #45): each laser's flank runs on behind the other laser's seabed stripe to the
// pipe's silhouette. Before, all three were refused ("pipe not seen whole clear of the seabeds").
namespace {

// The converging sweeps' frames `indices` of each named sweep (seed 1, or `seed`), appended to `to`.
std::vector<Sweep> converging_frames(const std::vector<std::pair<const char*, std::vector<int>>>& chosen, std::uint64_t seed = 1,
                                     std::vector<Sweep> to = {}) {
    std::vector<Sweep>& sweeps = to;
    SweepOptions options;
    options.seed = seed;
    for (const auto& [name, indices] : chosen) {
        Sweep s = build_sweep(*find_sweep(name), Mounting::Converging, options);
        std::vector<decltype(s.cases)::value_type> kept;
        for (const int index : indices) {
            REQUIRE(static_cast<int>(s.cases.size()) > index);
            kept.push_back(s.cases[static_cast<std::size_t>(index)]);
        }
        s.cases = kept;
        sweeps.push_back(std::move(s));
    }
    return sweeps;
}

}  // namespace

TEST_CASE("envelope: wide pipes in front of the crossing whose flanks pass the other laser's seabed are found",
          "[sim][envelope-safety]") {
    const std::vector<Sweep> sweeps = converging_frames({{"diameter", {58, 59}}, {"rising-leg", {45}}});
    const SweepSummary all = converging_run(sweeps, false, 3);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 3);
    CHECK(all.noisy.expected_found == 3);
}

// Seabeds at the crossing, their lasers open (Attribution::SeabedAmbiguous): a clipped seabed
// stripe beside a segment whose walks fade at the silhouette (free span #22, #37; rising leg #30),
// the other laser's seabed stripe that fits no line on this sheet (free span #41, rising leg #29),
// and a seabed stripe in the seabed peak's rows at a segment's end (altitude #35, free span #29,
// #40). Each was refused at 580ecbf; noisy, altitude #35 and rising leg #30 still are.
TEST_CASE("envelope: pipes over seabeds at the crossing whose lasers are open are found", "[sim][envelope-safety]") {
    const std::vector<Sweep> sweeps =
        converging_frames({{"altitude", {35}}, {"free-span", {22, 29, 37, 40, 41}}, {"rising-leg", {29, 30}}});
    const SweepSummary all = converging_run(sweeps, false, 8);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 8);
    CHECK(all.noisy.expected_found >= 6);
    CHECK(all.clean.boundary_within_1_fraction() >= 0.95);
}

// A pipe just short of the crossing whose two tops make two peaks: the reading that takes them
// ties with one that takes the seabed stripes for the pipes; those do not bulge (altitude #44).
TEST_CASE("envelope: a crossing-ways reading that ties with a flat rival is decided by the cross-sections", "[sim][envelope-safety]") {
    const SweepSummary all = converging_run(converging_frames({{"altitude", {44}}}), false, 1);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 1);
    CHECK(all.noisy.expected_found == 1);
    CHECK(all.clean.boundary_within_1_fraction() >= 0.95);
}

// Pipes whose surface passes the sheets' crossing, on seabeds behind it: the two pipe stripes run
// through each other (altitude #38, #39: crossing twice; #41, #42: touching on the top) and are
// followed column by column (Attribution::PipesCross). Each was refused at 580ecbf.
TEST_CASE("envelope: pipe stripes that run through each other are followed and put no centre on the wrong sheet",
          "[sim][envelope-safety]") {
    const SweepSummary all = converging_run(converging_frames({{"altitude", {38, 39, 41, 42}}}), false, 4);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 4);
    CHECK(all.noisy.expected_found == 4);
    CHECK(all.clean.boundary_within_1_fraction() >= 0.95);
    CHECK(all.noisy.boundary_within_1_fraction() >= 0.9);
}

// Seabeds at the crossing, their lasers open, whose pipes come close to the seabed stripes
// (refused at 6edcafe, "pipe not seen whole clear of the seabeds"): seed 1's altitude #37, where
// each arc runs on into a seabed stripe's rows without a jump and ends between the two seabed
// rows (the arc's piece is split off where it leaves those rows, and the walk to its ends may
// reach past the region's midline), and diameter #57, whose flank ends beside where the other
// laser's seabed stripe ends, two columns on (only a seabed centre within a column of a pipe
// centre counts as near it); seed 2's altitude #34, where one laser's arc ends inside the other's
// region, behind that laser's seabed line (a piece there that the other laser's pipe explains
// refutes nothing), and diameter #57.
TEST_CASE("envelope: pipes whose ends come close to the open seabeds' stripes are found", "[sim][envelope-safety]") {
    const std::vector<Sweep> sweeps =
        converging_frames({{"altitude", {34}}, {"diameter", {57}}}, 2, converging_frames({{"altitude", {37}}, {"diameter", {57}}}));
    const SweepSummary all = converging_run(sweeps, false, 4);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 4);
    CHECK(all.noisy.expected_found >= 3);
    CHECK(all.clean.boundary_within_1_fraction() >= 0.95);
}

// Seabeds open, a walk that runs on into a seabed stripe (refused at 86c3dd9): seed 1's altitude
// #36, where each arc joins a seabed stripe with no jump (its silhouette end on the other laser's
// seabed row), and diameter #56, whose flank's walk stepped onto the seabed stripe three rows off
// it; each walk now ends where the stripe joined it (PipeEndStop::SeabedStripe). Seed 2's
// diameter #58 holds a wide pipe's shallow flank that crosses the seabed stripe's rows, level
// enough to look like one: the first version of the rule cut its walk there, 108 columns inside
// the silhouette, in the noisy image. It must stay walked to its end.
TEST_CASE("envelope: walks that run on into a seabed stripe end where they joined it", "[sim][envelope-safety]") {
    const std::vector<Sweep> sweeps =
        converging_frames({{"diameter", {58}}}, 2, converging_frames({{"altitude", {36}}, {"diameter", {56}}}));
    const SweepSummary all = converging_run(sweeps, false, 3);
    CHECK(all.clean.wrong_sheet == 0);
    CHECK(all.noisy.wrong_sheet == 0);
    CHECK(all.clean.expected_found == 3);
    CHECK(all.noisy.expected_found >= 2);
    // Every boundary point of every frame found lies within 2 columns of the truth.
    CHECK(all.clean.boundary_abs_max <= 2.0);
    CHECK(all.noisy.boundary_abs_max <= 2.0);
}
