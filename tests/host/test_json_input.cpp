// The SDK's one parser of outside JSON (slv/io/json_input.hpp): bounded nesting, errors that name
// the source and the field.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "slv/io/json_input.hpp"
#include "temp_dir.hpp"

using slv::io::JsonInputError;

TEST_CASE("JSON input: 64 levels are read, 65 are refused without recursion", "[json][robustness]") {
    const auto nested = [](std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); };
    CHECK_NOTHROW(slv::io::parse_json(nested(64), "ok"));
    CHECK_THROWS_WITH(slv::io::parse_json(nested(65), "deep.json"), Catch::StartsWith("deep.json: JSON nested deeper than 64 levels"));
    // 200,000 levels overflowed the stack in nlohmann's recursive copy of the parsed document.
    CHECK_THROWS_AS(slv::io::parse_json(nested(200'000), "very deep"), JsonInputError);
    CHECK_THROWS_AS(slv::io::parse_ordered_json(nested(200'000), "very deep"), JsonInputError);
}

TEST_CASE("JSON input: an error names the field it happened in", "[json][robustness]") {
    CHECK_THROWS_WITH(slv::io::parse_json(R"({"a": {"b": [1, 2, 1e999]}})", "x.json"),
                      Catch::Contains("x.json") && Catch::Contains("a.b[2]") && Catch::Contains("finite"));
    CHECK_THROWS_WITH(slv::io::parse_json(R"({"a": [{"c": 1}, {"d": tru}]})", "y.json"),
                      Catch::Contains("y.json") && Catch::Contains("a[1].d") && Catch::Contains("not valid JSON"));
}

TEST_CASE("JSON input: files are named, missing ones too", "[json][robustness]") {
    slv::test::TempDir dir("slv_json");
    {
        std::ofstream out(dir / "doc.json");
        out << R"({"k": [1, 2, 3]})";
    }
    CHECK(slv::io::read_json_file(dir / "doc.json").at("k").size() == 3);
    CHECK_THROWS_WITH(slv::io::read_json_file(dir / "absent.json"), Catch::Contains("absent.json") && Catch::Contains("cannot open"));
}
