#include "slv/protocol/command_dispatcher.hpp"

namespace slv::protocol {
namespace {

void refuse(Reply& reply, const char* reason) {
    reply.status = ReplyStatus::Refused;
    reply.reason_length = set_text(reply.reason, kMaxReasonBytes, reason);
}

void refuse_upload(Reply& reply, UploadStatus status, const TableReceiver& receiver) {
    reply.upload = status;
    refuse(reply, status == UploadStatus::TableRefused ? triangulation::describe(receiver.table_problem()) : describe(status));
}

// A set is tried on a copy: validate() decides, and only an accepted copy replaces the settings.
void set_setting(const SetSettingCommand& command, DeviceState& state, Reply& reply) {
    const SettingField* field = find_setting(command.id);  // known: decode_command checked it
    if (field == nullptr) {
        reply.status = ReplyStatus::BadPayload;
        reply.problem = PayloadProblem::UnknownSetting;
        return;
    }
    reply.field = command.id;
    if (!fits_width(*field, command.value)) {
        refuse(reply, "value does not fit the field's width");
        return;
    }
    stripe::ExtractionSettings trial = state.settings;
    field->set(trial, command.value);
    const stripe::SettingsCheck check = stripe::validate(trial);
    if (!check.ok) {
        const SettingField* at_fault = find_setting(check.field);
        reply.field = at_fault != nullptr ? static_cast<std::uint8_t>(at_fault->id) : kNoSetting;
        refuse(reply, check.reason);
        return;
    }
    state.settings = trial;
    state.settings_changed = true;
    reply.setting = SettingValue{command.id, field->get(state.settings)};
}

void upload(const Command& command, DeviceState& state, Reply& reply) {
    if (state.receiver == nullptr) {
        refuse(reply, "this device takes no table uploads");
        return;
    }
    TableReceiver& receiver = *state.receiver;
    UploadStatus status = UploadStatus::Ok;
    switch (command.type) {
        case CommandType::TableBegin:
            status = receiver.begin(command.table_begin.laser, command.table_begin.total_bytes, command.table_begin.crc32);
            break;
        case CommandType::TableChunk:
            status = receiver.chunk(command.table_chunk.offset, std::span(command.table_chunk.bytes, command.table_chunk.length));
            break;
        default:
            status = receiver.commit(command.table_commit.laser, state.tables);
            if (status == UploadStatus::Ok) state.table_changed[receiver.laser()] = true;
            break;
    }
    if (status != UploadStatus::Ok) {
        refuse_upload(reply, status, receiver);
        return;
    }
    reply.upload_progress = UploadProgress{receiver.laser(), receiver.received(), receiver.total()};
}

}  // namespace

Reply dispatch(const Command& command, std::uint64_t receive_us, DeviceState& state) {
    Reply reply;
    reply.command = command.type;
    switch (command.type) {
        case CommandType::GetDeviceInfo: reply.device_info = state.info; break;
        case CommandType::GetSetting: {
            const SettingField* field = find_setting(command.get_setting.id);
            if (field == nullptr) {
                reply.status = ReplyStatus::BadPayload;
                reply.problem = PayloadProblem::UnknownSetting;
                break;
            }
            reply.setting = SettingValue{command.get_setting.id, field->get(state.settings)};
            break;
        }
        case CommandType::SetSetting: set_setting(command.set_setting, state, reply); break;
        case CommandType::GetAllSettings: {
            const auto fields = setting_fields();
            reply.all_settings.count = static_cast<std::uint8_t>(fields.size());
            for (std::size_t i = 0; i < fields.size(); ++i) {
                reply.all_settings.values[i] = SettingValue{static_cast<std::uint8_t>(fields[i].id), fields[i].get(state.settings)};
            }
            break;
        }
        case CommandType::TableBegin:
        case CommandType::TableChunk:
        case CommandType::TableCommit: upload(command, state, reply); break;
        case CommandType::StartStreaming:
            state.streams = command.start_streaming.streams;
            reply.streaming.streams = state.streams;
            break;
        case CommandType::StopStreaming:
            state.streams = 0;
            reply.streaming.streams = 0;
            break;
        case CommandType::TimeSync:
            if (state.now_us == nullptr) {
                refuse(reply, "this device has no time source");
                break;
            }
            reply.time_sync.host_sequence = command.time_sync.host_sequence;
            reply.time_sync.device_receive_us = receive_us;
            reply.time_sync.device_reply_us = state.now_us(state.clock_context);
            break;
        default: reply.status = ReplyStatus::UnknownCommand; break;
    }
    return reply;
}

std::size_t handle_packet(std::uint8_t type, std::span<const std::uint8_t> payload, std::uint64_t receive_us, DeviceState& state,
                          std::span<std::uint8_t> out, std::uint8_t& reply_packet_type) {
    reply_packet_type = 0;
    if (!is_command_type(type)) return 0;
    // Static: a Command holds a whole chunk and a Reply all settings; neither belongs on a small stack.
    static Command command;
    static Reply reply;
    const PayloadProblem problem = decode_command(type, payload, command);
    if (problem == PayloadProblem::UnknownType) {
        reply = Reply{};
        reply.command = static_cast<CommandType>(type);
        reply.status = ReplyStatus::UnknownCommand;
    } else if (problem != PayloadProblem::None) {
        reply = Reply{};
        reply.command = static_cast<CommandType>(type);
        reply.status = ReplyStatus::BadPayload;
        reply.problem = problem;
        reply.reason_length = set_text(reply.reason, kMaxReasonBytes, describe(problem));
    } else {
        reply = dispatch(command, receive_us, state);
    }
    reply_packet_type = static_cast<std::uint8_t>(type + kReplyTypeOffset);
    return encode_reply(reply, out);
}

}  // namespace slv::protocol
