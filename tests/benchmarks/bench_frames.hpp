#pragma once
// The three reference frames (noisy) with the extraction settings and sheet tables derived from
// each frame's calibration, loaded once for the benchmarks.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "slv/calibration/extraction_settings.hpp"
#include "slv/stripe/settings.hpp"
#include "slv/stripe/sheet_geometry.hpp"

namespace slv::bench {

struct BenchFrame {
    std::string name;  // reference folder
    cv::Mat image;     // CV_8UC1, 1280 x 1024
    stripe::ExtractionSettings settings;
    // The sheet tables the geometry points into (shared: BenchFrame is copied and moved).
    std::shared_ptr<const calibration::ExtractionSetup> setup;
    stripe::SheetGeometry geometry;
    // Copies of the image, far more bytes than any cache holds: a benchmark stepping through them
    // reads every frame from memory, as the camera's frames arrive (see kStreamBytes).
    std::vector<cv::Mat> stream;
};

inline constexpr std::size_t kStreamBytes = std::size_t{256} << 20;

// Reads <SLV_REFERENCE_DIR>/frames/<name>/frame_0000.pgm; throws std::runtime_error if missing.
[[nodiscard]] std::vector<BenchFrame> load_reference_frames();

}  // namespace slv::bench
