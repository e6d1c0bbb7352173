#pragma once
// The recordings' CRC-32 is the product's one implementation (shared/checksum/crc32.hpp, the
// table-driven variant on the host); these names keep the recording code's spelling.
#include "slv/checksum/crc32.hpp"

namespace slv::recording {

using checksum::crc32;
using checksum::Crc32;
using checksum::crc32_between;
using checksum::crc32_register_update;

}  // namespace slv::recording
