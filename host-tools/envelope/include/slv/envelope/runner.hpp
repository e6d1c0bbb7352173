#pragma once
// Runs sweeps: every case rendered by the simulator, both its clean and its noisy image extracted
// by the SDK's SensorExtractor (from the calibration alone: never the truth's altitude, pose or
// pipe), both scored against the case's truth. Cases run on several threads; each case depends
// only on itself, so the records are the same whatever the threading.
#include <cstddef>
#include <functional>
#include <vector>

#include "slv/envelope/summary.hpp"
#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

struct RunOptions {
    int threads = 2;
    // Give every image's extraction the modelled DVL altitude (dvl_hint.hpp) as its depth hint.
    bool dvl_hint = false;
    // Called on the calling thread about every 100 ms and at the end with the frames done.
    std::function<void(std::size_t done, std::size_t total)> progress;
};

// Records in sweep order, then case order. Throws the first error a case raised.
[[nodiscard]] std::vector<FrameRecord> run_sweeps(const std::vector<Sweep>& sweeps, const RunOptions& options);

}  // namespace slv::envelope
