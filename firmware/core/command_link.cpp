#include "command_link.hpp"

namespace slv::firmware {

void CommandLink::start(const protocol::DeviceInfo& info) {
    state_.info = info;
    state_.settings = loop_.settings().extraction;
    state_.receiver = &receiver_;
    state_.tables[0] = loop_.table_for_upload(0);
    state_.tables[1] = loop_.table_for_upload(1);
    const PacketSinkSettings& s = sink_.settings();
    state_.streams =
        static_cast<std::uint8_t>((s.features ? protocol::kStreamFeatures : 0u) | (s.profiles ? protocol::kStreamProfiles : 0u));
    state_.now_us = [](void* clock) { return static_cast<board::Clock*>(clock)->now_us(); };
    state_.clock_context = &clock_;
}

void CommandLink::receive(std::span<const std::uint8_t> bytes) {
    // The time the bytes came in: a time-sync command's receive stamp.
    const std::uint64_t receive_us = clock_.now_us();
    parser_.feed(bytes, [&](const protocol::Packet& packet) { handle(packet, receive_us); });
}

void CommandLink::handle(const protocol::Packet& packet, std::uint64_t receive_us) {
    std::uint8_t reply_type = 0;
    const std::size_t size = protocol::handle_packet(packet.header.type, packet.payload, receive_us, state_, reply_, reply_type);
    if (reply_type == 0) {
        ++counters_.not_commands;
        return;
    }
    ++counters_.commands;
    apply_changes();
    if (!sink_.send(reply_type, std::span<const std::uint8_t>(reply_.data(), size))) ++counters_.replies_refused;
}

void CommandLink::apply_changes() {
    PacketSinkSettings s = sink_.settings();
    s.features = (state_.streams & protocol::kStreamFeatures) != 0;
    s.profiles = (state_.streams & protocol::kStreamProfiles) != 0;
    sink_.set(s);
    for (int laser = 0; laser < 2; ++laser) {
        if (!state_.table_changed[laser]) continue;
        state_.table_changed[laser] = false;
        counters_.reconfigure_failed += loop_.adopt_table(laser).ok ? 0u : 1u;
    }
    if (state_.settings_changed) {
        state_.settings_changed = false;
        LoopSettings settings = loop_.settings();
        settings.extraction = state_.settings;
        // The dispatcher validated them as the extractor does; the loop checks its own fields too.
        counters_.reconfigure_failed += loop_.configure(settings).ok ? 0u : 1u;
    }
}

}  // namespace slv::firmware
