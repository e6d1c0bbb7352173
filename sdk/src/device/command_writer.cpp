#include "slv/device/command_writer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "slv/checksum/crc32.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/protocol/table_upload.hpp"

namespace slv::device {

std::vector<std::uint8_t> CommandWriter::frame(const protocol::Command& command) {
    std::vector<std::uint8_t> payload(protocol::kMaxCommandPayload);
    const std::size_t size = protocol::encode_command(command, payload);
    // Commands without a payload encode to 0 bytes too: only a chunk can fail (encode_command).
    if (size == 0 && command.type == protocol::CommandType::TableChunk) {
        throw std::invalid_argument(std::string("command ") + describe(command.type) + ": cannot be encoded");
    }
    std::vector<std::uint8_t> out(protocol::kFrameOverhead + size);
    const protocol::EncodeResult r =
        protocol::encode_frame(static_cast<std::uint8_t>(command.type), sequence_, std::span(payload).first(size), out);
    if (r.error != protocol::FrameError::None) {
        throw std::invalid_argument(std::string("command ") + describe(command.type) + ": " + describe(r.error));
    }
    ++sequence_;
    return out;
}

std::vector<std::vector<std::uint8_t>> CommandWriter::table_upload(int laser, std::span<const std::uint8_t> table_bytes,
                                                                   std::size_t chunk_bytes) {
    if (laser != 0 && laser != 1) throw std::invalid_argument("table upload: laser must be 0 or 1, not " + std::to_string(laser));
    if (chunk_bytes == 0 || chunk_bytes > protocol::kMaxChunkBytes) {
        throw std::invalid_argument("table upload: chunk size must be 1.." + std::to_string(protocol::kMaxChunkBytes) + " bytes, not " +
                                    std::to_string(chunk_bytes));
    }
    if (table_bytes.empty() || table_bytes.size() > protocol::kMaxTableBytes) {
        throw std::invalid_argument("table upload: the table must be 1.." + std::to_string(protocol::kMaxTableBytes) + " bytes, not " +
                                    std::to_string(table_bytes.size()));
    }
    std::vector<std::vector<std::uint8_t>> frames;
    protocol::Command c;
    c.type = protocol::CommandType::TableBegin;
    c.table_begin = {static_cast<std::uint8_t>(laser), static_cast<std::uint32_t>(table_bytes.size()), checksum::crc32(table_bytes)};
    frames.push_back(frame(c));
    c.type = protocol::CommandType::TableChunk;
    for (std::size_t at = 0; at < table_bytes.size(); at += chunk_bytes) {
        const std::size_t n = std::min(chunk_bytes, table_bytes.size() - at);
        c.table_chunk.offset = static_cast<std::uint32_t>(at);
        c.table_chunk.length = static_cast<std::uint16_t>(n);
        std::copy_n(table_bytes.data() + at, n, c.table_chunk.bytes);
        frames.push_back(frame(c));
    }
    c.type = protocol::CommandType::TableCommit;
    c.table_commit.laser = static_cast<std::uint8_t>(laser);
    frames.push_back(frame(c));
    return frames;
}

}  // namespace slv::device
