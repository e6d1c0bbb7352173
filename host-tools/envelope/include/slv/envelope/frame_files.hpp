#pragma once
// Failing frames on disk, so that they can be looked at and replayed: the noisy and the clean image
// (PGM), and a JSON with the case's parameters, why it fails, the statuses, the scene, the camera
// pose and every truth point; each mounting's calibration file beside them (for slv-extract -c).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slv/envelope/summary.hpp"
#include "slv/envelope/sweep.hpp"

namespace slv::envelope {

// "<mounting>-<sweep>-<index, 3 digits>": the files' common stem.
[[nodiscard]] std::string frame_stem(const FrameRecord& record);

// Writes <dir>/<stem>.pgm, <stem>_clean.pgm, <stem>.json of the first `limit_per_sweep` frames
// (0: all) of each sweep and mounting that break a per-frame bound, and the calibration files;
// each frame rendered again from its case (the same seed gives the same bytes). Returns how many
// frames it wrote. `progress` (may be empty) gets the frames written so far and their number.
std::size_t save_failing_frames(const std::filesystem::path& dir, const std::vector<Sweep>& sweeps,
                                const std::vector<FrameRecord>& records, int limit_per_sweep,
                                const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace slv::envelope
