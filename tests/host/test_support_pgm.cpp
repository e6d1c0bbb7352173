// Tests of the PGM reader/writer in tests/support.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgm.hpp"
#include "temp_dir.hpp"

using slv::test::GrayImage;

namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string pixels_of(std::size_t n) { return std::string(n, '\x7f'); }

GrayImage gradient(int w, int h) {
    GrayImage img(w, h);
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) img.at(u, v) = static_cast<std::uint8_t>((u * 7 + v * 13) & 0xff);
    return img;
}

// Reading `bytes` from a file must fail with a message naming the file and containing `what`.
void require_refused(const slv::test::TempDir& dir, const std::string& name, const std::string& bytes,
                     const std::string& what) {
    const auto path = dir / name;
    write_bytes(path, bytes);
    try {
        (void)slv::test::read_pgm(path);
        FAIL("read_pgm accepted " << name);
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        INFO(message);
        CHECK(message.find(path.string()) != std::string::npos);
        CHECK(message.find(what) != std::string::npos);
    }
}

}  // namespace

TEST_CASE("PGM round trip through a file", "[support][pgm]") {
    const slv::test::TempDir dir;
    for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{1280, 1024}}) {
        const GrayImage img = gradient(w, h);
        const auto path = dir / ("img_" + std::to_string(w) + ".pgm");
        slv::test::write_pgm(path, img);
        CHECK(std::filesystem::file_size(path) ==
              static_cast<std::uintmax_t>(w * h) + ("P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n").size());
        CHECK(slv::test::read_pgm(path) == img);
    }
}

TEST_CASE("PGM header comments and whitespace are accepted", "[support][pgm]") {
    const std::string bytes = "P5 # a comment after the magic\n# another\n3\t2 # size\n# before maxval\n255\n" +
                              std::string("\x01\x02\x03\x04\x05\x06");
    const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
    const GrayImage img = slv::test::parse_pgm(data, "memory");
    REQUIRE(img.width == 3);
    REQUIRE(img.height == 2);
    CHECK(img.at(0, 0) == 1);
    CHECK(img.at(2, 1) == 6);
}

TEST_CASE("PGM data may start with a whitespace or '#' byte value", "[support][pgm]") {
    // After maxval exactly one whitespace byte; the next bytes are pixels even if they look like text.
    const std::string bytes = std::string("P5\n2 1\n255\n") + "#\n";
    const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
    const GrayImage img = slv::test::parse_pgm(data, "memory");
    CHECK(img.at(0, 0) == '#');
    CHECK(img.at(1, 0) == '\n');
}

TEST_CASE("Corrupt or truncated PGM files are refused with a clear message", "[support][pgm]") {
    const slv::test::TempDir dir;
    require_refused(dir, "empty.pgm", "", "truncated");
    require_refused(dir, "magic_only.pgm", "P5", "truncated header");
    require_refused(dir, "header_cut.pgm", "P5\n1280 10", "truncated header");
    require_refused(dir, "no_maxval.pgm", "P5\n4 4\n", "truncated header (missing maxval)");
    require_refused(dir, "ascii.pgm", "P2\n2 2\n255\n1 2 3 4\n", "wrong magic 'P2'");
    require_refused(dir, "png.pgm", "\x89PNG\r\n\x1a\n", "wrong magic");
    require_refused(dir, "maxval16.pgm", "P5\n2 2\n65535\n" + pixels_of(8), "maxval 65535 != 255");
    require_refused(dir, "maxval100.pgm", "P5\n2 2\n100\n" + pixels_of(4), "maxval 100 != 255");
    require_refused(dir, "zero_size.pgm", "P5\n0 2\n255\n", "bad size");
    require_refused(dir, "letters.pgm", "P5\nab 2\n255\n", "width is not a decimal number");
    require_refused(dir, "short_data.pgm", "P5\n4 3\n255\n" + pixels_of(11), "truncated data: 11 of 12");
    require_refused(dir, "long_data.pgm", "P5\n4 3\n255\n" + pixels_of(13), "size mismatch");
    require_refused(dir, "glued.pgm", "P5\n4 3\n255#\n" + pixels_of(12), "no whitespace after maxval");

    const auto missing = dir / "does_not_exist.pgm";
    CHECK_THROWS_WITH(slv::test::read_pgm(missing), Catch::Contains("cannot open") && Catch::Contains(missing.string()));
}

TEST_CASE("A truncated copy of a valid file is refused", "[support][pgm]") {
    const slv::test::TempDir dir;
    const auto bytes = slv::test::encode_pgm(gradient(64, 48));
    const std::string full(bytes.begin(), bytes.end());
    require_refused(dir, "cut.pgm", full.substr(0, full.size() - 100), "truncated data");
}

TEST_CASE("GrayImage::view describes the pixels", "[support][pgm]") {
    GrayImage img = gradient(17, 5);
    const slv::image::ImageView view = img.view();
    REQUIRE(view.is_valid());
    CHECK(view.width == 17);
    CHECK(view.height == 5);
    CHECK(view.stride == 17);
    CHECK(view.pixels == img.pixels.data());
    CHECK(view.at(16, 4) == img.at(16, 4));
    CHECK(view.at(3, 2) == img.at(3, 2));

    img.pixels.pop_back();
    CHECK_THROWS_AS(img.view(), std::logic_error);
    CHECK_THROWS_AS(slv::test::encode_pgm(img), std::runtime_error);
}

TEST_CASE("PGM: sizes beyond what an image view holds, and oversized files, are refused first", "[support][pgm][robustness]") {
    slv::test::TempDir dir("slv_pgm");
    require_refused(dir, "wide.pgm", "P5\n65536 1\n255\n" + pixels_of(65536), "width is above 65535");
    // A file larger than any frame is refused before a byte of it is read (a sparse file here).
    const auto huge = dir / "huge.pgm";
    write_bytes(huge, "P5\n8192 8193\n255\n");
    std::filesystem::resize_file(huge, slv::io::kMaxPgmFileBytes + 1);
    CHECK_THROWS_WITH(slv::test::read_pgm(huge), Catch::Contains("huge.pgm") && Catch::Contains("larger than"));
}

TEST_CASE("PGM: a failed write gives the system's reason", "[support][pgm][robustness]") {
    CHECK_THROWS_WITH(slv::test::write_pgm("/dev/full", gradient(4, 4)),
                      Catch::Contains("/dev/full") && Catch::Contains("No space left on device"));
}
