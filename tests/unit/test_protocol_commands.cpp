// Command and reply payloads (protocol/commands.hpp) and the device's dispatcher: every command and
// reply round-trips; every extraction setting is reachable by its id, once; a set that validate()
// refuses names the field and leaves the settings as they were; malformed payloads of every command
// get a status. Same source on the host and the Cortex-M7.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "golden_io.hpp"
#include "slv/protocol/command_dispatcher.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/setting_ids.hpp"

using namespace slv;
using namespace slv::protocol;

namespace {

// Counts the members of an aggregate: the largest number of initialisers it takes.
struct AnyValue {
    template <class T>
    operator T() const;  // NOLINT: declared only, for unevaluated aggregate initialisation
};
template <class T, class... A>
constexpr std::size_t member_count() {
    if constexpr (requires { T{A{}..., AnyValue{}}; }) {
        return member_count<T, A..., AnyValue>();
    } else {
        return sizeof...(A);
    }
}

std::vector<std::uint8_t> encode(const Command& command) {
    std::vector<std::uint8_t> bytes(kMaxCommandPayload + 8);
    bytes.resize(encode_command(command, bytes));
    return bytes;
}

std::vector<std::uint8_t> encode(const Reply& reply) {
    std::vector<std::uint8_t> bytes(kMaxReplyPayload + 8);
    bytes.resize(encode_reply(reply, bytes));
    return bytes;
}

std::uint64_t fake_clock(void* context) { return (*static_cast<std::uint64_t*>(context))++; }

struct Device {
    std::unique_ptr<TableReceiver> receiver = std::make_unique<TableReceiver>();
    std::unique_ptr<triangulation::CompactSheetTable[]> tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    std::uint64_t clock_us = 5'000'000'000ULL;  // past 2^32: both halves of the u64 on the wire
    DeviceState state;
    Device() {
        state.receiver = receiver.get();
        state.tables[0] = &tables[0];
        state.tables[1] = &tables[1];
        state.now_us = fake_clock;
        state.clock_context = &clock_us;
        state.info.serial_length = set_text(state.info.serial, kMaxSerialBytes, "SLV-0042");
        state.info.firmware_major = 1;
        state.info.firmware_minor = 2;
        state.info.firmware_patch = 513;
        state.info.protocol_version = 1;
        state.info.build_id_length = set_text(state.info.build_id, kMaxBuildIdBytes, "4eb365d");
    }
    // Sends the bytes of a packet of `type` and decodes the device's reply.
    Reply send(std::uint8_t type, std::span<const std::uint8_t> payload, std::uint64_t receive_us = 0) {
        std::array<std::uint8_t, kMaxReplyPayload> out{};
        std::uint8_t reply_type = 0;
        const std::size_t n = handle_packet(type, payload, receive_us, state, out, reply_type);
        Reply reply;
        REQUIRE(n > 0);
        REQUIRE(reply_type == type + kReplyTypeOffset);
        REQUIRE(decode_reply(reply_type, std::span(out.data(), n), reply) == PayloadProblem::None);
        return reply;
    }
    Reply send(const Command& command, std::uint64_t receive_us = 0) {
        const std::vector<std::uint8_t> bytes = encode(command);
        return send(static_cast<std::uint8_t>(command.type), bytes, receive_us);
    }
};

Command set_command(SettingId id, std::uint32_t value) {
    Command c;
    c.type = CommandType::SetSetting;
    c.set_setting = SetSettingCommand{static_cast<std::uint8_t>(id), value};
    return c;
}

bool same_settings(const stripe::ExtractionSettings& a, const stripe::ExtractionSettings& b) {
    for (const SettingField& field : setting_fields()) {
        if (field.get(a) != field.get(b)) return false;
    }
    return true;  // every member is in the table (checked below); padding is not compared
}

// Every command with distinctive values in every field.
std::vector<Command> every_command() {
    std::vector<Command> commands;
    Command c;
    c.type = CommandType::GetDeviceInfo;
    commands.push_back(c);
    c.type = CommandType::GetSetting;
    c.get_setting.id = static_cast<std::uint8_t>(SettingId::MinPeakExcess);
    commands.push_back(c);
    commands.push_back(set_command(SettingId::MinPeakExcess, 0x00012345u));
    c.type = CommandType::GetAllSettings;
    commands.push_back(c);
    c.type = CommandType::TableBegin;
    c.table_begin = TableBeginCommand{1, 0x00007D08u, 0xDEADBEEFu};
    commands.push_back(c);
    c.type = CommandType::TableChunk;
    c.table_chunk.offset = 0x01020304u;
    c.table_chunk.length = kMaxChunkBytes;
    for (std::size_t i = 0; i < kMaxChunkBytes; ++i) c.table_chunk.bytes[i] = static_cast<std::uint8_t>(i * 7 + 3);
    commands.push_back(c);
    c.table_chunk.length = 1;
    commands.push_back(c);
    c.type = CommandType::TableCommit;
    c.table_commit.laser = 1;
    commands.push_back(c);
    c.type = CommandType::StartStreaming;
    c.start_streaming.streams = kStreamFeatures | kStreamProfiles;
    commands.push_back(c);
    c.type = CommandType::StopStreaming;
    commands.push_back(c);
    c.type = CommandType::TimeSync;
    c.time_sync.host_sequence = 0xA1B2C3D4u;
    commands.push_back(c);
    return commands;
}

}  // namespace

