#pragma once
// Small text helpers shared by the JSON and serial parsers (not part of the public API).
#include <cstdint>
#include <string_view>

namespace slv::navigation::dvl::detail {

// Device times (us since 1970) are refused outside 0..2^53 (the year 2255): the host's sums and
// differences of them then cannot overflow int64, and a float64 holds them exactly.
inline constexpr std::int64_t kMaxDeviceTimeUs = std::int64_t{1} << 53;

// The line without its terminator(s) ("\n", "\r\n", "\r").
inline std::string_view without_line_end(std::string_view line) {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    return line;
}

inline bool is_blank(std::string_view text) {
    return text.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

}  // namespace slv::navigation::dvl::detail
