#include "slv/protocol/framing.hpp"

#include "slv/checksum/crc32.hpp"
#include "slv/protocol/byte_io.hpp"

namespace slv::protocol {

const char* describe(PacketType type) {
    switch (type) {
        case PacketType::Feature: return "feature packet";
        case PacketType::Profile: return "profile packet";
        case PacketType::Telemetry: return "telemetry packet";
    }
    return "unknown packet type";
}

const char* describe(FrameError error) {
    switch (error) {
        case FrameError::None: return "no error";
        case FrameError::PayloadTooLarge: return "payload longer than the protocol's maximum payload size";
        case FrameError::OutputTooSmall: return "output buffer smaller than the frame";
    }
    return "unknown frame error";
}

const char* describe(PayloadStatus status) {
    switch (status) {
        case PayloadStatus::Ok: return "ok";
        case PayloadStatus::TooShort: return "payload shorter than its layout";
        case PayloadStatus::BadValue: return "field value out of range";
        case PayloadStatus::Inconsistent: return "fields inconsistent with each other";
        case PayloadStatus::TooLarge: return "payload does not fit the output";
    }
    return "unknown payload status";
}

EncodeResult encode_frame(std::uint8_t type, std::uint32_t sequence, std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) {
    if (payload.size() > kMaxPayloadSize) return {FrameError::PayloadTooLarge, 0};
    const std::size_t size = kFrameOverhead + payload.size();
    if (out.size() < size) return {FrameError::OutputTooSmall, 0};
    ByteWriter writer(out);
    writer.u8(kSync0);
    writer.u8(kSync1);
    writer.u8(kProtocolVersion);
    writer.u8(type);
    writer.u16(static_cast<std::uint16_t>(payload.size()));
    writer.u32(sequence);
    for (const std::uint8_t byte : payload) writer.u8(byte);
    writer.u32(checksum::crc32(out.first(kHeaderSize + payload.size())));
    return {FrameError::None, size};
}

FrameHeader read_header(std::span<const std::uint8_t> bytes) {
    ByteReader reader(bytes.subspan(2));
    FrameHeader header;
    header.version = reader.u8();
    header.type = reader.u8();
    header.payload_size = reader.u16();
    header.sequence = reader.u32();
    return header;
}

}  // namespace slv::protocol
