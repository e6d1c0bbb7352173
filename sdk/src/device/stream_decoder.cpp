#include "slv/device/stream_decoder.hpp"

#include "slv/protocol/command_types.hpp"

namespace slv::device {

StreamDecoder::StreamDecoder(clock::ClockMapperConfig clock_config)
    : parser_(std::make_unique<protocol::PacketParser>()), mapper_(clock_config) {}

void StreamDecoder::time_sync_sent(std::uint32_t host_sequence, std::int64_t host_send_us) {
    // Syncs whose replies were lost would pile up: only the latest kMaxPendingSyncs are kept.
    if (pending_sync_.size() >= kMaxPendingSyncs) pending_sync_.erase(pending_sync_.begin());
    pending_sync_[host_sequence] = host_send_us;
}

void StreamDecoder::feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_us) {
    counters_.bytes_in += bytes.size();
    last_receive_us_ = host_receive_us;
    parser_->feed(bytes, [&](const protocol::Packet& packet) { accept(packet, host_receive_us); });
    update_parser_counters();
}

void StreamDecoder::finish() {
    parser_->finish([&](const protocol::Packet& packet) { accept(packet, last_receive_us_); });
    update_parser_counters();
}

std::vector<Record> StreamDecoder::take() {
    std::vector<Record> out;
    out.swap(records_);
    return out;
}

void StreamDecoder::update_parser_counters() {
    const protocol::ParserCounters& c = parser_->counters();
    counters_.bytes_skipped = c.bytes_skipped;
    counters_.rejected_for = c.rejected;
    counters_.packets_rejected = 0;
    for (const std::uint64_t n : c.rejected) counters_.packets_rejected += n;
}

void StreamDecoder::refuse(const protocol::FrameHeader& header, const char* what, const char* field) {
    ++counters_.payloads_refused;
    last_refusal_ = PayloadRefusal{header.type, header.sequence, what, field};
}

void StreamDecoder::accept(const protocol::Packet& packet, std::int64_t host_receive_us) {
    const protocol::FrameHeader& h = packet.header;
    switch (static_cast<protocol::PacketType>(h.type)) {
        case protocol::PacketType::Feature: {
            FeatureRecord r{h, {}, std::nullopt};
            const protocol::PayloadResult d = protocol::decode_feature_payload(packet.payload, r.packet);
            if (d.status != protocol::PayloadStatus::Ok) return refuse(h, describe(d.status), d.field);
            r.exposure_host_us = mapper_.to_host_us(r.packet.exposure_start_us);
            ++counters_.features;
            records_.emplace_back(std::move(r));
            return;
        }
        case protocol::PacketType::Profile: {
            ProfileRecord r{h, {}};
            const protocol::PayloadResult d = protocol::decode_profile_payload(packet.payload, r.packet);
            if (d.status != protocol::PayloadStatus::Ok) return refuse(h, describe(d.status), d.field);
            ++counters_.profiles;
            records_.emplace_back(std::move(r));
            return;
        }
        case protocol::PacketType::Telemetry: {
            TelemetryRecord r{h, {}, std::nullopt};
            const protocol::PayloadResult d = protocol::decode_telemetry_payload(packet.payload, r.packet);
            if (d.status != protocol::PayloadStatus::Ok) return refuse(h, describe(d.status), d.field);
            r.device_time_host_us = mapper_.to_host_us(r.packet.device_time_us);
            ++counters_.telemetry;
            records_.emplace_back(std::move(r));
            return;
        }
    }
    if (!protocol::is_reply_type(h.type)) {
        ++counters_.unknown_types;
        return;
    }
    ReplyRecord r{h, {}, std::nullopt};
    const protocol::PayloadProblem problem = protocol::decode_reply(h.type, packet.payload, r.reply);
    if (problem != protocol::PayloadProblem::None) return refuse(h, describe(problem), nullptr);
    if (r.reply.command == protocol::CommandType::TimeSync && r.reply.status == protocol::ReplyStatus::Ok) {
        const auto sent = pending_sync_.find(r.reply.time_sync.host_sequence);
        if (sent == pending_sync_.end()) {
            ++counters_.sync_unmatched;
        } else {
            r.sync = mapper_.add(
                clock::SyncExchange{sent->second, r.reply.time_sync.device_receive_us, r.reply.time_sync.device_reply_us, host_receive_us});
            pending_sync_.erase(sent);
        }
    }
    ++counters_.replies;
    records_.emplace_back(std::move(r));
}

}  // namespace slv::device
