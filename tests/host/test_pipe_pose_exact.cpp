// The device's eq. 5 (shared compute_pipe_pose on the compact sheet tables the host uploads, the
// code the M7 runs) against the SDK's double-precision eq. 5 through the exact refracted-sheet
// model, on boundary-point sets spread over the whole operating envelope: every depth at which
// both stripes are in the image, pipes anywhere across the frame. docs/accuracy.md has the numbers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <catch2/catch.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/features/pipe_pose.hpp"
#include "slv/features/pipe_pose_exact.hpp"
#include "slv/random/deterministic_rng.hpp"
#include "slv/triangulation/compact_sheet_table.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

namespace {

using slv::triangulation::ExactSheetModel;

constexpr double kPi = 3.14159265358979323846;

// The row (px) at which laser `laser`'s sheet lies at depth `z_mm` in column `u`, if it does:
// a scan for the crossing, then bisection to well below the Q23.8 grid.
std::optional<double> row_at_depth(const ExactSheetModel& model, int laser, double u, double z_mm, int height) {
    auto depth = [&](double v) -> std::optional<double> {
        const auto p = model.triangulate(laser, u, v);
        if (!p) return std::nullopt;
        return p->point.z();
    };
    std::optional<double> previous;
    double previous_v = 0.0;
    for (double v = 0.5; v < height - 0.5; v += 8.0) {
        const auto z = depth(v);
        if (z && previous && (*previous - z_mm) * (*z - z_mm) <= 0.0) {
            double lo = previous_v;
            double hi = v;
            double z_lo = *previous;
            for (int k = 0; k < 40; ++k) {
                const double mid = 0.5 * (lo + hi);
                const auto zm = depth(mid);
                if (!zm) return std::nullopt;
                if ((z_lo - z_mm) * (*zm - z_mm) <= 0.0) {
                    hi = mid;
                } else {
                    lo = mid;
                    z_lo = *zm;
                }
            }
            return 0.5 * (lo + hi);
        }
        previous = z;
        previous_v = v;
    }
    return std::nullopt;
}

double wrap_deg(double d) {
    while (d > 180.0) d -= 360.0;
    while (d < -180.0) d += 360.0;
    return d;
}

}  // namespace

