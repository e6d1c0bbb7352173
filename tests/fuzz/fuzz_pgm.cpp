// libFuzzer target: a PGM image (P5 or P2), as slv-extract reads a frame file.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>

#include "slv/io/pgm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        (void)slv::io::parse_pgm(std::span<const std::uint8_t>(data, size), "fuzz input");
    } catch (const std::exception&) {
    }
    return 0;
}
