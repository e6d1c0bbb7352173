#pragma once
// Command and reply payloads (docs/protocol-commands.md): what goes inside a framed packet of a
// command type (command_types.hpp) or of its reply type. Little endian, written and read byte by
// byte, so that the device and the host produce the same bytes. Fixed sizes, no heap.
//
// A reply starts with a 6-byte head (command, status, problem, upload status, field, reason
// length), then the reason text, then - only when the status is Ok - the command's own body.
#include <cstddef>
#include <cstdint>
#include <span>

#include "slv/protocol/command_types.hpp"
#include "slv/protocol/setting_ids.hpp"
#include "slv/protocol/table_upload.hpp"

namespace slv::protocol {

inline constexpr std::size_t kMaxSerialBytes = 32;                                            // serial number, ASCII
inline constexpr std::size_t kMaxBuildIdBytes = 40;                                           // build id, ASCII (a git hash in hex fits)
inline constexpr std::size_t kMaxReasonBytes = 96;                                            // a refusal's reason text
inline constexpr std::size_t kMaxChunkBytes = 512;                                            // table bytes in one chunk
inline constexpr std::size_t kMaxCommandPayload = 5 + kMaxChunkBytes;                         // a full chunk
inline constexpr std::size_t kMaxReplyPayload = 6 + kMaxReasonBytes + 1 + 5 * kSettingCount;  // get-all with a reason

// What the host asks to be streamed (bit flags).
inline constexpr std::uint8_t kStreamFeatures = 0x01;
inline constexpr std::uint8_t kStreamProfiles = 0x02;
inline constexpr std::uint8_t kStreamKnown = kStreamFeatures | kStreamProfiles;

// Why a reply is not Ok.
enum class ReplyStatus : std::uint8_t {
    Ok = 0,
    UnknownCommand = 1,  // the command type is not one this device knows
    BadPayload = 2,      // the payload does not decode (problem says how)
    Refused = 3,         // the command decoded but the device would not do it (field / upload / reason say why)
};

// How a payload fails to decode.
enum class PayloadProblem : std::uint8_t {
    None = 0,
    Truncated = 1,       // fewer bytes than the command's layout
    Oversize = 2,        // more bytes than the layout (or than a chunk / string may hold)
    UnknownSetting = 3,  // a setting id this version does not know
    BadValue = 4,        // a field outside its encoding (stream flags, laser, string length, enum)
    UnknownType = 5,     // not a command (or not a reply) type
};

[[nodiscard]] const char* describe(ReplyStatus status);
[[nodiscard]] const char* describe(PayloadProblem problem);

// ---- Commands ----------------------------------------------------------------------------------

// GetDeviceInfo, GetAllSettings, StopStreaming: no payload.
struct GetSettingCommand {  // 1 byte: id u8
    std::uint8_t id = 0;
};
struct SetSettingCommand {  // 5 bytes: id u8, value u32
    std::uint8_t id = 0;
    std::uint32_t value = 0;
};
struct TableBeginCommand {  // 9 bytes: laser u8, total_bytes u32, crc32 u32
    std::uint8_t laser = 0;
    std::uint32_t total_bytes = 0;
    std::uint32_t crc32 = 0;
};
struct TableChunkCommand {  // 4 + n bytes: offset u32, then n = 1..kMaxChunkBytes table bytes
    std::uint32_t offset = 0;
    std::uint16_t length = 0;
    std::uint8_t bytes[kMaxChunkBytes] = {};
};
struct TableCommitCommand {  // 1 byte: laser u8
    std::uint8_t laser = 0;
};
struct StartStreamingCommand {  // 1 byte: streams u8 (kStreamFeatures | kStreamProfiles, not 0)
    std::uint8_t streams = 0;
};
struct TimeSyncCommand {  // 4 bytes: host_sequence u32
    std::uint32_t host_sequence = 0;
};

// A decoded command: `type` says which member holds it.
struct Command {
    CommandType type = CommandType::GetDeviceInfo;
    GetSettingCommand get_setting;
    SetSettingCommand set_setting;
    TableBeginCommand table_begin;
    TableChunkCommand table_chunk;
    TableCommitCommand table_commit;
    StartStreamingCommand start_streaming;
    TimeSyncCommand time_sync;
};

// Writes the payload of `command` into `out`; returns its size, 0 if it does not fit or the
// command cannot be encoded (a chunk of 0 or more than kMaxChunkBytes bytes).
[[nodiscard]] std::size_t encode_command(const Command& command, std::span<std::uint8_t> out);
// Reads the payload of a packet of type `type`; `out` is meaningful only on None.
[[nodiscard]] PayloadProblem decode_command(std::uint8_t type, std::span<const std::uint8_t> payload, Command& out);

// ---- Replies -----------------------------------------------------------------------------------

struct DeviceInfo {  // 1 + s serial, fw major u8, minor u8, patch u16, protocol u16, 1 + b build id
    std::uint8_t serial_length = 0;
    char serial[kMaxSerialBytes] = {};
    std::uint8_t firmware_major = 0;
    std::uint8_t firmware_minor = 0;
    std::uint16_t firmware_patch = 0;
    std::uint16_t protocol_version = 0;
    std::uint8_t build_id_length = 0;
    char build_id[kMaxBuildIdBytes] = {};
};
struct SettingValue {  // 5 bytes: id u8, value u32
    std::uint8_t id = 0;
    std::uint32_t value = 0;
};
struct AllSettings {  // 1 + 5 n bytes: count u8, then n (id u8, value u32) in id order
    std::uint8_t count = 0;
    SettingValue values[kSettingCount] = {};
};
struct UploadProgress {  // 9 bytes: laser u8, received u32, total u32
    std::uint8_t laser = 0;
    std::uint32_t received = 0;
    std::uint32_t total = 0;
};
struct StreamingState {  // 1 byte: streams u8 now on
    std::uint8_t streams = 0;
};
struct TimeSyncReply {  // 20 bytes: host_sequence u32, device_receive_us u64, device_reply_us u64
    std::uint32_t host_sequence = 0;
    std::uint64_t device_receive_us = 0;
    std::uint64_t device_reply_us = 0;
};

// A reply: the head for every command, then the body of `command` when status is Ok.
struct Reply {
    CommandType command = CommandType::GetDeviceInfo;
    ReplyStatus status = ReplyStatus::Ok;
    PayloadProblem problem = PayloadProblem::None;  // BadPayload: how
    UploadStatus upload = UploadStatus::Ok;         // Refused by the table receiver: why
    std::uint8_t field = kNoSetting;                // Refused setting: the field at fault (SettingId)
    std::uint8_t reason_length = 0;                 // Refused: the reason as text (validate()'s or describe()'s)
    char reason[kMaxReasonBytes] = {};

    DeviceInfo device_info;          // GetDeviceInfo
    SettingValue setting;            // GetSetting, SetSetting (the value now in use)
    AllSettings all_settings;        // GetAllSettings
    UploadProgress upload_progress;  // TableBegin, TableChunk, TableCommit
    StreamingState streaming;        // StartStreaming, StopStreaming
    TimeSyncReply time_sync;         // TimeSync
};

// Copies text (up to `capacity` bytes, cut there) into a fixed string field; returns the length.
std::uint8_t set_text(char* field, std::size_t capacity, const char* text);

[[nodiscard]] std::size_t encode_reply(const Reply& reply, std::span<std::uint8_t> out);
// Reads the payload of a packet of reply type `type` (command type + 0x20).
[[nodiscard]] PayloadProblem decode_reply(std::uint8_t type, std::span<const std::uint8_t> payload, Reply& out);

}  // namespace slv::protocol
