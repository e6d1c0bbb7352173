#pragma once
// Binary PGM (P5, maxval 255) reading and writing: single frames for tools and tests.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "slv/image/image_view.hpp"

namespace slv::io {

// An owned 8-bit monochrome image, row-major, no padding (pixels[v * width + u]).
struct GrayImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;

    GrayImage() = default;
    GrayImage(int w, int h, std::uint8_t fill = 0);

    [[nodiscard]] std::uint8_t at(int u, int v) const { return pixels[index(u, v)]; }
    [[nodiscard]] std::uint8_t& at(int u, int v) { return pixels[index(u, v)]; }

    // A view for the shared code (stride = width). Throws std::logic_error if the sizes do not
    // fit ImageView's 16-bit fields or pixels.size() != width * height.
    [[nodiscard]] slv::image::ImageView view() const;

    friend bool operator==(const GrayImage&, const GrayImage&) = default;

private:
    [[nodiscard]] std::size_t index(int u, int v) const {
        return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
    }
};

// Parses a P5 image with maxval 255; '#' comments are accepted anywhere in the header.
// `source_name` only labels the error messages. Throws std::runtime_error naming the source and
// the fault: wrong magic, truncated header or data, bad size (each side 1..65535, what ImageView
// holds), maxval != 255, trailing bytes. Allocates only after the data is known to be there.
[[nodiscard]] GrayImage parse_pgm(std::span<const std::uint8_t> bytes, const std::string& source_name);

// Reads a file with parse_pgm; throws std::runtime_error if it cannot be opened or is larger than
// kMaxPgmFileBytes (checked before anything is read).
inline constexpr std::uintmax_t kMaxPgmFileBytes = 64u * 1024u * 1024u;
[[nodiscard]] GrayImage read_pgm(const std::filesystem::path& path);

// Encodes as "P5\n<w> <h>\n255\n" + pixels; throws std::runtime_error if the image is malformed.
[[nodiscard]] std::vector<std::uint8_t> encode_pgm(const GrayImage& image);

// Writes encode_pgm(image); throws std::runtime_error naming the file if writing fails.
void write_pgm(const std::filesystem::path& path, const GrayImage& image);

}  // namespace slv::io
