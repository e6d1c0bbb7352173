// The host side of the QEMU live-source test (qemu_tcp_source.sh): the firmware in QEMU serves
// UART0 on a TCP port; this program opens it as a live source with open("tcp://..."), sends the
// end-to-end test's commands (the table upload, settings, time syncs, StartStreaming: commands.bin
// of slv_e2e_device_stream prepare) through LiveSource::send, and takes the items until QEMU
// ends (the link gone). Checks: one reply per command, `frames` feature packets and twice as
// many profile packets, no byte skipped and no packet rejected, and the records equal those of
// a StreamDecoder fed the raw bytes (written to <uart.bin> for slv_e2e_device_stream check).
//   qemu_tcp_source <port> <commands.bin> <frames> <uart.bin>
// Exit status 0 when every check passed, 1 when one failed, 2 for bad usage or no connection.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "slv/device/stream_decoder.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/packet_parser.hpp"
#include "slv/source/open.hpp"

using namespace slv;
using namespace std::chrono_literals;

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok) ++failures;
}

std::vector<protocol::Command> read_commands(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto parser = std::make_unique<protocol::PacketParser>();
    std::vector<protocol::Command> commands;
    bool bad = false;
    parser->feed(bytes, [&](const protocol::Packet& p) {
        protocol::Command c;
        if (protocol::decode_command(p.header.type, p.payload, c) == protocol::PayloadProblem::None) {
            commands.push_back(c);
        } else {
            bad = true;
        }
    });
    if (bad || parser->counters().bytes_skipped != 0 || bytes.empty()) throw std::runtime_error(path + ": not a file of command frames");
    return commands;
}

bool same_record(const device::Record& a, const device::Record& b) {
    if (a.index() != b.index()) return false;
    if (const auto* f = std::get_if<device::FeatureRecord>(&a)) return f->packet == std::get<device::FeatureRecord>(b).packet;
    if (const auto* p = std::get_if<device::ProfileRecord>(&a)) return p->packet == std::get<device::ProfileRecord>(b).packet;
    if (const auto* r = std::get_if<device::ReplyRecord>(&a)) {
        const auto& s = std::get<device::ReplyRecord>(b);
        return r->header.sequence == s.header.sequence && r->reply.command == s.reply.command && r->reply.status == s.reply.status;
    }
    return std::get<device::TelemetryRecord>(a).header.sequence == std::get<device::TelemetryRecord>(b).header.sequence;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s <port> <commands.bin> <frames> <uart.bin>\n", argv[0]);
        return 2;
    }
    const std::string uri = std::string("tcp://127.0.0.1:") + argv[1];
    const std::vector<protocol::Command> commands = read_commands(argv[2]);
    const std::size_t frames = std::stoul(argv[3]);

    std::vector<std::uint8_t> raw;
    source::OpenOptions options;
    options.live.request_device_info = false;  // commands.bin's replies are counted one per command
    options.live.silence_timeout = 0ms;        // the device is quiet while it receives the upload
    options.live.on_bytes = [&](std::span<const std::uint8_t> bytes, std::int64_t) { raw.insert(raw.end(), bytes.begin(), bytes.end()); };
    std::unique_ptr<source::Source> src;
    // QEMU listens a moment after it starts.
    for (int attempt = 0; attempt < 200 && !src; ++attempt) {
        try {
            src = source::open(uri, options);
        } catch (const source::OpenError& e) {
            if (e.link_status() != transport::LinkStatus::NotFound) {
                std::fprintf(stderr, "%s\n", e.what());
                return 2;
            }
            std::this_thread::sleep_for(50ms);
        }
    }
    if (!src) {
        std::fprintf(stderr, "%s: QEMU did not listen within 10 s\n", uri.c_str());
        return 2;
    }
    auto& live = dynamic_cast<source::LiveSource&>(*src);
    for (const protocol::Command& c : commands) live.send(c);

    std::vector<device::Record> records;
    std::vector<source::Event> events;
    const auto deadline = std::chrono::steady_clock::now() + 240s;
    bool gone = false;
    while (!gone && std::chrono::steady_clock::now() < deadline) {
        source::NextResult r = src->next(100ms);
        if (r.status != source::NextStatus::Item) continue;
        std::visit(
            [&](auto&& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, source::Event>) {
                    events.push_back(v);
                    gone = v.kind == source::EventKind::Disconnected;
                } else if constexpr (std::is_same_v<T, device::FeatureRecord> || std::is_same_v<T, device::ProfileRecord> ||
                                     std::is_same_v<T, device::TelemetryRecord> || std::is_same_v<T, device::ReplyRecord>) {
                    records.push_back(v);
                }
            },
            r.item->value);
    }
    std::ofstream(argv[4], std::ios::binary).write(reinterpret_cast<const char*>(raw.data()), static_cast<std::streamsize>(raw.size()));

    std::size_t features = 0, profiles = 0, replies = 0, replies_ok = 0;
    for (const device::Record& r : records) {
        if (std::holds_alternative<device::FeatureRecord>(r)) ++features;
        if (std::holds_alternative<device::ProfileRecord>(r)) ++profiles;
        if (const auto* reply = std::get_if<device::ReplyRecord>(&r)) {
            ++replies;
            if (reply->reply.status == protocol::ReplyStatus::Ok) ++replies_ok;
        }
    }
    check(!events.empty() && events.front().kind == source::EventKind::Connected, "the source connected to " + uri);
    check(gone && events.back().cause == transport::LinkStatus::Gone,
          "QEMU's end seen as the device gone: " + (events.empty() ? std::string("no event") : events.back().message));
    check(replies == commands.size() && replies_ok == commands.size(),
          std::to_string(replies) + " replies to " + std::to_string(commands.size()) + " commands sent with LiveSource::send, all Ok");
    check(features == frames && profiles == 2 * frames, std::to_string(features) + " feature and " + std::to_string(profiles) +
                                                            " profile packets for " + std::to_string(frames) + " frames");
    const source::LiveStatus status = live.status();
    check(status.decoder.bytes_skipped == 0 && status.decoder.packets_rejected == 0 && status.decoder.payloads_refused == 0,
          "no byte skipped, no packet rejected or refused (" + std::to_string(status.bytes_received) + " bytes)");
    device::StreamDecoder reference;
    reference.feed(raw, 0);
    reference.finish();
    const std::vector<device::Record> expected = reference.take();
    bool same = expected.size() == records.size();
    for (std::size_t k = 0; same && k < records.size(); ++k) same = same_record(records[k], expected[k]);
    check(same, "the source's " + std::to_string(records.size()) + " records equal a StreamDecoder's over the same bytes");
    return failures == 0 ? 0 : 1;
}
