#pragma once
// Binary PGM (P5, maxval 255) frames as cv::Mat, and the core's view of a cv::Mat.
#include <string>

#include <opencv2/core.hpp>

#include "slv/image/image_view.hpp"

namespace slv::opencv_reference {

// Reads a P5 file with maxval 255 ('#' comments allowed in the header) into a CV_8UC1 Mat.
// Throws std::runtime_error naming the file if it cannot be read or is not such a PGM.
[[nodiscard]] cv::Mat read_pgm(const std::string& path);

// A view of a CV_8UC1 Mat for the shared core (no copy; the Mat must outlive the view).
[[nodiscard]] image::ImageView image_view(const cv::Mat& image);

}  // namespace slv::opencv_reference