TEST_CASE("eq. 5 on the device's compact tables: within 0.05 mm and 0.01 deg of the double-precision eq. 5 over the envelope",
          "[pipe_pose][triangulation]") {
    const auto calibration = slv::calibration::default_calibration();
    const ExactSheetModel model(calibration.geometry);
    // The tables the host uploads to the device: the extraction setup's (the SDK's and the e2e test's).
    const auto setup = slv::calibration::derive_extraction_setup(calibration.geometry);
    const int width = setup->settings.image_width;
    const int height = setup->settings.image_height;
    const double z_min = setup->depth_range.min_mm;
    const double z_max = std::min(setup->depth_range.max_mm, slv::calibration::kMaxExtractionDepthMm);
    slv::random::DeterministicRng rng(20261218);

    int sets = 0;
    int off_table = 0;
    double worst[4] = {0, 0, 0, 0};  // x, y, z mm; heading deg
    double worst_heading_depth = 0.0;
    double worst_heading_separation = 0.0;
    double worst_y_depth = 0.0;
    double worst_z_depth = 0.0;
    double z_compared_min = 1e9;
    double worst_rounding_mm = 0.0;
    double off_table_nearest = 1e9;  // the nearest set depth with a point off the tables
    double worst_rounding_deg = 0.0;
    double z_compared_max = 0.0;
    for (int attempt = 0; attempt < 6000 && sets < 3000; ++attempt) {
        // The set's depth, so that its points (+-40 mm) stay inside the envelope.
        const double z0 = rng.uniform(z_min + 40.0, z_max - 40.0);
        const double u[4] = {rng.uniform(8.0, 0.45 * width), rng.uniform(0.55 * width, width - 8.0), rng.uniform(8.0, 0.45 * width),
                             rng.uniform(0.55 * width, width - 8.0)};
        slv::features::ImagePointQ8 q8[4]{};
        bool found = true;
        for (int k = 0; k < 4 && found; ++k) {
            // The pipe's foot on the seabed: each boundary point within +-40 mm of the set's depth.
            const auto v = row_at_depth(model, k / 2, u[k], z0 + rng.uniform(-40.0, 40.0), height);
            if (!v) {
                found = false;
                break;
            }
            q8[k] = {static_cast<std::int32_t>(std::lround(u[k] * 256.0)), static_cast<std::int32_t>(std::lround(*v * 256.0))};
        }
        if (!found) continue;
        const slv::features::BoundaryPoints pixels{q8[0], q8[1], q8[2], q8[3]};

        slv::features::BoundaryPoints3D device_points{};
        slv::features::Point3Q16* out[4] = {&device_points.p1l, &device_points.p1r, &device_points.p2l, &device_points.p2r};
        bool on_table = true;
        for (int k = 0; k < 4; ++k) {
            on_table = on_table && slv::triangulation::lookup_point(setup->tables[static_cast<std::size_t>(k / 2)], q8[k].u_q8, q8[k].v_q8,
                                                                    *out[k]) == slv::triangulation::CompactLookupStatus::Ok;
        }
        // Near the far end of the depth range a point's cell reaches past the table's last node
        // row: the device has no eq. 5 there (pose absent), so there is nothing to compare.
        if (!on_table) {
            off_table_nearest = std::min(off_table_nearest, z0);
            ++off_table;
            continue;
        }
        const slv::features::PipePoseResult device = slv::features::compute_pipe_pose(device_points);
        const slv::features::ExactPoseResult exact = slv::features::exact_pipe_pose(model, pixels);
        REQUIRE(device.status == slv::features::PipePoseStatus::Ok);
        REQUIRE(exact.status == slv::features::ExactPoseStatus::Ok);
        const double d[4] = {std::abs(device.pose.x_mm_q16 / 65536.0 - exact.pose.x_mm),
                             std::abs(device.pose.y_mm_q16 / 65536.0 - exact.pose.y_mm),
                             std::abs(device.pose.z_mm_q16 / 65536.0 - exact.pose.z_mm),
                             std::abs(wrap_deg((device.pose.heading_rad_q16 / 65536.0 - exact.pose.heading_rad) * 180.0 / kPi))};
        // The split: eq. 5's own fixed-point rounding (the same table points in double) against
        // the table's interpolation (the rest).
        std::array<Eigen::Vector3d, 4> table_points;
        for (int k = 0; k < 4; ++k) table_points[static_cast<std::size_t>(k)] = Eigen::Vector3d(out[k]->x, out[k]->y, out[k]->z) / 65536.0;
        const slv::features::ExactPoseResult from_table = slv::features::exact_pipe_pose(table_points);
        worst_rounding_mm = std::max({worst_rounding_mm, std::abs(device.pose.x_mm_q16 / 65536.0 - from_table.pose.x_mm),
                                      std::abs(device.pose.y_mm_q16 / 65536.0 - from_table.pose.y_mm),
                                      std::abs(device.pose.z_mm_q16 / 65536.0 - from_table.pose.z_mm)});
        worst_rounding_deg = std::max(
            worst_rounding_deg, std::abs(wrap_deg((device.pose.heading_rad_q16 / 65536.0 - from_table.pose.heading_rad) * 180.0 / kPi)));
        if (d[3] > worst[3]) {
            worst_heading_depth = exact.pose.z_mm;
            const Eigen::Vector3d m1 = 0.5 * (exact.points[0] + exact.points[1]);
            const Eigen::Vector3d m2 = 0.5 * (exact.points[2] + exact.points[3]);
            worst_heading_separation = (m1 - m2).head<2>().norm();
        }
        if (d[1] > worst[1]) worst_y_depth = exact.pose.z_mm;
        if (d[2] > worst[2]) worst_z_depth = exact.pose.z_mm;
        for (int k = 0; k < 4; ++k) worst[k] = std::max(worst[k], d[k]);
        z_compared_min = std::min(z_compared_min, exact.pose.z_mm);
        z_compared_max = std::max(z_compared_max, exact.pose.z_mm);
        ++sets;
    }
    std::printf(
        "eq. 5 device vs double over %d sets at depths %.0f..%.0f mm (%d more off the tables), envelope %.0f..%.0f mm: worst |dx| %.4f mm, "
        "|dy| %.4f mm (at z %.0f), "
        "|dz| %.4f mm (at z %.0f), |dphi| %.5f deg (at z %.0f mm, midpoints %.1f mm apart)\n",
        sets, z_compared_min, z_compared_max, off_table, z_min, z_max, worst[0], worst[1], worst_y_depth, worst[2], worst_z_depth, worst[3],
        worst_heading_depth, worst_heading_separation);
    std::printf("  sets off the tables: set depths from %.0f mm\n", off_table_nearest);
    std::printf("  of which eq. 5's fixed-point rounding on the same table points: worst %.6f mm, %.5f deg\n", worst_rounding_mm,
                worst_rounding_deg);
    CAPTURE(sets, off_table, worst[0], worst[1], worst[2], worst[3], worst_heading_depth, worst_heading_separation);
    CHECK(sets >= 2000);
    // The comparison spans the envelope: from its near end to within 150 mm of its far end.
    CHECK(z_compared_min < z_min + 60.0);
    CHECK(z_compared_max > z_max - 150.0);
    CHECK(worst[1] < 0.05);
    CHECK(worst[2] < 0.05);
    CHECK(worst[3] < 0.01);
}

TEST_CASE("double-precision eq. 5: means, the heading's quadrant, and a degenerate heading named", "[pipe_pose]") {
    using V = Eigen::Vector3d;
    // Stripe 1 straight along -y of stripe 2: heading -90 deg.
    const auto r = slv::features::exact_pipe_pose({V(-10, -50, 400), V(10, -50, 404), V(-10, 50, 396), V(10, 50, 400)});
    CHECK(r.status == slv::features::ExactPoseStatus::Ok);
    CHECK(r.pose.x_mm == Approx(0.0).margin(1e-12));
    CHECK(r.pose.y_mm == Approx(0.0).margin(1e-12));
    CHECK(r.pose.z_mm == Approx(400.0));
    CHECK(r.pose.heading_rad == Approx(-kPi / 2));
    const auto d = slv::features::exact_pipe_pose({V(-10, 0, 400), V(10, 0, 400), V(10, 0, 500), V(-10, 0, 500)});
    CHECK(d.status == slv::features::ExactPoseStatus::DegenerateHeading);
    CHECK(d.pose.z_mm == Approx(450.0));
    CHECK(std::string(describe(d.status)).find("coincide") != std::string::npos);
    // A pixel whose ray misses its sheet: NoPoint, naming the point.
    const ExactSheetModel model(slv::calibration::default_calibration().geometry);
    const slv::features::ImagePointQ8 far_off{-100000 * 256, -100000 * 256};
    const auto n = slv::features::exact_pipe_pose(model, slv::features::BoundaryPoints{{640 * 256, 500 * 256}, far_off, far_off, far_off});
    CHECK(n.status == slv::features::ExactPoseStatus::NoPoint);
    CHECK(n.failed_point >= 0);
}
