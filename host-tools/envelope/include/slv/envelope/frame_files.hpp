#pragma once
// A failing frame on disk, so that it can be looked at and replayed: the noisy and the clean image
// (PGM), and a JSON with the case's parameters, why it fails, the statuses, the scene, the camera
// pose and every truth point; each mounting's calibration file beside them (for slv-extract -c).
#include <filesystem>
#include <string>

#include "slv/envelope/summary.hpp"
#include "slv/envelope/sweep.hpp"
#include "slv/sim/render/frame_renderer.hpp"
#include "slv/sim/scene/scene.hpp"

namespace slv::envelope {

// "<mounting>-<sweep>-<index, 3 digits>": the files' common stem.
[[nodiscard]] std::string frame_stem(const FrameRecord& record);

// <dir>/<stem>.pgm, <stem>_clean.pgm, <stem>.json.
void write_frame_files(const std::filesystem::path& dir, const FrameRecord& record, const Case& c,
                       const sim::render::RenderedFrame& frame, const sim::scene::Scene& scene);

// <dir>/<mounting>-calibration.json.
void write_calibration_file(const std::filesystem::path& dir, Mounting mounting);

}  // namespace slv::envelope
