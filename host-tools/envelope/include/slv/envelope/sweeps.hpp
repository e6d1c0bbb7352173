#pragma once
// The envelope's sweeps (the product issue's list) and how a definition becomes the cases of one
// mounting.
#include <cstdint>
#include <string>
#include <vector>

#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

// Every sweep, in report order.
[[nodiscard]] const std::vector<SweepDefinition>& sweep_definitions();
// The definition called `name`; nullptr if there is none.
[[nodiscard]] const SweepDefinition* find_sweep(const std::string& name);

struct SweepOptions {
    double scale = 1.0;        // frames = round(definition.frames * scale), at least 1
    int frames_per_sweep = 0;  // > 0: exactly this many frames per sweep instead
    std::uint64_t seed = 1;    // with the mounting, the sweep's name and the case index: each case's seed
};

[[nodiscard]] int sweep_frames(const SweepDefinition& definition, const SweepOptions& options);

// The cases of `definition` for `mounting`: the swept parameter on an even grid over its range
// (camera heights above the seabed clipped to the depths where both stripes are in the image),
// every other parameter drawn from its range with the case's own seeded generator, so a case is
// the same whatever else is run.
[[nodiscard]] Sweep build_sweep(const SweepDefinition& definition, Mounting mounting, const SweepOptions& options);

}  // namespace slv::envelope
