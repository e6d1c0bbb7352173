#include "slv/protocol/commands.hpp"

namespace slv::protocol {
namespace {

// Little-endian writing into a fixed span; once a write does not fit, every later one is dropped
// and size() is 0, so a caller checks once at the end.
class Writer {
public:
    explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
    void u8(std::uint32_t v) {
        if (at_ >= out_.size()) {
            failed_ = true;
            return;
        }
        out_[at_++] = static_cast<std::uint8_t>(v);
    }
    void u16(std::uint32_t v) {
        u8(v);
        u8(v >> 8);
    }
    void u32(std::uint32_t v) {
        u16(v);
        u16(v >> 16);
    }
    void u64(std::uint64_t v) {
        u32(static_cast<std::uint32_t>(v));
        u32(static_cast<std::uint32_t>(v >> 32));
    }
    void bytes(const std::uint8_t* data, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) u8(data[i]);
    }
    // Length u8, then the characters.
    void text(const char* data, std::uint8_t length) {
        u8(length);
        for (std::size_t i = 0; i < length; ++i) u8(static_cast<std::uint8_t>(data[i]));
    }
    [[nodiscard]] std::size_t size() const { return failed_ ? 0 : at_; }

private:
    std::span<std::uint8_t> out_;
    std::size_t at_ = 0;
    bool failed_ = false;
};

// Little-endian reading; a read past the end yields 0 and marks the payload truncated.
class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
    std::uint8_t u8() {
        if (at_ >= in_.size()) {
            truncated_ = true;
            return 0;
        }
        return in_[at_++];
    }
    std::uint16_t u16() {
        const std::uint32_t lo = u8();
        return static_cast<std::uint16_t>(lo | (std::uint32_t{u8()} << 8));
    }
    std::uint32_t u32() {
        const std::uint32_t lo = u16();
        return lo | (std::uint32_t{u16()} << 16);
    }
    std::uint64_t u64() {
        const std::uint64_t lo = u32();
        return lo | (std::uint64_t{u32()} << 32);
    }
    // Length u8 then characters into `field` of `capacity`; a longer length is BadValue.
    bool text(char* field, std::size_t capacity, std::uint8_t& length) {
        length = u8();
        if (length > capacity) return false;
        for (std::size_t i = 0; i < length; ++i) field[i] = static_cast<char>(u8());
        for (std::size_t i = length; i < capacity; ++i) field[i] = '\0';
        return true;
    }
    [[nodiscard]] std::size_t remaining() const { return at_ < in_.size() ? in_.size() - at_ : 0; }
    // Truncated if a read ran out, Oversize if bytes are left over.
    [[nodiscard]] PayloadProblem finish() const {
        if (truncated_) return PayloadProblem::Truncated;
        if (remaining() > 0) return PayloadProblem::Oversize;
        return PayloadProblem::None;
    }

private:
    std::span<const std::uint8_t> in_;
    std::size_t at_ = 0;
    bool truncated_ = false;
};

}  // namespace

const char* describe(CommandType command) {
    switch (command) {
        case CommandType::GetDeviceInfo: return "get device info";
        case CommandType::GetSetting: return "get one extraction setting";
        case CommandType::SetSetting: return "set one extraction setting";
        case CommandType::GetAllSettings: return "get all extraction settings";
        case CommandType::TableBegin: return "begin a triangulation table upload";
        case CommandType::TableChunk: return "a chunk of a triangulation table upload";
        case CommandType::TableCommit: return "commit a triangulation table upload";
        case CommandType::StartStreaming: return "start streaming";
        case CommandType::StopStreaming: return "stop streaming";
        case CommandType::TimeSync: return "time sync";
    }
    return "unknown command";
}

const char* describe(ReplyStatus status) {
    switch (status) {
        case ReplyStatus::Ok: return "ok";
        case ReplyStatus::UnknownCommand: return "unknown command";
        case ReplyStatus::BadPayload: return "the command's payload does not decode";
        case ReplyStatus::Refused: return "refused by the device";
    }
    return "unknown reply status";
}

const char* describe(PayloadProblem problem) {
    switch (problem) {
        case PayloadProblem::None: return "ok";
        case PayloadProblem::Truncated: return "payload shorter than its layout";
        case PayloadProblem::Oversize: return "payload longer than its layout";
        case PayloadProblem::UnknownSetting: return "unknown setting id";
        case PayloadProblem::BadValue: return "a field holds a value its encoding does not allow";
        case PayloadProblem::UnknownType: return "not a known command or reply type";
    }
    return "unknown payload problem";
}