TEST_CASE("commands: every command round-trips through its payload", "[protocol]") {
    for (const Command& command : every_command()) {
        INFO(describe(command.type));
        const std::vector<std::uint8_t> bytes = encode(command);
        if (command.type != CommandType::GetDeviceInfo && command.type != CommandType::GetAllSettings &&
            command.type != CommandType::StopStreaming) {
            REQUIRE(!bytes.empty());
        }
        Command back;
        back.type = CommandType::StopStreaming;
        REQUIRE(decode_command(static_cast<std::uint8_t>(command.type), bytes, back) == PayloadProblem::None);
        CHECK(back.type == command.type);
        CHECK(encode(back) == bytes);
        switch (command.type) {
            case CommandType::GetSetting: CHECK(back.get_setting.id == command.get_setting.id); break;
            case CommandType::SetSetting:
                CHECK(back.set_setting.id == command.set_setting.id);
                CHECK(back.set_setting.value == command.set_setting.value);
                break;
            case CommandType::TableBegin:
                CHECK(back.table_begin.laser == command.table_begin.laser);
                CHECK(back.table_begin.total_bytes == command.table_begin.total_bytes);
                CHECK(back.table_begin.crc32 == command.table_begin.crc32);
                break;
            case CommandType::TableChunk:
                CHECK(back.table_chunk.offset == command.table_chunk.offset);
                REQUIRE(back.table_chunk.length == command.table_chunk.length);
                CHECK(std::memcmp(back.table_chunk.bytes, command.table_chunk.bytes, command.table_chunk.length) == 0);
                break;
            case CommandType::TableCommit: CHECK(back.table_commit.laser == command.table_commit.laser); break;
            case CommandType::StartStreaming: CHECK(back.start_streaming.streams == command.start_streaming.streams); break;
            case CommandType::TimeSync: CHECK(back.time_sync.host_sequence == command.time_sync.host_sequence); break;
            default: break;
        }
    }
    // Little endian, byte by byte: the layout of docs/protocol-commands.md.
    const std::vector<std::uint8_t> set = encode(set_command(SettingId::MinPeakExcess, 0x00012345u));
    CHECK(set == std::vector<std::uint8_t>{7, 0x45, 0x23, 0x01, 0x00});
    Command begin;
    begin.type = CommandType::TableBegin;
    begin.table_begin = TableBeginCommand{1, 0x00007D08u, 0xDEADBEEFu};
    CHECK(encode(begin) == std::vector<std::uint8_t>{1, 0x08, 0x7D, 0, 0, 0xEF, 0xBE, 0xAD, 0xDE});
}

