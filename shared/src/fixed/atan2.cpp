// Integer atan2: octant reduction, then a 257-entry table of atan on [0, 1] with linear
// interpolation. Internal angles are unsigned Q2.30 radians; one rounding to Q16.16 at the end.
#include "slv/fixed/atan2.hpp"

namespace slv::fixed {
namespace {

// atan(i / 256) in Q2.30 radians for i = 0 .. 256 (atan(1) = pi/4 -> 843314857).
// Generated offline with:
//   python3 -c "import math; print([round(math.atan(i/256)*2**30) for i in range(257)])"
// Step h = 1/256: linear-interpolation error <= h^2/8 * max|atan''| = 1.24e-6 rad.
constexpr std::uint32_t kAtanTableQ30[257] = {
    0, 4194283, 8388437, 12582336, 16775851, 20968854, 25161218, 29352814,
    33543516, 37733196, 41921726, 46108981, 50294833, 54479155, 58661822, 62842708,
    67021687, 71198634, 75373424, 79545932, 83716036, 87883610, 92048532, 96210679,
    100369930, 104526161, 108679253, 112829084, 116975536, 121118487, 125257820, 129393416,
    133525159, 137652930, 141776614, 145896097, 150011262, 154121996, 158228185, 162329719,
    166426484, 170518371, 174605269, 178687069, 182763663, 186834944, 190900805, 194961140,
    199015846, 203064818, 207107953, 211145151, 215176309, 219201328, 223220110, 227232556,
    231238569, 235238055, 239230917, 243217063, 247196400, 251168835, 255134279, 259092643,
    263043837, 266987774, 270924369, 274853536, 278775192, 282689253, 286595638, 290494267,
    294385059, 298267937, 302142824, 306009643, 309868320, 313718782, 317560955, 321394768,
    325220151, 329037035, 332845353, 336645037, 340436023, 344218245, 347991640, 351756148,
    355511705, 359258254, 362995735, 366724092, 370443267, 374153206, 377853855, 381545162,
    385227074, 388899541, 392562515, 396215946, 399859787, 403493994, 407118521, 410733324,
    414338361, 417933591, 421518973, 425094468, 428660037, 432215645, 435761254, 439296830,
    442822340, 446337750, 449843028, 453338145, 456823070, 460297774, 463762232, 467216414,
    470660297, 474093856, 477517067, 480929907, 484332355, 487724391, 491105994, 494477146,
    497837829, 501188027, 504527723, 507856902, 511175551, 514483656, 517781204, 521068185,
    524344587, 527610402, 530865619, 534110231, 537344232, 540567613, 543780370, 546982499,
    550173994, 553354853, 556525073, 559684652, 562833591, 565971887, 569099543, 572216558,
    575322936, 578418678, 581503788, 584578271, 587642129, 590695370, 593737999, 596770023,
    599791448, 602802283, 605802536, 608792216, 611771334, 614739898, 617697921, 620645413,
    623582386, 626508854, 629424828, 632330323, 635225352, 638109930, 640984073, 643847795,
    646701114, 649544044, 652376604, 655198810, 658010682, 660812236, 663603492, 666384468,
    669155185, 671915663, 674665921, 677405981, 680135863, 682855589, 685565182, 688264663,
    690954054, 693633380, 696302662, 698961924, 701611191, 704250487, 706879836, 709499262,
    712108791, 714708448, 717298260, 719878250, 722448447, 725008876, 727559563, 730100536,
    732631822, 735153448, 737665442, 740167831, 742660643, 745143906, 747617650, 750081902,
    752536690, 754982045, 757417995, 759844569, 762261796, 764669707, 767068330, 769457696,
    771837835, 774208776, 776570551, 778923188, 781266719, 783601175, 785926586, 788242982,
    790550395, 792848855, 795138394, 797419043, 799690833, 801953796, 804207961, 806453363,
    808690030, 810917996, 813137292, 815347949, 817549999, 819743474, 821928406, 824104826,
    826272767, 828432260, 830583337, 832726030, 834860371, 836986393, 839104126, 841213603,
    843314857,
};
constexpr std::uint32_t kTableBits = 8;                 // 256 intervals
constexpr std::uint32_t kRatioBits = 30;                // ratio in Q2.30, in [0, 2^30]
constexpr std::uint32_t kFracBits = kRatioBits - kTableBits;  // 22 bits inside one interval

// round(pi * 2^30) = 3373259426 and round(pi/2 * 2^30) = 1686629713 (pi exactly twice pi/2,
// so the reductions below stay consistent). pi in Q2.30 < 2^32: fits uint32.
constexpr std::uint32_t kPiQ30 = 3373259426U;
constexpr std::uint32_t kHalfPiQ30 = 1686629713U;

// |v| as uint32; correct for INT32_MIN (-> 2^31) because the negation is done unsigned.
constexpr std::uint32_t magnitude(std::int32_t v) {
    return v < 0 ? 0U - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v);
}

// atan(num / den) for 0 <= num <= den, den > 0, in Q2.30; result in [0, pi/4 * 2^30].
std::uint32_t atan_unit_q30(std::uint32_t num, std::uint32_t den) {
    // Ratio Q2.30, truncated (error < 2^-30 rad). num << 30 < 2^62: fits uint64.
    const auto ratio = static_cast<std::uint32_t>((static_cast<std::uint64_t>(num) << kRatioBits) / den);
    std::uint32_t index = ratio >> kFracBits;                       // 0 .. 256
    std::uint32_t frac = ratio & ((1U << kFracBits) - 1U);          // Q0.22
    if (index == (1U << kTableBits)) {  // ratio == 1 exactly: last node, keep index+1 in bounds
        index -= 1U;
        frac = 1U << kFracBits;
    }
    const std::uint32_t lo = kAtanTableQ30[index];
    const std::uint32_t step = kAtanTableQ30[index + 1U] - lo;  // > 0, <= 2^22 (atan' <= 1)
    // step * frac <= 2^22 * 2^22 = 2^44: uint64. Rounded to nearest.
    const std::uint64_t scaled = static_cast<std::uint64_t>(step) * frac + (std::uint64_t{1} << (kFracBits - 1U));
    return lo + static_cast<std::uint32_t>(scaled >> kFracBits);  // <= 843314857, no wrap
}

}  // namespace

std::int32_t atan2_q16(std::int32_t y, std::int32_t x) {
    const std::uint32_t ax = magnitude(x);
    const std::uint32_t ay = magnitude(y);
    if (ax == 0U && ay == 0U) return 0;  // documented convention

    // First-quadrant angle in [0, pi/2], Q2.30.
    std::uint32_t angle = ay <= ax ? atan_unit_q30(ay, ax)                  // octant 0: <= pi/4
                                   : kHalfPiQ30 - atan_unit_q30(ax, ay);    // octant 1
    if (x < 0) angle = kPiQ30 - angle;  // second quadrant; angle in [pi/2, pi], < 2^32

    // Round the magnitude to Q16.16 (ties away from zero) so that the sign flip is exact.
    // angle + 2^13 <= 3373259426 + 8192 < 2^32: no wrap. Result <= kPiQ16 = 205887.
    const auto rounded = static_cast<std::int32_t>((angle + (1U << 13)) >> 14);
    return y < 0 ? -rounded : rounded;
}

}  // namespace slv::fixed
