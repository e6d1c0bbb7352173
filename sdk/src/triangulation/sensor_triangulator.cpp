#include "slv/triangulation/sensor_triangulator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace slv::triangulation {
namespace {

constexpr double kMinBaselineMm = 2.0;      // camera centre to the fan plane in air
constexpr int kMinSeenNodes = 16;           // of the 32 px scan below

std::string laser_field(int laser) { return "lasers[" + std::to_string(laser) + "]"; }

// Refuses a geometry in which a laser cannot be triangulated.
void check_triangulable(const ExactSheetModel& exact, const SheetTableSettings& range) {
    const auto& camera = exact.sensor().camera;
    for (int laser = 0; laser < 2; ++laser) {
        const LaserSheet& sheet = exact.sheet(laser);
        const double baseline = std::abs(sheet.plane_normal_in_air().dot(sheet.laser().origin_mm));
        if (baseline < kMinBaselineMm) {
            throw std::invalid_argument("triangulation: laser " + std::to_string(laser + 1) + "'s fan plane passes " +
                                        std::to_string(baseline) + " mm from the camera's optical centre (needs >= " +
                                        std::to_string(kMinBaselineMm) + " mm of baseline): check " + laser_field(laser) +
                                        ".origin_mm and central_dir");
        }
        int seen = 0;
        for (int v = 0; v < camera.height && seen < kMinSeenNodes; v += 32)
            for (int u = 0; u < camera.width && seen < kMinSeenNodes; u += 32) {
                const auto p = exact.triangulate(laser, u, v);
                if (p && p->point.z() >= range.min_depth_mm && p->point.z() <= range.max_depth_mm) ++seen;
            }
        if (seen < kMinSeenNodes) {
            // The depths as doubles: a cast of a non-finite or huge one to int would print nonsense.
            throw std::invalid_argument("triangulation: laser " + std::to_string(laser + 1) +
                                        "'s sheet is not seen by the camera between " + std::to_string(range.min_depth_mm) + " and " +
                                        std::to_string(range.max_depth_mm) + " mm: check " + laser_field(laser) +
                                        " (origin_mm, central_dir, fan_dir) against the camera");
        }
    }
}

}  // namespace

const char* describe(SheetModelKind kind) {
    switch (kind) {
        case SheetModelKind::Planar: return "planar (paper eqs. 11-17)";
        case SheetModelKind::Exact: return "exact (refracted fan, solved per point)";
        case SheetModelKind::Table: return "exact, tabulated (lookup table)";
    }
    return "unknown";
}

SensorTriangulator::SensorTriangulator(const calibration::SensorCalibration& calibration, SheetModelKind kind,
                                       const SheetTableSettings& table_settings)
    : calibration_(calibration), kind_(kind) {
    if (const auto problem = calibration::validate(calibration)) throw std::invalid_argument(problem->message());
    exact_ = std::make_unique<ExactSheetModel>(calibration.geometry);
    planar_ = std::make_unique<PlanarSheetModel>(calibration.geometry);
    check_triangulable(*exact_, table_settings);
    if (kind == SheetModelKind::Table) {
        for (int laser = 0; laser < 2; ++laser) tables_[laser] = std::make_unique<SheetLookupTable>(*exact_, laser, table_settings);
    }
}

std::optional<Eigen::Vector3d> SensorTriangulator::triangulate(int laser, double u, double v) const {
    switch (kind_) {
        case SheetModelKind::Planar: return planar_->triangulate(laser, u, v);
        case SheetModelKind::Exact: {
            const auto p = exact_->triangulate(laser, u, v);
            if (!p) return std::nullopt;
            return p->point;
        }
        case SheetModelKind::Table: {
            const auto p = tables_[laser]->lookup(u, v);
            if (!p) return std::nullopt;
            return p->cast<double>();
        }
    }
    return std::nullopt;
}

void SensorTriangulator::triangulate_profile(int laser, const stripe::StripeProfile& profile,
                                             std::vector<ProfilePoint>& out) const {
    const int width = calibration_.geometry.camera.width;
    const SheetLookupTable* table = kind_ == SheetModelKind::Table ? tables_[laser].get() : nullptr;
    for (int u = 0; u < width; ++u) {
        const auto cls = profile.column_class[static_cast<std::size_t>(u)];
        if (cls == stripe::ColumnClass::None) continue;
        const float v = static_cast<float>(profile.centre_v_q8[static_cast<std::size_t>(u)]) * (1.0f / 256.0f);
        ProfilePoint point;
        if (table != nullptr) {
            float xyz[3];
            if (!table->lookup(static_cast<float>(u), v, xyz)) continue;
            point.point_cam = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
        } else {
            const auto p = triangulate(laser, u, v);
            if (!p) continue;
            point.point_cam = *p;
        }
        point.column = static_cast<std::uint16_t>(u);
        point.row = v;
        point.intensity = profile.peak[static_cast<std::size_t>(u)];
        point.surface = cls;
        out.push_back(point);
    }
}

}  // namespace slv::triangulation
