#pragma once
// The three reference frames (noisy) with their layout settings, loaded once for the benchmarks.
#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "slv/stripe/settings.hpp"

namespace slv::bench {

struct BenchFrame {
    std::string name;  // reference folder
    cv::Mat image;     // CV_8UC1, 1280 x 1024
    stripe::ExtractionSettings settings;
    // Copies of the image, far more bytes than any cache holds: a benchmark stepping through them
    // reads every frame from memory, as the camera's frames arrive (see kStreamBytes).
    std::vector<cv::Mat> stream;
};

inline constexpr std::size_t kStreamBytes = std::size_t{256} << 20;

// Reads <SLV_REFERENCE_DIR>/frames/<name>/frame_0000.pgm; throws std::runtime_error if missing.
[[nodiscard]] std::vector<BenchFrame> load_reference_frames();

}  // namespace slv::bench