TEST_CASE("commands: every reply round-trips through its payload", "[protocol]") {
    std::vector<Reply> replies;
    Reply r;
    r.command = CommandType::GetDeviceInfo;
    r.device_info.serial_length = set_text(r.device_info.serial, kMaxSerialBytes, "SLV-2026-000123456789-ABCDEFGHIJK");  // cut at 32
    r.device_info.firmware_major = 3;
    r.device_info.firmware_minor = 14;
    r.device_info.firmware_patch = 0xBEEF;
    r.device_info.protocol_version = 0x0102;
    r.device_info.build_id_length = set_text(r.device_info.build_id, kMaxBuildIdBytes, "0123456789abcdef0123456789abcdef01234567");
    CHECK(r.device_info.serial_length == kMaxSerialBytes);
    CHECK(r.device_info.build_id_length == kMaxBuildIdBytes);
    replies.push_back(r);
    for (CommandType type : {CommandType::GetSetting, CommandType::SetSetting}) {
        r = Reply{};
        r.command = type;
        r.setting = SettingValue{static_cast<std::uint8_t>(SettingId::MinPipeColumns), 0x0304u};
        replies.push_back(r);
    }
    r = Reply{};
    r.command = CommandType::GetAllSettings;
    r.all_settings.count = static_cast<std::uint8_t>(kSettingCount);
    for (std::size_t i = 0; i < kSettingCount; ++i)
        r.all_settings.values[i] = SettingValue{static_cast<std::uint8_t>(i + 1), static_cast<std::uint32_t>(0x01000001u * (i + 1))};
    replies.push_back(r);
    for (CommandType type : {CommandType::TableBegin, CommandType::TableChunk, CommandType::TableCommit}) {
        r = Reply{};
        r.command = type;
        r.upload_progress = UploadProgress{1, 0x1234u, 0x7D08u};
        replies.push_back(r);
    }
    for (CommandType type : {CommandType::StartStreaming, CommandType::StopStreaming}) {
        r = Reply{};
        r.command = type;
        r.streaming.streams = kStreamProfiles;
        replies.push_back(r);
    }
    r = Reply{};
    r.command = CommandType::TimeSync;
    r.time_sync = TimeSyncReply{0xCAFEF00Du, 0x0123456789ABCDEFull, 0xFEDCBA9876543210ull};
    replies.push_back(r);
    // Not Ok: the head and the reason only.
    r = Reply{};
    r.command = CommandType::SetSetting;
    r.status = ReplyStatus::Refused;
    r.field = static_cast<std::uint8_t>(SettingId::MaxDepthMm);
    r.reason_length = set_text(r.reason, kMaxReasonBytes, "must be 32..8000 mm and larger than min_depth_mm");
    replies.push_back(r);
    r = Reply{};
    r.command = CommandType::TableCommit;
    r.status = ReplyStatus::Refused;
    r.upload = UploadStatus::WrongCrc;
    replies.push_back(r);
    r = Reply{};
    r.command = CommandType::TableChunk;
    r.status = ReplyStatus::BadPayload;
    r.problem = PayloadProblem::Oversize;
    replies.push_back(r);
    r = Reply{};
    r.command = static_cast<CommandType>(0x5F);  // a command this version does not know
    r.status = ReplyStatus::UnknownCommand;
    replies.push_back(r);

    for (const Reply& reply : replies) {
        INFO("command " << int(static_cast<std::uint8_t>(reply.command)) << ", status " << describe(reply.status));
        const std::vector<std::uint8_t> bytes = encode(reply);
        REQUIRE(bytes.size() >= 6);
        Reply back;
        REQUIRE(decode_reply(reply_type(reply.command), bytes, back) == PayloadProblem::None);
        CHECK(encode(back) == bytes);
        CHECK(back.command == reply.command);
        CHECK(back.status == reply.status);
        CHECK(back.problem == reply.problem);
        CHECK(back.upload == reply.upload);
        CHECK(back.field == reply.field);
        CHECK(std::memcmp(back.reason, reply.reason, kMaxReasonBytes) == 0);
        if (reply.status != ReplyStatus::Ok) continue;
        CHECK(std::memcmp(&back.device_info, &reply.device_info, sizeof reply.device_info) == 0);
        CHECK(back.setting.id == reply.setting.id);
        CHECK(back.setting.value == reply.setting.value);
        REQUIRE(back.all_settings.count == reply.all_settings.count);
        for (std::size_t i = 0; i < reply.all_settings.count; ++i) {
            CHECK(back.all_settings.values[i].id == reply.all_settings.values[i].id);
            CHECK(back.all_settings.values[i].value == reply.all_settings.values[i].value);
        }
        CHECK(back.upload_progress.laser == reply.upload_progress.laser);
        CHECK(back.upload_progress.received == reply.upload_progress.received);
        CHECK(back.upload_progress.total == reply.upload_progress.total);
        CHECK(back.streaming.streams == reply.streaming.streams);
        CHECK(back.time_sync.host_sequence == reply.time_sync.host_sequence);
        CHECK(back.time_sync.device_receive_us == reply.time_sync.device_receive_us);
        CHECK(back.time_sync.device_reply_us == reply.time_sync.device_reply_us);
    }
    // The time-sync body, little endian.
    const std::vector<std::uint8_t> sync = encode(replies[9]);
    REQUIRE(sync.size() == 6 + 20);
    CHECK(std::vector<std::uint8_t>(sync.begin(), sync.begin() + 14) ==
          std::vector<std::uint8_t>{0x49, 0, 0, 0, 0, 0, 0x0D, 0xF0, 0xFE, 0xCA, 0xEF, 0xCD, 0xAB, 0x89});
}

