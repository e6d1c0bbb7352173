// libFuzzer target: what the USB transport reads from the device (docs/usb.md). The input after
// its first byte is read twice: as 64-byte HID input reports (report_bytes, then a PacketParser and
// the reply decoder, as UsbSensor reads replies) and as the bulk stream in pieces of 1..256 bytes
// (the first byte) through the StreamDecoder into the UsbStreamTracker. The tracker's bookkeeping
// must add up: its packets are the records, its losses and resets are the events' counts, and no
// frame holds a profile of another frame number.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "slv/device/stream_decoder.hpp"
#include "slv/protocol/command_types.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/transport/usb_hid_reports.hpp"
#include "slv/transport/usb_stream_tracker.hpp"

namespace {

void check(bool ok) {
    if (!ok) __builtin_trap();
}

void check_frames(const std::vector<slv::transport::UsbFrame>& frames) {
    for (const slv::transport::UsbFrame& f : frames) {
        for (const auto& p : f.profiles) {
            if (p) check(p->packet.frame_sequence == f.feature.packet.frame_sequence);
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace slv;
    if (size < 1) return 0;
    const std::size_t piece = std::size_t{data[0]} + 1;
    const std::span<const std::uint8_t> input(data + 1, size - 1);

    // HID: every report either carries 1..63 frame bytes or is refused with a status.
    auto parser = std::make_unique<protocol::PacketParser>();
    for (std::size_t at = 0; at < input.size(); at += transport::kHidReportBytes) {
        const auto report = input.subspan(at, std::min(transport::kHidReportBytes, input.size() - at));
        std::span<const std::uint8_t> bytes;
        const transport::HidReportStatus status = transport::report_bytes(report, bytes);
        if (status != transport::HidReportStatus::Ok) {
            check(bytes.empty());
            (void)transport::describe(status);
            continue;
        }
        check(!bytes.empty() && bytes.size() <= transport::kHidReportFrameBytes);
        parser->feed(bytes, [](const protocol::Packet& p) {
            protocol::Reply reply;
            if (protocol::is_reply_type(p.header.type)) (void)protocol::decode_reply(p.header.type, p.payload, reply);
        });
    }

    // The bulk stream through the decoder and the tracker.
    device::StreamDecoder decoder;
    transport::UsbStreamTracker tracker;
    std::vector<transport::UsbEvent> events;
    std::vector<transport::UsbFrame> frames;
    std::uint64_t packets = 0;
    auto take = [&] {
        for (const device::Record& record : decoder.take()) {
            if (!std::holds_alternative<device::ReplyRecord>(record)) ++packets;
            tracker.on_record(record, events, frames);
            check_frames(frames);
            frames.clear();
        }
    };
    for (std::size_t at = 0; at < input.size(); at += piece) {
        decoder.feed(input.subspan(at, std::min(piece, input.size() - at)), 0);
        take();
    }
    decoder.finish();
    take();
    tracker.on_link_lost(frames);
    check_frames(frames);
    std::uint64_t lost = 0;
    std::uint64_t resets = 0;
    for (const transport::UsbEvent& e : events) {
        if (e.kind == transport::UsbEventKind::PacketsLost) lost += e.count;
        if (e.kind == transport::UsbEventKind::DeviceReset) ++resets;
    }
    const transport::StreamTrackerCounters& c = tracker.counters();
    check(c.packets == packets);
    check(c.packets_lost == lost);
    check(c.resets == resets);
    check(tracker.epoch() == resets);
    return 0;
}
