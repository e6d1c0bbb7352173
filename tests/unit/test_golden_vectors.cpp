// Golden vectors: stored frames and the expected extraction results, reproduced bit for bit by the
// host build and by the Cortex-M7 build under QEMU (same source, files read through semihosting).
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "golden_io.hpp"

using namespace slv;

namespace {

std::string first_difference(const std::string& expected, const std::string& actual) {
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < expected.size() && i < actual.size(); ++i) {
        if (expected[i] != actual[i]) {
            const std::size_t end = expected.find('\n', i);
            return "expected: " + expected.substr(line_start, end - line_start) + "\n  actual: " +
                   actual.substr(line_start, actual.find('\n', i) - line_start);
        }
        if (expected[i] == '\n') {
            line_start = i + 1;
        }
    }
    return expected.size() == actual.size() ? "" : "lengths differ";
}

}  // namespace

TEST_CASE("golden vectors are reproduced bit for bit", "[golden]") {
    const std::string golden_dir = SLV_GOLDEN_DIR;
    std::string manifest;
    REQUIRE(test::golden::read_text(golden_dir + "/manifest.txt", manifest));
    std::size_t start = 0;
    int cases = 0;
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    while (start < manifest.size()) {
        const std::size_t end = manifest.find('\n', start);
        const std::string name = manifest.substr(start, end - start);
        start = end == std::string::npos ? manifest.size() : end + 1;
        if (name.empty()) {
            continue;
        }
        ++cases;
        INFO("golden case " << name);
        std::string expected;
        REQUIRE(test::golden::read_text(golden_dir + "/" + name + ".expected", expected));
        const std::string frame_path = test::golden::frame_path(expected, golden_dir, SLV_REFERENCE_DIR);
        REQUIRE(!frame_path.empty());
        INFO("frame " << frame_path);
        stripe::ExtractionSettings settings;
        REQUIRE(test::golden::parse_settings(expected, settings));
        std::string table1;
        std::string table2;
        REQUIRE(test::golden::parse_tables(expected, table1, table2));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table1, tables[0]));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table2, tables[1]));
        REQUIRE(extractor->configure(settings, stripe::SheetGeometry{{&tables[0], &tables[1]}}).ok);
        test::golden::Frame frame;
        REQUIRE(test::golden::read_pgm(frame_path, frame));
        const std::string actual = test::golden::format_result(extractor->extract(frame.view()), frame.width);
        const std::size_t result_at = expected.find("\nresult\n");
        REQUIRE(result_at != std::string::npos);
        const std::string expected_result = expected.substr(result_at + 1);
        INFO(first_difference(expected_result, actual));
        CHECK(actual == expected_result);
    }
    REQUIRE(cases >= 12);
}
