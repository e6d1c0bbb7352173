// The shared option checks of the tools (host-tools/common) and their checked output writing.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"
#include "temp_dir.hpp"

using slv::tools::check_finite_in;
using slv::tools::check_input_file;

TEST_CASE("finite_in refuses NaN, infinities, non-numbers and values out of range", "[cli]") {
    CHECK(check_finite_in("0.45", 0.1, 3.0).empty());
    CHECK(check_finite_in("0.1", 0.1, 3.0).empty());
    CHECK(check_finite_in("3", 0.1, 3.0).empty());
    // CLI::Range lets NaN through: every comparison with it is false.
    CHECK_THAT(check_finite_in("nan", 0.1, 3.0), Catch::Contains("not finite"));
    CHECK_THAT(check_finite_in("NaN", 0.1, 3.0), Catch::Contains("not finite"));
    CHECK_THAT(check_finite_in("inf", 0.1, 3.0), Catch::Contains("not finite"));
    CHECK_THAT(check_finite_in("-infinity", 0.1, 3.0), Catch::Contains("not finite"));
    CHECK_THAT(check_finite_in("1e999", 0.1, 3.0), Catch::Contains("not finite"));
    CHECK_THAT(check_finite_in("3.01", 0.1, 3.0), Catch::Contains("out of range"));
    CHECK_THAT(check_finite_in("0.05", 0.1, 3.0), Catch::Contains("a finite number from 0.1 to 3"));
    CHECK_THAT(check_finite_in("0.4m", 0.1, 3.0), Catch::Contains("not a number"));
    CHECK_THAT(check_finite_in("", 0.1, 3.0), Catch::Contains("empty"));
}

TEST_CASE("the path checks refuse a missing file and a directory where a file is expected", "[cli]") {
    const slv::test::TempDir dir("slv_cli_checks");
    std::ofstream(dir / "file.txt") << "x";
    CHECK(check_input_file((dir / "file.txt").string()).empty());
    CHECK_THAT(check_input_file((dir / "none.txt").string()), Catch::Contains("no such file"));
    CHECK_THAT(check_input_file(dir.path().string()), Catch::Contains("is a directory"));

    std::string out = (dir / "report.json").string();
    CHECK(slv::tools::output_file()(out).empty());
    std::string in_missing_dir = (dir / "no-dir" / "report.json").string();
    CHECK_THAT(slv::tools::output_file()(in_missing_dir), Catch::Contains("does not exist"));
    std::string a_directory = dir.path().string();
    CHECK_THAT(slv::tools::output_file()(a_directory), Catch::Contains("is a directory"));
    std::string stem = (dir / "survey").string();
    CHECK(slv::tools::output_stem()(stem).empty());
    std::string stem_in_missing_dir = (dir / "no-dir" / "survey").string();
    CHECK_THAT(slv::tools::output_stem()(stem_in_missing_dir), Catch::Contains("does not exist"));
}

TEST_CASE("write_text_file reports the file and the reason when it cannot write", "[cli]") {
    const slv::test::TempDir dir("slv_cli_write");
    slv::tools::write_text_file(dir / "ok.txt", "hello\n");
    std::ifstream in(dir / "ok.txt");
    std::stringstream text;
    text << in.rdbuf();
    CHECK(text.str() == "hello\n");

    const auto missing = dir / "no-dir" / "r.json";
    CHECK_THROWS_WITH(slv::tools::write_text_file(missing, "{}"),
                      Catch::Contains(missing.string()) && Catch::Contains("No such file or directory"));
    // A full disk: the open succeeds, the bytes fail at the flush.
    CHECK_THROWS_WITH(slv::tools::write_text_file("/dev/full", "{}"),
                      Catch::Contains("/dev/full") && Catch::Contains("No space left on device"));
    CHECK_THROWS_WITH(slv::tools::write_text_file(dir.path(), "{}"), Catch::Contains("Is a directory"));
}