TEST_CASE("settings ids: every field of ExtractionSettings is in the table once", "[protocol][settings]") {
    const auto fields = setting_fields();
    // As many entries as the struct has members: a member added without an id fails here.
    STATIC_REQUIRE(member_count<stripe::ExtractionSettings>() == kSettingCount);
    REQUIRE(fields.size() == kSettingCount);
    // Ids 1..n in order, names unique, each name one validate() could report.
    for (std::size_t i = 0; i < fields.size(); ++i) {
        CHECK(static_cast<std::size_t>(fields[i].id) == i + 1);
        CHECK(find_setting(static_cast<std::uint8_t>(fields[i].id)) == &fields[i]);
        CHECK(find_setting(fields[i].name) == &fields[i]);
        CHECK(fields[i].min <= fields[i].max);
        CHECK(fits_width(fields[i], fields[i].max));
    }
    CHECK(find_setting(std::uint8_t{0}) == nullptr);
    CHECK(find_setting(static_cast<std::uint8_t>(kSettingCount + 1)) == nullptr);
    CHECK(find_setting("no_such_field") == nullptr);
    // Set every field through the table to all ones on zero bytes: together the entries cover as
    // many bytes as their widths add up to (no two write the same member) and every byte the
    // struct's members hold (the rest is padding, which stays 0).
    auto settings = std::bit_cast<stripe::ExtractionSettings>(std::array<std::uint8_t, sizeof(stripe::ExtractionSettings)>{});
    std::size_t widths = 0;
    for (const SettingField& field : fields) {
        const std::uint32_t ones = field.bytes >= 4 ? 0xFFFFFFFFu : (std::uint32_t{1} << (8U * field.bytes)) - 1U;
        field.set(settings, ones);
        CHECK(field.get(settings) == ones);
        widths += field.bytes;
    }
    const auto bytes = std::bit_cast<std::array<std::uint8_t, sizeof(stripe::ExtractionSettings)>>(settings);
    std::size_t ones_bytes = 0;
    for (std::uint8_t b : bytes) ones_bytes += b == 0xFF ? 1U : 0U;
    CHECK(ones_bytes == widths);
    // Each entry reads the member it writes: the defaults read through the table are the struct's.
    const stripe::ExtractionSettings defaults;
    CHECK(find_setting(static_cast<std::uint8_t>(SettingId::ImageWidth))->get(defaults) == defaults.image_width);
    CHECK(find_setting(static_cast<std::uint8_t>(SettingId::MinPeakExcess))->get(defaults) == defaults.min_peak_excess);
    CHECK(find_setting(static_cast<std::uint8_t>(SettingId::MinPipeHeightMm))->get(defaults) == defaults.min_pipe_height_mm);
}

TEST_CASE("settings ids: the table in docs/protocol-commands.md is the code's", "[protocol][settings][docs]") {
    std::string doc;
    REQUIRE(test::golden::read_text(std::string(SLV_GOLDEN_DIR) + "/../../docs/protocol-commands.md", doc));
    const std::string begin = "<!-- settings-table-begin -->\n";
    const std::size_t from = doc.find(begin);
    const std::size_t to = doc.find("<!-- settings-table-end -->");
    REQUIRE(from != std::string::npos);
    REQUIRE(to != std::string::npos);
    std::string expected = "| id | field | type | range |\n| --- | --- | --- | --- |\n";
    for (const SettingField& field : setting_fields()) {
        char row[120];
        std::snprintf(row, sizeof row, "| %u | `%s` | u%u | %lu..%lu |\n", static_cast<unsigned>(field.id), field.name,
                      static_cast<unsigned>(field.bytes) * 8U, static_cast<unsigned long>(field.min),
                      static_cast<unsigned long>(field.max));
        expected += row;
    }
    CHECK(doc.substr(from + begin.size(), to - from - begin.size()) == expected);
}

