#include "pgm_mat.hpp"

#include <cctype>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace slv::opencv_reference {
namespace {

// Next header number, skipping white space and '#' comments.
int header_number(const std::vector<char>& bytes, std::size_t& pos, const std::string& path) {
    while (pos < bytes.size()) {
        const auto c = static_cast<unsigned char>(bytes[pos]);
        if (c == '#') {
            while (pos < bytes.size() && bytes[pos] != '\n') {
                ++pos;
            }
        } else if (std::isspace(c) != 0) {
            ++pos;
        } else {
            break;
        }
    }
    int value = 0;
    const std::size_t start = pos;
    while (pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[pos])) != 0 && value < 100000) {
        value = value * 10 + (bytes[pos] - '0');
        ++pos;
    }
    if (pos == start) {
        throw std::runtime_error(path + ": malformed PGM header");
    }
    return value;
}

}  // namespace

cv::Mat read_pgm(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
        throw std::runtime_error(path + ": cannot open");
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] != '5') {
        throw std::runtime_error(path + ": not a binary PGM (P5)");
    }
    std::size_t pos = 2;
    const int width = header_number(bytes, pos, path);
    const int height = header_number(bytes, pos, path);
    const int maxval = header_number(bytes, pos, path);
    if (width <= 0 || height <= 0 || maxval != 255) {
        throw std::runtime_error(path + ": PGM must have a positive size and maxval 255");
    }
    ++pos;  // the single white-space byte after maxval
    const auto size = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (bytes.size() - pos != size) {
        throw std::runtime_error(path + ": PGM pixel data has the wrong length");
    }
    cv::Mat image(height, width, CV_8UC1);
    std::copy(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.end(), image.ptr<char>(0));
    return image;
}

image::ImageView image_view(const cv::Mat& image) {
    CV_Assert(image.type() == CV_8UC1 && image.cols <= image::kMaxWidth && image.rows <= image::kMaxHeight);
    return image::ImageView{image.ptr<std::uint8_t>(0), static_cast<std::uint16_t>(image.cols),
                            static_cast<std::uint16_t>(image.rows), static_cast<std::uint32_t>(image.step[0])};
}

}  // namespace slv::opencv_reference
