#include "slv/tools/cli_checks.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace slv::tools {

namespace fs = std::filesystem;

namespace {

std::string shortest(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

std::string check_finite_in(const std::string& value, double min, double max) {
    const std::string wanted = "a finite number from " + shortest(min) + " to " + shortest(max);
    if (value.empty()) return "empty value: give " + wanted;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end != value.c_str() + value.size()) return "'" + value + "' is not a number: give " + wanted;
    if (!std::isfinite(v)) return "'" + value + "' is not finite: give " + wanted;
    if (v < min || v > max) return "'" + value + "' is out of range: give " + wanted;
    return {};
}

CLI::Validator finite_in(double min, double max) {
    return CLI::Validator([min, max](std::string& value) { return check_finite_in(value, min, max); },
                          "FINITE in [" + shortest(min) + " - " + shortest(max) + "]");
}

std::string check_input_file(const std::string& value) {
    if (value.empty()) return "empty path: give a file";
    std::error_code ec;
    const fs::file_status status = fs::status(value, ec);
    if (!fs::exists(status)) return "no such file: " + value + " (check the path)";
    if (fs::is_directory(status)) return value + " is a directory: give a file in it";
    return {};
}

CLI::Validator input_file() {
    return CLI::Validator([](std::string& value) { return check_input_file(value); }, "FILE");
}

namespace {

std::string missing_directory(const std::string& value) {
    std::error_code ec;
    const fs::path folder = fs::path(value).parent_path();
    if (!folder.empty() && !fs::is_directory(folder, ec)) {
        return "cannot write " + value + ": its directory " + folder.string() + " does not exist (create it first)";
    }
    return {};
}

}  // namespace

CLI::Validator output_stem() {
    return CLI::Validator(
        [](std::string& value) -> std::string { return value.empty() ? "empty path: give a path to write" : missing_directory(value); },
        "PATH");
}

CLI::Validator output_file() {
    return CLI::Validator(
        [](std::string& value) -> std::string {
            if (value.empty()) return "empty path: give a file to write";
            std::error_code ec;
            const fs::path path(value);
            if (fs::is_directory(path, ec)) return value + " is a directory: give a file name to write";
            return missing_directory(value);
        },
        "PATH");
}

}  // namespace slv::tools
