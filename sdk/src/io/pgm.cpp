#include "slv/io/pgm.hpp"

#include "slv/io/stream_error.hpp"

#include <cerrno>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace slv::io {

GrayImage::GrayImage(int w, int h, std::uint8_t fill)
    : width(w), height(h),
      pixels(static_cast<std::size_t>(w < 0 ? 0 : w) * static_cast<std::size_t>(h < 0 ? 0 : h), fill) {
    if (w < 0 || h < 0) throw std::invalid_argument("GrayImage: negative size");
}

slv::image::ImageView GrayImage::view() const {
    constexpr int kMax16 = std::numeric_limits<std::uint16_t>::max();
    if (width < 0 || height < 0 || width > kMax16 || height > kMax16)
        throw std::logic_error("GrayImage::view: size does not fit ImageView");
    if (pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
        throw std::logic_error("GrayImage::view: pixels.size() != width * height");
    slv::image::ImageView v;
    v.pixels = pixels.data();
    v.width = static_cast<std::uint16_t>(width);
    v.height = static_cast<std::uint16_t>(height);
    v.stride = static_cast<std::uint32_t>(width);
    return v;
}

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
    throw std::runtime_error("PGM '" + source + "': " + what);
}

bool is_space(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Cursor over the header: skips whitespace and comments, reads decimal fields.
struct HeaderReader {
    std::span<const std::uint8_t> bytes;
    const std::string& source;
    std::size_t pos = 0;

    void skip_space_and_comments() {
        while (pos < bytes.size()) {
            if (is_space(bytes[pos])) {
                ++pos;
            } else if (bytes[pos] == '#') {
                while (pos < bytes.size() && bytes[pos] != '\n' && bytes[pos] != '\r') ++pos;
            } else {
                return;
            }
        }
    }

    long read_field(const char* name) {
        skip_space_and_comments();
        if (pos >= bytes.size()) fail(source, std::string("truncated header (missing ") + name + ")");
        if (bytes[pos] < '0' || bytes[pos] > '9')
            fail(source, std::string("bad header: ") + name + " is not a decimal number");
        long value = 0;
        while (pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9') {
            value = value * 10 + (bytes[pos] - '0');
            if (value > 65'535) fail(source, std::string("bad header: ") + name + " is above 65535");
            ++pos;
        }
        if (pos >= bytes.size()) fail(source, std::string("truncated header (after ") + name + ")");
        if (!is_space(bytes[pos]) && bytes[pos] != '#')
            fail(source, std::string("bad header: junk after ") + name);
        return value;
    }
};

}  // namespace

GrayImage parse_pgm(std::span<const std::uint8_t> bytes, const std::string& source_name) {
    if (bytes.size() < 2) fail(source_name, "truncated (no magic number)");
    if (bytes[0] != 'P' || bytes[1] != '5') {
        if (bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
            fail(source_name, std::string("wrong magic 'P") + static_cast<char>(bytes[1]) + "' (only binary P5 is supported)");
        fail(source_name, "wrong magic (expected 'P5')");
    }
    HeaderReader header{bytes, source_name, 2};
    if (header.pos >= bytes.size()) fail(source_name, "truncated header (nothing after magic)");
    if (!is_space(bytes[header.pos]) && bytes[header.pos] != '#') fail(source_name, "bad header: junk after magic");
    const long width = header.read_field("width");
    const long height = header.read_field("height");
    const long maxval = header.read_field("maxval");
    if (width <= 0 || height <= 0)
        fail(source_name, "bad size " + std::to_string(width) + " x " + std::to_string(height));
    if (maxval != 255) fail(source_name, "maxval " + std::to_string(maxval) + " != 255 (only 8-bit images are supported)");
    // Exactly one whitespace byte separates maxval from the data (a comment here is not allowed).
    if (!is_space(bytes[header.pos])) fail(source_name, "bad header: no whitespace after maxval");
    const std::size_t data_start = header.pos + 1;

    const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    const std::size_t available = bytes.size() - data_start;
    if (available < expected)
        fail(source_name, "truncated data: " + std::to_string(available) + " of " + std::to_string(expected) +
                              " pixel bytes for " + std::to_string(width) + " x " + std::to_string(height));
    if (available > expected)
        fail(source_name, "size mismatch: " + std::to_string(available - expected) + " bytes after the " +
                              std::to_string(width) + " x " + std::to_string(height) + " pixels");

    GrayImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    image.pixels.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_start), bytes.end());
    return image;
}

GrayImage read_pgm(const std::filesystem::path& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) fail(path.string(), "cannot open for reading: " + ec.message());
    if (size > kMaxPgmFileBytes) {
        fail(path.string(), std::to_string(size) + " bytes is larger than the " + std::to_string(kMaxPgmFileBytes) +
                                " bytes a frame may have (8192 x 8192 pixels)");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path.string(), "cannot open for reading");
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) fail(path.string(), "read error (changed while being read?)");
    return parse_pgm(bytes, path.string());
}

std::vector<std::uint8_t> encode_pgm(const GrayImage& image) {
    if (image.width <= 0 || image.height <= 0) throw std::runtime_error("encode_pgm: empty image");
    if (image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
        throw std::runtime_error("encode_pgm: pixels.size() != width * height");
    const std::string header = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
    std::vector<std::uint8_t> bytes(header.begin(), header.end());
    bytes.insert(bytes.end(), image.pixels.begin(), image.pixels.end());
    return bytes;
}

void write_pgm(const std::filesystem::path& path, const GrayImage& image) {
    const std::vector<std::uint8_t> bytes = encode_pgm(image);
    errno = 0;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) fail(path.string(), "cannot open for writing: " + stream_failure_reason(out, errno));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) fail(path.string(), "write error: " + stream_failure_reason(out, errno));
}

}  // namespace slv::io
