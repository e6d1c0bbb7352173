#include "slv/protocol/packet_parser.hpp"

#include "slv/checksum/crc32.hpp"
#include "slv/protocol/byte_io.hpp"

namespace slv::protocol {

const char* describe(RejectReason reason) {
    switch (reason) {
        case RejectReason::BadVersion: return "unknown protocol version after a sync";
        case RejectReason::LengthOverMax: return "payload length over the protocol's maximum";
        case RejectReason::BadCrc: return "CRC-32 mismatch";
        case RejectReason::Truncated: return "stream ended inside a frame";
    }
    return "unknown reject reason";
}

void PacketParser::reset() {
    start_ = 0;
    end_ = 0;
    counters_ = ParserCounters{};
}

void PacketParser::skip(std::size_t count) {
    start_ += count;
    counters_.bytes_skipped += count;
}

void PacketParser::reject(RejectReason reason) {
    ++counters_.rejected[static_cast<std::size_t>(reason)];
    skip(1);
}

void PacketParser::compact() {
    std::size_t to = 0;
    for (std::size_t from = start_; from < end_; ++from) buffer_[to++] = buffer_[from];
    end_ = to;
    start_ = 0;
}

bool PacketParser::step() {
    while (start_ < end_) {
        const std::span<const std::uint8_t> bytes(buffer_.data() + start_, end_ - start_);
        if (bytes[0] != kSync0) {
            std::size_t n = 1;
            while (n < bytes.size() && bytes[n] != kSync0) ++n;
            skip(n);
            continue;
        }
        if (bytes.size() < 2) return false;
        if (bytes[1] != kSync1) {
            skip(1);
            continue;
        }
        if (bytes.size() < 3) return false;
        if (bytes[2] != kProtocolVersion) {
            reject(RejectReason::BadVersion);
            continue;
        }
        if (bytes.size() < kHeaderSize) return false;
        const FrameHeader header = read_header(bytes);
        if (header.payload_size > kMaxPayloadSize) {
            reject(RejectReason::LengthOverMax);
            continue;
        }
        const std::size_t frame_size = kFrameOverhead + header.payload_size;
        if (bytes.size() < frame_size) return false;
        const std::size_t covered = kHeaderSize + header.payload_size;
        ByteReader crc_reader(bytes.subspan(covered, kCrcSize));
        if (crc_reader.u32() != checksum::crc32(bytes.first(covered))) {
            reject(RejectReason::BadCrc);
            continue;
        }
        current_ = Packet{header, bytes.subspan(kHeaderSize, header.payload_size)};
        start_ += frame_size;
        ++counters_.packets_accepted;
        return true;
    }
    return false;
}

}  // namespace slv::protocol