TEST_CASE("settings over commands: every field set, read back one by one and all at once", "[protocol][settings]") {
    Device device;
    stripe::ExtractionSettings expected;
    for (const SettingField& field : setting_fields()) {
        INFO(field.name);
        // A value other than the current one that validate() accepts with the others as they are.
        const std::uint32_t current = field.get(expected);
        std::uint32_t value = current;
        for (std::uint32_t candidate : {current + 1, current - 1, field.min, field.max}) {
            stripe::ExtractionSettings trial = expected;
            if (candidate == current || candidate < field.min || candidate > field.max) continue;
            field.set(trial, candidate);
            if (stripe::validate(trial).ok) {
                value = candidate;
                break;
            }
        }
        REQUIRE(value != current);
        const Reply reply = device.send(set_command(field.id, value));
        REQUIRE(reply.status == ReplyStatus::Ok);
        CHECK(reply.setting.id == static_cast<std::uint8_t>(field.id));
        CHECK(reply.setting.value == value);
        CHECK(field.get(device.state.settings) == value);
        field.set(expected, value);
        CHECK(same_settings(device.state.settings, expected));
        Command get;
        get.type = CommandType::GetSetting;
        get.get_setting.id = static_cast<std::uint8_t>(field.id);
        const Reply got = device.send(get);
        REQUIRE(got.status == ReplyStatus::Ok);
        CHECK(got.setting.value == value);
    }
    CHECK(device.state.settings_changed);
    Command all;
    all.type = CommandType::GetAllSettings;
    const Reply reply = device.send(all);
    REQUIRE(reply.status == ReplyStatus::Ok);
    REQUIRE(reply.all_settings.count == kSettingCount);
    for (std::size_t i = 0; i < kSettingCount; ++i) {
        const SettingField& field = setting_fields()[i];
        CHECK(reply.all_settings.values[i].id == static_cast<std::uint8_t>(field.id));
        CHECK(reply.all_settings.values[i].value == field.get(expected));
    }
}

TEST_CASE("settings over commands: a refused set names the field and changes nothing", "[protocol][settings]") {
    Device device;
    const stripe::ExtractionSettings before = device.state.settings;
    std::size_t refused = 0;
    for (const SettingField& field : setting_fields()) {
        INFO(field.name);
        // Just outside the field's own range, where the width allows.
        for (std::uint32_t value : {field.min - 1U, field.max + 1U}) {
            if ((value == field.min - 1U && field.min == 0) || !fits_width(field, value)) continue;
            stripe::ExtractionSettings trial = before;
            field.set(trial, value);
            const stripe::SettingsCheck check = stripe::validate(trial);
            // The range in the table is validate()'s: outside it, validate() refuses this field.
            REQUIRE_FALSE(check.ok);
            CHECK(std::strcmp(check.field, field.name) == 0);
            const Reply reply = device.send(set_command(field.id, value));
            REQUIRE(reply.status == ReplyStatus::Refused);
            CHECK(reply.field == static_cast<std::uint8_t>(field.id));
            CHECK(std::string(reply.reason, reply.reason_length) == check.reason);
            CHECK(same_settings(device.state.settings, before));
            ++refused;
        }
    }
    CHECK(refused >= kSettingCount - 1);  // every field but hint_max_age_frames (any u8) can be refused
    CHECK_FALSE(device.state.settings_changed);
    // A value in the field's own range that another field makes invalid: the reply names the one
    // validate() names (max_depth_mm must stay above min_depth_mm).
    const Reply reply = device.send(set_command(SettingId::MinDepthMm, device.state.settings.max_depth_mm));
    REQUIRE(reply.status == ReplyStatus::Refused);
    CHECK(reply.field == static_cast<std::uint8_t>(SettingId::MaxDepthMm));
    CHECK(same_settings(device.state.settings, before));
    // Wider than the field: refused naming it.
    const Reply wide = device.send(set_command(SettingId::MinContrast, 256));
    REQUIRE(wide.status == ReplyStatus::Refused);
    CHECK(wide.field == static_cast<std::uint8_t>(SettingId::MinContrast));
    CHECK(same_settings(device.state.settings, before));
}

