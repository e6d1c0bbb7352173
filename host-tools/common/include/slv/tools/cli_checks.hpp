#pragma once
// Validators the tools attach to their command-line options, so that a bad value is refused
// before any work, with the option named (CLI11 prefixes its message with the option's name).
#include <string>

#include <CLI/CLI.hpp>

namespace slv::tools {

// A finite number in [min, max]. CLI::Range lets "nan" through (every comparison with NaN is
// false); this one refuses NaN and infinities.
[[nodiscard]] CLI::Validator finite_in(double min, double max);

// An existing file that is not a directory (CLI::ExistingFile, with what to do).
[[nodiscard]] CLI::Validator input_file();

// A path a tool can create a file at: not a directory, and its directory exists. Checked before
// the run so that a long run does not end in an unwritable report; the write itself is checked too.
[[nodiscard]] CLI::Validator output_file();

// A path without extension the tool adds its own to (slv-sim's -o): its directory exists.
[[nodiscard]] CLI::Validator output_stem();

// The texts of those checks on `value`: empty if it passes (for paths a tool derives itself).
[[nodiscard]] std::string check_finite_in(const std::string& value, double min, double max);
[[nodiscard]] std::string check_input_file(const std::string& value);

}  // namespace slv::tools
