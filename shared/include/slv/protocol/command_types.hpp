#pragma once
// Packet type ids of the command / reply packets (docs/protocol-commands.md). The framing's own
// packets (features, profiles, telemetry) use 0x01..0x3F (framing.hpp); commands use 0x40..0x5F
// and the reply to command c has type c + 0x20 (0x60..0x7F), so a reply names its command.
#include <cstdint>

namespace slv::protocol {

enum class CommandType : std::uint8_t {
    GetDeviceInfo = 0x40,
    GetSetting = 0x41,
    SetSetting = 0x42,
    GetAllSettings = 0x43,
    TableBegin = 0x44,
    TableChunk = 0x45,
    TableCommit = 0x46,
    StartStreaming = 0x47,
    StopStreaming = 0x48,
    TimeSync = 0x49,
};

inline constexpr std::uint8_t kFirstCommandType = 0x40;
inline constexpr std::uint8_t kLastCommandType = 0x5F;
inline constexpr std::uint8_t kReplyTypeOffset = 0x20;

[[nodiscard]] constexpr bool is_command_type(std::uint8_t type) { return type >= kFirstCommandType && type <= kLastCommandType; }
[[nodiscard]] constexpr bool is_reply_type(std::uint8_t type) {
    return type >= kFirstCommandType + kReplyTypeOffset && type <= kLastCommandType + kReplyTypeOffset;
}
[[nodiscard]] constexpr std::uint8_t reply_type(CommandType command) {
    return static_cast<std::uint8_t>(static_cast<std::uint8_t>(command) + kReplyTypeOffset);
}
// Whether `type` (a command type byte) is one this version knows.
[[nodiscard]] constexpr bool is_known_command(std::uint8_t type) {
    return type >= static_cast<std::uint8_t>(CommandType::GetDeviceInfo) && type <= static_cast<std::uint8_t>(CommandType::TimeSync);
}

[[nodiscard]] const char* describe(CommandType command);

}  // namespace slv::protocol