TEST_CASE("device info, streaming and time sync through the dispatcher", "[protocol]") {
    Device device;
    Command c;
    c.type = CommandType::GetDeviceInfo;
    Reply reply = device.send(c);
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(std::string(reply.device_info.serial, reply.device_info.serial_length) == "SLV-0042");
    CHECK(std::string(reply.device_info.build_id, reply.device_info.build_id_length) == "4eb365d");
    CHECK(reply.device_info.firmware_major == 1);
    CHECK(reply.device_info.firmware_minor == 2);
    CHECK(reply.device_info.firmware_patch == 513);
    CHECK(reply.device_info.protocol_version == 1);

    c.type = CommandType::StartStreaming;
    c.start_streaming.streams = kStreamFeatures;
    reply = device.send(c);
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(reply.streaming.streams == kStreamFeatures);
    CHECK(device.state.streams == kStreamFeatures);
    c.start_streaming.streams = kStreamFeatures | kStreamProfiles;
    CHECK(device.send(c).streaming.streams == (kStreamFeatures | kStreamProfiles));
    c.type = CommandType::StopStreaming;
    reply = device.send(c);
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(reply.streaming.streams == 0);
    CHECK(device.state.streams == 0);

    c.type = CommandType::TimeSync;
    c.time_sync.host_sequence = 77;
    const std::uint64_t receive_us = 4'999'999'990ULL;
    const std::uint64_t clock_before = device.clock_us;
    reply = device.send(c, receive_us);
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(reply.time_sync.host_sequence == 77);
    CHECK(reply.time_sync.device_receive_us == receive_us);
    CHECK(reply.time_sync.device_reply_us == clock_before);  // the time source read once, for the reply
    CHECK(device.clock_us == clock_before + 1);
    device.state.now_us = nullptr;
    reply = device.send(c, receive_us);
    CHECK(reply.status == ReplyStatus::Refused);
    CHECK(reply.reason_length > 0);
}

