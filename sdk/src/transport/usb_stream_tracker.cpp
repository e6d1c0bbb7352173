#include "slv/transport/usb_stream_tracker.hpp"

#include <type_traits>

namespace slv::transport {

const char* describe(UsbEventKind kind) {
    switch (kind) {
        case UsbEventKind::Disconnected: return "device disconnected";
        case UsbEventKind::Reconnected: return "device reconnected";
        case UsbEventKind::DeviceReset: return "device reset (sequence numbers restarted)";
        case UsbEventKind::PacketsLost: return "packets lost (gap in the sequence numbers)";
        case UsbEventKind::LinkSilent: return "link silent";
        case UsbEventKind::Garbage: return "garbage on the stream";
        case UsbEventKind::TransferError: return "bulk transfer error";
        case UsbEventKind::ReconnectFailed: return "reconnection failed";
    }
    return "unknown USB event";
}

void UsbStreamTracker::flush(std::vector<UsbFrame>& frames) {
    if (!pending_) return;
    frames.push_back(std::move(*pending_));
    pending_.reset();
    ++counters_.frames;
}

void UsbStreamTracker::on_link_lost(std::vector<UsbFrame>& frames) { flush(frames); }

void UsbStreamTracker::check_sequence(std::uint32_t sequence, std::vector<UsbEvent>& events, std::vector<UsbFrame>& frames) {
    ++counters_.packets;
    if (next_sequence_) {
        // Distances taken modulo 2^32, so the counter's wrap is a step of 1 like any other.
        const auto step = static_cast<std::int32_t>(sequence - *next_sequence_);
        if (step > 0) {
            counters_.packets_lost += static_cast<std::uint64_t>(step);
            events.push_back(
                {UsbEventKind::PacketsLost, epoch_, static_cast<std::uint64_t>(step),
                 std::to_string(step) + " packets lost before sequence " + std::to_string(sequence) +
                     ": the host did not read the stream fast enough or the link dropped data; frames in the gap are missing"});
        } else if (step < 0) {
            flush(frames);
            ++epoch_;
            ++counters_.resets;
            last_frame_sequence_.reset();
            events.push_back({UsbEventKind::DeviceReset, epoch_, 1,
                              "the device restarted (sequence " + std::to_string(sequence) + " after " +
                                  std::to_string(*next_sequence_ - 1) + "): frame numbers start again in epoch " + std::to_string(epoch_) +
                                  "; settings and tables uploaded before are gone, upload them again"});
        }
    }
    next_sequence_ = sequence + 1;
}

void UsbStreamTracker::on_record(const device::Record& record, std::vector<UsbEvent>& events, std::vector<UsbFrame>& frames) {
    std::visit(
        [&](const auto& r) {
            using T = std::decay_t<decltype(r)>;
            if constexpr (std::is_same_v<T, device::ReplyRecord>) {
                return;  // replies come over HID; one on the stream has its own numbering
            } else {
                const std::uint32_t epoch_before = epoch_;
                check_sequence(r.header.sequence, events, frames);
                if constexpr (std::is_same_v<T, device::FeatureRecord>) {
                    // A frame number going back with the link numbers in step is a reset too.
                    if (epoch_ == epoch_before && last_frame_sequence_ && r.packet.frame_sequence <= *last_frame_sequence_) {
                        flush(frames);
                        ++epoch_;
                        ++counters_.resets;
                        events.push_back({UsbEventKind::DeviceReset, epoch_, 1,
                                          "the device's frame numbers restarted (frame " + std::to_string(r.packet.frame_sequence) +
                                              " after " + std::to_string(*last_frame_sequence_) + "): epoch " + std::to_string(epoch_)});
                    }
                    last_frame_sequence_ = r.packet.frame_sequence;
                    flush(frames);
                    pending_ = UsbFrame{epoch_, r, {}};
                    if (!expect_profiles_) flush(frames);
                } else if constexpr (std::is_same_v<T, device::ProfileRecord>) {
                    const int laser = r.packet.laser & 1;
                    if (!pending_ || pending_->epoch != epoch_ || pending_->feature.packet.frame_sequence != r.packet.frame_sequence ||
                        pending_->profiles[laser]) {
                        ++counters_.orphan_profiles;
                        return;
                    }
                    pending_->profiles[laser] = r;
                    if (pending_->profiles[0] && pending_->profiles[1]) flush(frames);
                }
            }
        },
        record);
}

}  // namespace slv::transport