std::uint8_t set_text(char* field, std::size_t capacity, const char* text) {
    std::size_t n = 0;
    if (text != nullptr) {
        while (n < capacity && text[n] != '\0') {
            field[n] = text[n];
            ++n;
        }
    }
    for (std::size_t i = n; i < capacity; ++i) field[i] = '\0';
    return static_cast<std::uint8_t>(n);
}

std::size_t encode_command(const Command& c, std::span<std::uint8_t> out) {
    Writer w(out);
    switch (c.type) {
        case CommandType::GetDeviceInfo:
        case CommandType::GetAllSettings:
        case CommandType::StopStreaming: break;
        case CommandType::GetSetting: w.u8(c.get_setting.id); break;
        case CommandType::SetSetting:
            w.u8(c.set_setting.id);
            w.u32(c.set_setting.value);
            break;
        case CommandType::TableBegin:
            w.u8(c.table_begin.laser);
            w.u32(c.table_begin.total_bytes);
            w.u32(c.table_begin.crc32);
            break;
        case CommandType::TableChunk:
            if (c.table_chunk.length == 0 || c.table_chunk.length > kMaxChunkBytes) return 0;
            w.u32(c.table_chunk.offset);
            w.bytes(c.table_chunk.bytes, c.table_chunk.length);
            break;
        case CommandType::TableCommit: w.u8(c.table_commit.laser); break;
        case CommandType::StartStreaming: w.u8(c.start_streaming.streams); break;
        case CommandType::TimeSync: w.u32(c.time_sync.host_sequence); break;
        default: return 0;
    }
    return w.size();
}

PayloadProblem decode_command(std::uint8_t type, std::span<const std::uint8_t> payload, Command& out) {
    if (!is_known_command(type)) return PayloadProblem::UnknownType;
    out.type = static_cast<CommandType>(type);
    Reader r(payload);
    switch (out.type) {
        case CommandType::GetDeviceInfo:
        case CommandType::GetAllSettings:
        case CommandType::StopStreaming: break;
        case CommandType::GetSetting: out.get_setting.id = r.u8(); break;
        case CommandType::SetSetting:
            out.set_setting.id = r.u8();
            out.set_setting.value = r.u32();
            break;
        case CommandType::TableBegin:
            out.table_begin.laser = r.u8();
            out.table_begin.total_bytes = r.u32();
            out.table_begin.crc32 = r.u32();
            break;
        case CommandType::TableChunk: {
            out.table_chunk.offset = r.u32();
            const std::size_t n = r.remaining();
            if (r.finish() == PayloadProblem::Truncated || n == 0) return PayloadProblem::Truncated;
            if (n > kMaxChunkBytes) return PayloadProblem::Oversize;
            out.table_chunk.length = static_cast<std::uint16_t>(n);
            for (std::size_t i = 0; i < n; ++i) out.table_chunk.bytes[i] = r.u8();
            break;
        }
        case CommandType::TableCommit: out.table_commit.laser = r.u8(); break;
        case CommandType::StartStreaming: out.start_streaming.streams = r.u8(); break;
        case CommandType::TimeSync: out.time_sync.host_sequence = r.u32(); break;
    }
    const PayloadProblem layout = r.finish();
    if (layout != PayloadProblem::None) return layout;
    // Values the encoding does not allow, checked once the layout is right.
    if ((out.type == CommandType::GetSetting && find_setting(out.get_setting.id) == nullptr) ||
        (out.type == CommandType::SetSetting && find_setting(out.set_setting.id) == nullptr)) {
        return PayloadProblem::UnknownSetting;
    }
    if (out.type == CommandType::StartStreaming &&
        (out.start_streaming.streams == 0 || (out.start_streaming.streams & ~kStreamKnown) != 0)) {
        return PayloadProblem::BadValue;
    }
    if ((out.type == CommandType::TableBegin && out.table_begin.laser > 1) ||
        (out.type == CommandType::TableCommit && out.table_commit.laser > 1)) {
        return PayloadProblem::BadValue;
    }
    return PayloadProblem::None;
}