TEST_CASE("malformed command payloads get a status, never a crash", "[protocol]") {
    Device device;
    for (const Command& command : every_command()) {
        INFO(describe(command.type));
        const auto type = static_cast<std::uint8_t>(command.type);
        std::vector<std::uint8_t> bytes = encode(command);
        if (!bytes.empty()) {
            // Truncated by one byte, and to nothing.
            const std::vector<std::uint8_t> shorter(bytes.begin(), bytes.end() - 1);
            if (command.type != CommandType::TableChunk || bytes.size() > 5) {
                Reply reply = device.send(type, std::span(bytes.data(), bytes.size() - 1));
                if (command.type == CommandType::TableChunk) {
                    // A shorter chunk is still a chunk: refused by the receiver (no upload begun).
                    CHECK(reply.status == ReplyStatus::Refused);
                    CHECK(reply.upload == UploadStatus::NotStarted);
                } else {
                    CHECK(reply.status == ReplyStatus::BadPayload);
                    CHECK(reply.problem == PayloadProblem::Truncated);
                }
            }
            Reply reply = device.send(type, std::span<const std::uint8_t>{});
            CHECK(reply.status == ReplyStatus::BadPayload);
            CHECK(reply.problem == PayloadProblem::Truncated);
        }
        // One byte too many (for a chunk: past kMaxChunkBytes).
        std::vector<std::uint8_t> longer = bytes;
        longer.push_back(0x5A);
        if (command.type == CommandType::TableChunk && longer.size() <= 4 + kMaxChunkBytes) continue;
        const Reply reply = device.send(type, longer);
        CHECK(reply.status == ReplyStatus::BadPayload);
        CHECK(reply.problem == PayloadProblem::Oversize);
        CHECK(std::string(reply.reason, reply.reason_length) == describe(PayloadProblem::Oversize));
    }
    // Unknown setting ids, bad stream flags, bad lasers.
    for (std::uint8_t id : {std::uint8_t{0}, std::uint8_t{kSettingCount + 1}, std::uint8_t{255}}) {
        const std::uint8_t get[] = {id};
        CHECK(device.send(static_cast<std::uint8_t>(CommandType::GetSetting), get).problem == PayloadProblem::UnknownSetting);
        const std::uint8_t set[] = {id, 1, 0, 0, 0};
        const Reply reply = device.send(static_cast<std::uint8_t>(CommandType::SetSetting), set);
        CHECK(reply.status == ReplyStatus::BadPayload);
        CHECK(reply.problem == PayloadProblem::UnknownSetting);
    }
    for (std::uint8_t streams : {std::uint8_t{0}, std::uint8_t{4}, std::uint8_t{0x81}}) {
        const std::uint8_t start[] = {streams};
        const Reply reply = device.send(static_cast<std::uint8_t>(CommandType::StartStreaming), start);
        CHECK(reply.status == ReplyStatus::BadPayload);
        CHECK(reply.problem == PayloadProblem::BadValue);
    }
    const std::uint8_t begin[] = {2, 28, 0, 0, 0, 0, 0, 0, 0};
    CHECK(device.send(static_cast<std::uint8_t>(CommandType::TableBegin), begin).problem == PayloadProblem::BadValue);
    const std::uint8_t commit[] = {7};
    CHECK(device.send(static_cast<std::uint8_t>(CommandType::TableCommit), commit).problem == PayloadProblem::BadValue);
    // Command types this version does not know: UnknownCommand, replied under their own type.
    for (std::uint32_t type = 0x4A; type <= kLastCommandType; ++type) {
        const std::uint8_t payload[] = {1, 2, 3};
        const Reply reply = device.send(static_cast<std::uint8_t>(type), payload);
        CHECK(reply.status == ReplyStatus::UnknownCommand);
        CHECK(static_cast<std::uint8_t>(reply.command) == type);
    }
    // Not a command type at all: no reply.
    std::array<std::uint8_t, kMaxReplyPayload> out{};
    std::uint8_t reply_type = 0xEE;
    for (std::uint8_t type : {std::uint8_t{0x01}, std::uint8_t{0x3F}, std::uint8_t{0x60}, std::uint8_t{0xFF}}) {
        CHECK(handle_packet(type, std::span<const std::uint8_t>{}, 0, device.state, out, reply_type) == 0);
        CHECK(reply_type == 0);
    }
    // Random payloads for every command type (seeded): a reply that decodes, every time.
    std::uint32_t lcg = 12345u;
    for (int i = 0; i < 2000; ++i) {
        lcg = lcg * 1664525u + 1013904223u;
        const auto type = static_cast<std::uint8_t>(0x40 + (lcg >> 24) % 0x20);
        std::vector<std::uint8_t> payload((lcg >> 8) % 24);
        for (std::uint8_t& b : payload) {
            lcg = lcg * 1664525u + 1013904223u;
            b = static_cast<std::uint8_t>(lcg >> 24);
        }
        (void)device.send(type, payload);  // REQUIREs a decodable reply of the right type
    }
    // Random bytes were refused or set valid settings only.
    CHECK(stripe::validate(device.state.settings).ok);
}

TEST_CASE("malformed reply payloads are refused with a problem", "[protocol]") {
    Reply r;
    r.command = CommandType::TimeSync;
    r.time_sync = TimeSyncReply{1, 2, 3};
    const std::vector<std::uint8_t> bytes = encode(r);
    Reply back;
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        CHECK(decode_reply(reply_type(CommandType::TimeSync), std::span(bytes.data(), n), back) == PayloadProblem::Truncated);
    }
    std::vector<std::uint8_t> longer = bytes;
    longer.push_back(0);
    CHECK(decode_reply(reply_type(CommandType::TimeSync), longer, back) == PayloadProblem::Oversize);
    // The head names another command than the packet type.
    CHECK(decode_reply(reply_type(CommandType::StopStreaming), bytes, back) == PayloadProblem::BadValue);
    CHECK(decode_reply(0x20, bytes, back) == PayloadProblem::UnknownType);
    // A status, problem or reason length out of range.
    for (std::size_t at : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{5}}) {
        std::vector<std::uint8_t> bad = bytes;
        bad[at] = 0xF0;
        CHECK(decode_reply(reply_type(CommandType::TimeSync), bad, back) != PayloadProblem::None);
    }
    // A string length past its field.
    r = Reply{};
    r.command = CommandType::GetDeviceInfo;
    std::vector<std::uint8_t> info = encode(r);
    REQUIRE(info.size() > 6);
    info[6] = kMaxSerialBytes + 1;
    CHECK(decode_reply(reply_type(CommandType::GetDeviceInfo), info, back) == PayloadProblem::BadValue);
}
