#pragma once
// The host's command frames to the device (docs/protocol-commands.md): each command encoded with
// the shared encoder and framed with the host's own sequence numbers; a compact table as the
// upload's begin (size and CRC-32), chunks in order, and commit.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "slv/protocol/commands.hpp"

namespace slv::device {

class CommandWriter {
public:
    // One framed command. Throws std::invalid_argument naming the command if it cannot be encoded.
    [[nodiscard]] std::vector<std::uint8_t> frame(const protocol::Command& command);

    // The frames of an upload of `table_bytes` (a stored compact table) to laser `laser` (0, 1) in
    // chunks of at most `chunk_bytes` (1..kMaxChunkBytes): begin, the chunks, commit. Throws
    // std::invalid_argument for a chunk size out of range, an empty or oversized table, a bad laser.
    [[nodiscard]] std::vector<std::vector<std::uint8_t>> table_upload(int laser, std::span<const std::uint8_t> table_bytes,
                                                                      std::size_t chunk_bytes = protocol::kMaxChunkBytes);

    [[nodiscard]] std::uint32_t next_sequence() const { return sequence_; }

private:
    std::uint32_t sequence_ = 0;
};

}  // namespace slv::device
