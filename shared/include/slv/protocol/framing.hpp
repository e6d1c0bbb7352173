#pragma once
// The packet protocol's frame (docs/protocol.md): every packet between the sensor and the host,
// on any link, is
//   offset  size  field
//   0       2     sync 0xA5 0x5A
//   2       1     protocol version (kProtocolVersion)
//   3       1     packet type (PacketType; 0x01..0x3F data, 0x40..0x7F commands and replies)
//   4       2     payload length, bytes (<= kMaxPayloadSize)
//   6       4     sequence number (per sender, +1 a packet, wraps)
//   10      n     payload
//   10 + n  4     CRC-32 (slv::checksum) of bytes 0 .. 10 + n - 1
// All fields little endian.
#include <cstddef>
#include <cstdint>
#include <span>

namespace slv::protocol {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderSize = 10;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kFrameOverhead = kHeaderSize + kCrcSize;
// The largest payload: a profile packet of all 1280 columns in the worst encoding (every column
// its own run, profile_packet.hpp: 8 + 1280 x 8 bytes).
inline constexpr std::size_t kMaxPayloadSize = 10248;
inline constexpr std::size_t kMaxFrameSize = kFrameOverhead + kMaxPayloadSize;

// The data packets' type ids (this module's range 0x01..0x3F); commands use 0x40..0x7F.
enum class PacketType : std::uint8_t {
    Feature = 0x01,
    Profile = 0x02,
    Telemetry = 0x03,
};

[[nodiscard]] const char* describe(PacketType type);

enum class FrameError : std::uint8_t {
    None,
    PayloadTooLarge,  // payload longer than kMaxPayloadSize
    OutputTooSmall,   // the output span holds fewer than kFrameOverhead + payload bytes
};

[[nodiscard]] const char* describe(FrameError error);

struct EncodeResult {
    FrameError error;
    std::size_t size;  // bytes written; 0 unless error is None
};

// Writes one frame of `payload` into `out`.
[[nodiscard]] EncodeResult encode_frame(std::uint8_t type, std::uint32_t sequence, std::span<const std::uint8_t> payload,
                                        std::span<std::uint8_t> out);

// The header's fields as read from the wire.
struct FrameHeader {
    std::uint8_t version = 0;
    std::uint8_t type = 0;
    std::uint16_t payload_size = 0;
    std::uint32_t sequence = 0;
};

// Reads the header of `bytes` (at least kHeaderSize of them, starting at the sync); checks nothing.
[[nodiscard]] FrameHeader read_header(std::span<const std::uint8_t> bytes);

// A payload's decoder's answer: which field is wrong, if one is.
enum class PayloadStatus : std::uint8_t {
    Ok,
    TooShort,      // fewer bytes than the layout of this version needs
    BadValue,      // a field holds a value out of its range (an unknown enum value, a count beyond its maximum)
    Inconsistent,  // fields disagree with each other (e.g. runs overlapping or leaving the image)
    TooLarge,      // encoding: the values need more bytes than the output holds
};

[[nodiscard]] const char* describe(PayloadStatus status);

struct PayloadResult {
    PayloadStatus status;
    const char* field;  // the field at fault, nullptr when Ok
    std::size_t size;   // encode: bytes written; decode: bytes read (a longer payload's rest is ignored)
};

}  // namespace slv::protocol
