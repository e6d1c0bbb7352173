#pragma once
// A golden case (tests/golden/<name>.expected) as the firmware tests feed it to a frame loop on the
// fake board: its settings, both stored sheet tables' bytes, and its frame.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "../../firmware/core/loop_settings.hpp"
#include "../unit/golden_io.hpp"

namespace slv::test::firmware {

struct GoldenInput {
    slv::firmware::LoopSettings settings{};
    std::vector<std::uint8_t> tables[2];
    golden::Frame frame;
};

inline GoldenInput read_golden_input(const std::string& name) {
    const std::string dir = SLV_GOLDEN_DIR;
    GoldenInput in;
    std::string expected;
    REQUIRE(golden::read_text(dir + "/" + name + ".expected", expected));
    REQUIRE(golden::parse_settings(expected, in.settings.extraction));
    std::string t1;
    std::string t2;
    REQUIRE(golden::parse_tables(expected, t1, t2));
    std::string bytes;
    REQUIRE(golden::read_text(dir + "/" + t1, bytes));
    in.tables[0].assign(bytes.begin(), bytes.end());
    REQUIRE(golden::read_text(dir + "/" + t2, bytes));
    in.tables[1].assign(bytes.begin(), bytes.end());
    REQUIRE(golden::read_pgm(dir + "/" + name + ".pgm", in.frame));
    return in;
}

}  // namespace slv::test::firmware
