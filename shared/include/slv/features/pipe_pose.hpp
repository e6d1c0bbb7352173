#pragma once
// Pipe pose from the four boundary feature points of the two laser stripes (paper eq. 5).
#include <cstdint>

namespace slv::features {

// A 3D point in millimetres, Q15.16 (1 LSB = 1/65536 mm).
struct Point3Q16 {
    std::int32_t x;
    std::int32_t y;
    std::int32_t z;
};

// Valid coordinates: |c| < 8192 mm, i.e. |raw| <= kMaxAbsCoordinateQ16 = 2^29 - 1.
// (8191.99998 mm is the largest accepted value; 8192 mm and beyond are refused.)
inline constexpr std::int32_t kMaxAbsCoordinateQ16 = (std::int32_t{1} << 29) - 1;

// The pipe's left/right boundary points on laser stripe 1 (p1l, p1r) and stripe 2 (p2l, p2r),
// in the vehicle frame.
struct BoundaryPoints3D {
    Point3Q16 p1l;
    Point3Q16 p1r;
    Point3Q16 p2l;
    Point3Q16 p2r;
};

struct PipePose {
    std::int32_t x_mm_q16;         // mean x of the four points, mm Q15.16
    std::int32_t y_mm_q16;         // mean y, mm Q15.16
    std::int32_t z_mm_q16;         // mean z, mm Q15.16
    std::int32_t heading_rad_q16;  // phi_p, radians Q16.16 in [-pi, pi] (see slv::fixed::atan2_q16)
};

enum class PipePoseStatus : std::uint8_t {
    Ok,
    CoordinateOutOfRange,  // some coordinate has |c| >= 8192 mm; nothing computed
    DegenerateHeading,     // both stripes' midpoints coincide in x-y: phi_p undefined
};

// pose is meaningful only as documented per status:
//   Ok                   -> all fields valid.
//   DegenerateHeading    -> x/y/z means valid, heading_rad_q16 = 0 (not a measurement).
//   CoordinateOutOfRange -> all fields 0.
struct PipePoseResult {
    PipePoseStatus status;
    PipePose pose;
};

// Eq. 5:
//   x_p, y_p, z_p = mean of the four points, rounded to nearest, ties away from zero
//                   (so mirrored inputs give mirrored means exactly; e.g. -1.5 LSB -> -2).
//   phi_p = atan2(y1l + y1r - y2l - y2r, x1l + x1r - x2l - x2r): the direction of the vector
//           from stripe 2's midpoint to stripe 1's midpoint (0 when stripe 1 lies straight
//           along +x of stripe 2, +pi/2 along +y).
// The paper writes tan^-1 of the ratio; atan2 keeps the quadrant (a pipe pointing backwards
// is not confused with one pointing forwards) and needs no division by a possibly zero
// denominator.
[[nodiscard]] PipePoseResult compute_pipe_pose(const BoundaryPoints3D& points);

[[nodiscard]] const char* describe(PipePoseStatus status);

}  // namespace slv::features
