// libFuzzer target: one line from the DVL A50's TCP JSON protocol (docs/dvl.md).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slv/navigation/dvl/json_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view line(reinterpret_cast<const char*>(data), size);
    // The parser reports every problem as a Rejection; it must not throw.
    (void)slv::navigation::dvl::parse_json_line(line, 1'767'225'600'000'000);
    return 0;
}
