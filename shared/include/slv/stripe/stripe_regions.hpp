#pragma once
// Eq. 4: from the minima of T to each laser's stripe region, and which minimum is its pipe segment.
#include <array>
#include <cstdint>

#include "slv/stripe/row_peaks.hpp"
#include "slv/stripe/settings.hpp"

namespace slv::stripe {

struct StripeRegion {
    bool found = false;
    bool has_pipe_peak = false;
    std::uint16_t pipe_peak_row = 0;    // v_l1 / v_l2 of eq. 4
    std::uint16_t seabed_peak_row = 0;
    RowRange rows{};                    // both segments' regions [v - h_t, v + h_t], joined
};

// Peaks (sorted by row) closer than max_pipe_offset form one stripe's group; the two deepest groups
// are the two stripes, the upper one belongs to the laser with the smaller nominal row, a lone one
// to the laser whose nominal row is nearest. In a group, the outermost peak on the laser's pipe
// side is the pipe segment, the outermost on the other side the seabed segment (paper Fig. 4:
// "first and third" for a parallel mounting). Regions of the two stripes never overlap.
// Returns the regions of laser 1 ([0]) and laser 2 ([1]).
[[nodiscard]] std::array<StripeRegion, 2> find_stripe_regions(const RowPeak* peaks, std::uint8_t count,
                                                              const ExtractionSettings& settings);

}  // namespace slv::stripe