std::size_t encode_reply(const Reply& reply, std::span<std::uint8_t> out) {
    if (reply.reason_length > kMaxReasonBytes) return 0;
    Writer w(out);
    w.u8(static_cast<std::uint8_t>(reply.command));
    w.u8(static_cast<std::uint8_t>(reply.status));
    w.u8(static_cast<std::uint8_t>(reply.problem));
    w.u8(static_cast<std::uint8_t>(reply.upload));
    w.u8(reply.field);
    w.text(reply.reason, reply.reason_length);
    if (reply.status != ReplyStatus::Ok) return w.size();
    switch (reply.command) {
        case CommandType::GetDeviceInfo: {
            const DeviceInfo& d = reply.device_info;
            if (d.serial_length > kMaxSerialBytes || d.build_id_length > kMaxBuildIdBytes) return 0;
            w.text(d.serial, d.serial_length);
            w.u8(d.firmware_major);
            w.u8(d.firmware_minor);
            w.u16(d.firmware_patch);
            w.u16(d.protocol_version);
            w.text(d.build_id, d.build_id_length);
            break;
        }
        case CommandType::GetSetting:
        case CommandType::SetSetting:
            w.u8(reply.setting.id);
            w.u32(reply.setting.value);
            break;
        case CommandType::GetAllSettings:
            if (reply.all_settings.count > kSettingCount) return 0;
            w.u8(reply.all_settings.count);
            for (std::size_t i = 0; i < reply.all_settings.count; ++i) {
                w.u8(reply.all_settings.values[i].id);
                w.u32(reply.all_settings.values[i].value);
            }
            break;
        case CommandType::TableBegin:
        case CommandType::TableChunk:
        case CommandType::TableCommit:
            w.u8(reply.upload_progress.laser);
            w.u32(reply.upload_progress.received);
            w.u32(reply.upload_progress.total);
            break;
        case CommandType::StartStreaming:
        case CommandType::StopStreaming: w.u8(reply.streaming.streams); break;
        case CommandType::TimeSync:
            w.u32(reply.time_sync.host_sequence);
            w.u64(reply.time_sync.device_receive_us);
            w.u64(reply.time_sync.device_reply_us);
            break;
        default: return 0;
    }
    return w.size();
}

PayloadProblem decode_reply(std::uint8_t type, std::span<const std::uint8_t> payload, Reply& out) {
    if (!is_reply_type(type)) return PayloadProblem::UnknownType;
    out = Reply{};
    Reader r(payload);
    const std::uint8_t command = r.u8();
    const std::uint8_t status = r.u8();
    const std::uint8_t problem = r.u8();
    const std::uint8_t upload = r.u8();
    out.field = r.u8();
    if (!r.text(out.reason, kMaxReasonBytes, out.reason_length)) return PayloadProblem::BadValue;
    if (r.finish() == PayloadProblem::Truncated) return PayloadProblem::Truncated;
    // The head names the reply's command; only an UnknownCommand reply may name a command this
    // version does not know.
    const bool known = is_known_command(command);
    if (command != type - kReplyTypeOffset || status > static_cast<std::uint8_t>(ReplyStatus::Refused) ||
        (!known && status != static_cast<std::uint8_t>(ReplyStatus::UnknownCommand)) ||
        problem > static_cast<std::uint8_t>(PayloadProblem::UnknownType) ||
        upload > static_cast<std::uint8_t>(UploadStatus::WrongTableLaser)) {
        return PayloadProblem::BadValue;
    }
    out.command = static_cast<CommandType>(command);
    out.status = static_cast<ReplyStatus>(status);
    out.problem = static_cast<PayloadProblem>(problem);
    out.upload = static_cast<UploadStatus>(upload);
    if (out.status != ReplyStatus::Ok) return r.finish();
    switch (out.command) {
        case CommandType::GetDeviceInfo: {
            DeviceInfo& d = out.device_info;
            if (!r.text(d.serial, kMaxSerialBytes, d.serial_length)) return PayloadProblem::BadValue;
            d.firmware_major = r.u8();
            d.firmware_minor = r.u8();
            d.firmware_patch = r.u16();
            d.protocol_version = r.u16();
            if (!r.text(d.build_id, kMaxBuildIdBytes, d.build_id_length)) return PayloadProblem::BadValue;
            break;
        }
        case CommandType::GetSetting:
        case CommandType::SetSetting:
            out.setting.id = r.u8();
            out.setting.value = r.u32();
            break;
        case CommandType::GetAllSettings:
            out.all_settings.count = r.u8();
            if (out.all_settings.count > kSettingCount) return PayloadProblem::Oversize;
            for (std::size_t i = 0; i < out.all_settings.count; ++i) {
                out.all_settings.values[i].id = r.u8();
                out.all_settings.values[i].value = r.u32();
            }
            break;
        case CommandType::TableBegin:
        case CommandType::TableChunk:
        case CommandType::TableCommit:
            out.upload_progress.laser = r.u8();
            out.upload_progress.received = r.u32();
            out.upload_progress.total = r.u32();
            break;
        case CommandType::StartStreaming:
        case CommandType::StopStreaming: out.streaming.streams = r.u8(); break;
        case CommandType::TimeSync:
            out.time_sync.host_sequence = r.u32();
            out.time_sync.device_receive_us = r.u64();
            out.time_sync.device_reply_us = r.u64();
            break;
    }
    return r.finish();
}

}  // namespace slv::protocol
