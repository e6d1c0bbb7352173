#pragma once
// The tests use the SDK's PGM reader and writer under their own namespace.
#include "slv/io/pgm.hpp"

namespace slv::test {
using io::encode_pgm;
using io::GrayImage;
using io::parse_pgm;
using io::read_pgm;
using io::write_pgm;
}  // namespace slv::test
