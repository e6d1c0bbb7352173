#pragma once
// The one way the SDK and its tools parse JSON that comes from outside (files, recordings, device
// lines): nesting is bounded, so that a hostile document cannot exhaust the stack in the
// recursive copy and destruction of nlohmann::json, and every error names where the text came from.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace slv::io {

// Deeper than any document of the project's formats (a calibration nests 4 levels, a scene 6).
inline constexpr int kMaxJsonDepth = 64;
// A JSON file larger than this is refused before it is read (the largest, a scene, is < 1 MiB).
inline constexpr std::uintmax_t kMaxJsonFileBytes = 64u * 1024u * 1024u;

// Bad JSON: not JSON at all, a number out of double's range, nesting deeper than allowed, a file
// too large or unreadable. The message starts with `what` (the file or the record).
class JsonInputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Parses `text`; `what` names the source in the error ("scene file x.json", "record at offset 16").
[[nodiscard]] nlohmann::json parse_json(std::string_view text, const std::string& what, int max_depth = kMaxJsonDepth);
// The same, keeping the members' order (for a reader that reports the first problem in file order).
[[nodiscard]] nlohmann::ordered_json parse_ordered_json(std::string_view text, const std::string& what, int max_depth = kMaxJsonDepth);

// Reads and parses a file (at most kMaxJsonFileBytes). Errors name the file.
[[nodiscard]] nlohmann::json read_json_file(const std::filesystem::path& path, int max_depth = kMaxJsonDepth);

}  // namespace slv::io
