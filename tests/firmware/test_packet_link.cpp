// The frame loop's packet sink and command link (firmware/core/) on a fake board, on the host and
// on the M7 (semihosted): the packets a frame gives, their sequence numbers and the periodic
// telemetry; a frame that does not fit is dropped whole; commands in give the right replies and
// reconfigure the loop (a setting, a refused setting naming the field, a table uploaded in chunks).
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../../firmware/core/command_link.hpp"
#include "../../firmware/core/frame_loop.hpp"
#include "../../firmware/core/packet_sink.hpp"
#include "../unit/golden_io.hpp"
#include "fake_board.hpp"
#include "golden_input.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/protocol/command_types.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/setting_ids.hpp"
#include "slv/protocol/telemetry_packet.hpp"

using namespace slv;
using slv::test::firmware::BytesStorage;
using slv::test::firmware::CountingWatchdog;
using slv::test::firmware::FakeCamera;
using slv::test::firmware::FakeLink;
using slv::test::firmware::GoldenInput;
using slv::test::firmware::read_golden_input;
using slv::test::firmware::ScriptedFrame;
using slv::test::firmware::SteppingClock;

namespace {

struct Rig {
    FakeCamera camera;
    FakeLink link;
    SteppingClock clock;
    BytesStorage storage;
    CountingWatchdog watchdog;
    board::Board board{camera, link, clock, storage, watchdog};
    std::unique_ptr<firmware::PacketSink> sink = std::make_unique<firmware::PacketSink>(link, clock);
    struct Commands final : firmware::CommandInput {
        firmware::CommandInput* target = nullptr;
        void receive(std::span<const std::uint8_t> b) override { target->receive(b); }
    } commands;
    std::unique_ptr<stripe::StripeExtractor> extractor = std::make_unique<stripe::StripeExtractor>();
    std::unique_ptr<firmware::WholeFrameExtraction> extraction = std::make_unique<firmware::WholeFrameExtraction>(*extractor);
    std::unique_ptr<firmware::FrameLoop> loop = std::make_unique<firmware::FrameLoop>(board, *extraction, *sink, &commands);
    std::unique_ptr<firmware::CommandLink> command_link = std::make_unique<firmware::CommandLink>(*loop, *sink, clock);
    Rig() {
        commands.target = command_link.get();
        sink->attach(loop.get(), &command_link->parser_counters());
    }
};

struct Received {
    protocol::FrameHeader header;
    std::vector<std::uint8_t> payload;
};

std::vector<Received> parse(const std::vector<std::uint8_t>& bytes, protocol::ParserCounters& counters) {
    auto parser = std::make_unique<protocol::PacketParser>();
    std::vector<Received> out;
    const auto keep = [&](const protocol::Packet& p) { out.push_back({p.header, {p.payload.begin(), p.payload.end()}}); };
    parser->feed(bytes, keep);
    parser->finish(keep);
    counters = parser->counters();
    return out;
}

constexpr auto kFeature = static_cast<std::uint8_t>(protocol::PacketType::Feature);
constexpr auto kProfile = static_cast<std::uint8_t>(protocol::PacketType::Profile);
constexpr auto kTelemetry = static_cast<std::uint8_t>(protocol::PacketType::Telemetry);

// Puts a command packet on the fake link's receive side.
void send_command(Rig& rig, const protocol::Command& command, std::uint32_t sequence) {
    std::array<std::uint8_t, protocol::kMaxCommandPayload> payload{};
    const std::size_t size = protocol::encode_command(command, payload);
    const bool empty_payload = command.type == protocol::CommandType::GetDeviceInfo ||
                               command.type == protocol::CommandType::GetAllSettings ||
                               command.type == protocol::CommandType::StopStreaming;
    REQUIRE((size > 0 || empty_payload));
    std::vector<std::uint8_t> frame(protocol::kFrameOverhead + size);
    REQUIRE(protocol::encode_frame(static_cast<std::uint8_t>(command.type), sequence, std::span(payload).first(size), frame).error ==
            protocol::FrameError::None);
    rig.link.to_receive.insert(rig.link.to_receive.end(), frame.begin(), frame.end());
}

// Lets the loop take the commands waiting (no frames) and returns the replies sent since `from`.
std::vector<protocol::Reply> replies(Rig& rig, std::size_t& from) {
    (void)rig.loop->step();
    rig.sink->service();
    protocol::ParserCounters counters;
    const std::vector<std::uint8_t> fresh(rig.link.sent.begin() + static_cast<std::ptrdiff_t>(from), rig.link.sent.end());
    from = rig.link.sent.size();
    std::vector<protocol::Reply> out;
    for (const Received& r : parse(fresh, counters)) {
        REQUIRE(protocol::is_reply_type(r.header.type));
        out.emplace_back();
        REQUIRE(protocol::decode_reply(r.header.type, r.payload, out.back()) == protocol::PayloadProblem::None);
    }
    CHECK(counters.bytes_skipped == 0);
    return out;
}

}  // namespace

TEST_CASE("packet sink: a frame's feature and profile packets, a sequence number per packet, telemetry every N frames",
          "[firmware][packets]") {
    Rig rig;
    const GoldenInput in = read_golden_input("straight_pipe_noisy");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    REQUIRE(rig.loop->configure(in.settings).ok);
    rig.sink->set({true, true, 2});
    for (std::uint32_t k = 0; k < 3; ++k) rig.camera.frames.push_back({board::CameraStatus::Ready, 10 + k, in.frame.view()});
    while (rig.loop->step() != firmware::StepResult::EndOfStream) {
    }
    rig.sink->service();
    CHECK(rig.loop->telemetry().frames_emitted == 3);

    protocol::ParserCounters counters;
    const std::vector<Received> got = parse(rig.link.sent, counters);
    CHECK(counters.bytes_skipped == 0);
    const std::uint8_t types[] = {kFeature, kProfile, kProfile, kFeature, kProfile, kProfile, kTelemetry, kFeature, kProfile, kProfile};
    REQUIRE(got.size() == std::size(types));
    auto profile = std::make_unique<protocol::ProfilePacket>();
    for (std::size_t i = 0; i < got.size(); ++i) {
        INFO("packet " << i);
        CHECK(got[i].header.type == types[i]);
        CHECK(got[i].header.sequence == i);
        if (types[i] == kFeature) {
            protocol::FeaturePacket f;
            REQUIRE(protocol::decode_feature_payload(got[i].payload, f).status == protocol::PayloadStatus::Ok);
            CHECK(f.frame_sequence == 10 + (i < 3 ? 0u : i < 7 ? 1u : 2u));
            CHECK(f.frame_status == stripe::FrameStatus::FeaturesFound);
            CHECK(f.pose_present);
        } else if (types[i] == kProfile) {
            REQUIRE(protocol::decode_profile_payload(got[i].payload, *profile).status == protocol::PayloadStatus::Ok);
            CHECK(profile->laser == (i % 3 == 1 || i == 8 ? 0 : 1));
        }
    }
    protocol::TelemetryPacket t;
    REQUIRE(protocol::decode_telemetry_payload(got[6].payload, t).status == protocol::PayloadStatus::Ok);
    CHECK(t.frames_seen == 2);
    CHECK(t.frames_extracted == 2);
    CHECK(t.frame_period_us == in.settings.frame_period_us);
    CHECK(t.tables[0].state == protocol::TableState::Loaded);
    CHECK(t.tables[0].crc == rig.loop->table(0).checksum);
    CHECK(t.tables[1].crc == rig.loop->table(1).checksum);
    CHECK(t.tables[0].crc != 0);

    // Profiles off: the feature packets alone.
    rig.link.sent.clear();
    rig.sink->set({true, false, 0});
    rig.camera.frames.push_back({board::CameraStatus::Ready, 13, in.frame.view()});
    while (rig.loop->step() != firmware::StepResult::EndOfStream) {
    }
    rig.sink->service();
    const std::vector<Received> features_only = parse(rig.link.sent, counters);
    REQUIRE(features_only.size() == 1);
    CHECK(features_only[0].header.type == kFeature);
    CHECK(features_only[0].header.sequence == 10);
}

TEST_CASE("packet sink: a frame the queue cannot take is dropped whole and counted, never a partial packet", "[firmware][packets]") {
    Rig rig;
    const GoldenInput in = read_golden_input("straight_pipe_noisy");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    REQUIRE(rig.loop->configure(in.settings).ok);
    rig.sink->set({true, true, 0});
    rig.link.capacity = 1000;  // the link takes 1000 bytes, then nothing: the queue fills
    for (std::uint32_t k = 0; k < 8; ++k) rig.camera.frames.push_back({board::CameraStatus::Ready, k, in.frame.view()});
    while (rig.loop->step() != firmware::StepResult::EndOfStream) {
    }
    const firmware::TelemetryCounters& t = rig.loop->telemetry();
    const std::uint32_t refused = t.dropped[static_cast<std::size_t>(firmware::DropReason::SinkRefused)];
    INFO("emitted " << t.frames_emitted << ", refused " << refused);
    CHECK(t.frames_emitted >= 3);
    CHECK(refused >= 1);
    CHECK(t.frames_emitted + refused == 8);
    CHECK(rig.sink->counters().frames_refused == refused);
    CHECK(t.link_write_refused > 0);

    rig.link.capacity = static_cast<std::size_t>(-1);  // the link drains
    while (rig.sink->queued() > 0) rig.sink->service();
    protocol::ParserCounters counters;
    const std::vector<Received> got = parse(rig.link.sent, counters);
    CHECK(counters.bytes_skipped == 0);
    CHECK(counters.rejected_for(protocol::RejectReason::Truncated) == 0);
    REQUIRE(got.size() == 3 * t.frames_emitted);
    for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i].header.sequence == i);  // no gap from the refused frames
}

TEST_CASE("packet sink: a frame whose profiles pass the link budget goes out with its feature packet alone", "[firmware][packets]") {
    Rig rig;
    const GoldenInput in = read_golden_input("straight_pipe_noisy");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    REQUIRE(rig.loop->configure(in.settings).ok);
    firmware::PacketSinkSettings settings;
    settings.telemetry_every_frames = 0;
    settings.frame_budget_bytes = 5000;  // this frame's three packets take 5,384 B
    rig.sink->set(settings);
    for (std::uint32_t k = 0; k < 3; ++k) rig.camera.frames.push_back({board::CameraStatus::Ready, k, in.frame.view()});
    while (rig.loop->step() != firmware::StepResult::EndOfStream) {
    }
    while (rig.sink->queued() > 0) rig.sink->service();
    CHECK(rig.loop->telemetry().frames_emitted == 3);
    CHECK(rig.sink->counters().profiles_over_budget == 3);
    CHECK(rig.sink->counters().frames_refused == 0);
    protocol::ParserCounters counters;
    std::vector<Received> got = parse(rig.link.sent, counters);
    REQUIRE(got.size() == 3);
    for (std::size_t i = 0; i < got.size(); ++i) {
        CHECK(got[i].header.type == static_cast<std::uint8_t>(protocol::PacketType::Feature));
        CHECK(got[i].header.sequence == i);  // the profiles' numbers taken back: no gap
    }

    // The default budget (half a USB full-speed pipe at 90 frames/s) takes the whole frame.
    rig.link.sent.clear();
    rig.sink->set(firmware::PacketSinkSettings{true, true, 0});
    rig.camera.frames.push_back({board::CameraStatus::Ready, 3, in.frame.view()});
    while (rig.loop->step() != firmware::StepResult::EndOfStream) {
    }
    while (rig.sink->queued() > 0) rig.sink->service();
    got = parse(rig.link.sent, counters);
    CHECK(got.size() == 3);
    CHECK(rig.sink->counters().profiles_over_budget == 3);
}

TEST_CASE("command link: device info, a setting set, a refused setting naming the field, a table uploaded in chunks",
          "[firmware][commands]") {
    Rig rig;
    const GoldenInput in = read_golden_input("straight_pipe_noisy");
    rig.storage.tables[1] = in.tables[1];  // laser 1's table comes by upload
    (void)rig.loop->configure(in.settings);
    CHECK_FALSE(rig.loop->telemetry().tables[0].loaded);
    protocol::DeviceInfo info{};
    info.serial_length = protocol::set_text(info.serial, protocol::kMaxSerialBytes, "SN-0042");
    info.protocol_version = protocol::kProtocolVersion;
    rig.command_link->start(info);
    std::size_t from = 0;
    std::uint32_t host_sequence = 0;

    protocol::Command c;
    c.type = protocol::CommandType::GetDeviceInfo;
    send_command(rig, c, host_sequence++);
    std::vector<protocol::Reply> r = replies(rig, from);
    REQUIRE(r.size() == 1);
    CHECK(r[0].status == protocol::ReplyStatus::Ok);
    CHECK(std::string(r[0].device_info.serial, r[0].device_info.serial_length) == "SN-0042");
    CHECK(r[0].device_info.protocol_version == protocol::kProtocolVersion);

    c.type = protocol::CommandType::SetSetting;
    c.set_setting.id = static_cast<std::uint8_t>(protocol::SettingId::MinPeakExcess);
    c.set_setting.value = in.settings.extraction.min_peak_excess + 100;
    send_command(rig, c, host_sequence++);
    r = replies(rig, from);
    REQUIRE(r.size() == 1);
    CHECK(r[0].status == protocol::ReplyStatus::Ok);
    CHECK(r[0].setting.value == in.settings.extraction.min_peak_excess + 100u);
    CHECK(rig.loop->settings().extraction.min_peak_excess == in.settings.extraction.min_peak_excess + 100);
    // Taken, but without laser 1's table the loop stays unconfigured: one failed reconfiguration.
    CHECK(rig.command_link->counters().reconfigure_failed == 1);
    CHECK_FALSE(rig.loop->configured());

    c.set_setting.id = static_cast<std::uint8_t>(protocol::SettingId::ImageWidth);
    c.set_setting.value = 8;
    send_command(rig, c, host_sequence++);
    r = replies(rig, from);
    REQUIRE(r.size() == 1);
    CHECK(r[0].status == protocol::ReplyStatus::Refused);
    CHECK(r[0].field == static_cast<std::uint8_t>(protocol::SettingId::ImageWidth));
    INFO("reason: " << std::string(r[0].reason, r[0].reason_length));
    CHECK(r[0].reason_length > 0);
    CHECK(rig.loop->settings().extraction.image_width == in.settings.extraction.image_width);

    // Laser 1's table in chunks of kMaxChunkBytes: begin, chunks, commit.
    const std::vector<std::uint8_t>& table = in.tables[0];
    c.type = protocol::CommandType::TableBegin;
    c.table_begin.laser = 0;
    c.table_begin.total_bytes = static_cast<std::uint32_t>(table.size());
    c.table_begin.crc32 = checksum::crc32(table);
    send_command(rig, c, host_sequence++);
    int chunks = 0;
    for (std::size_t at = 0; at < table.size(); at += protocol::kMaxChunkBytes) {
        c.type = protocol::CommandType::TableChunk;
        c.table_chunk.offset = static_cast<std::uint32_t>(at);
        c.table_chunk.length = static_cast<std::uint16_t>(std::min(protocol::kMaxChunkBytes, table.size() - at));
        std::memcpy(c.table_chunk.bytes, table.data() + at, c.table_chunk.length);
        send_command(rig, c, host_sequence++);
        ++chunks;
        if (chunks % 8 == 0) {
            for (const protocol::Reply& reply : replies(rig, from)) CHECK(reply.status == protocol::ReplyStatus::Ok);
        }
    }
    CHECK(chunks > 1);
    for (const protocol::Reply& reply : replies(rig, from)) CHECK(reply.status == protocol::ReplyStatus::Ok);
    c.type = protocol::CommandType::TableCommit;
    c.table_commit.laser = 0;
    send_command(rig, c, host_sequence++);
    r = replies(rig, from);
    REQUIRE(r.size() == 1);
    CHECK(r[0].command == protocol::CommandType::TableCommit);
    CHECK(r[0].status == protocol::ReplyStatus::Ok);
    CHECK(r[0].upload_progress.received == table.size());
    // Stored on the board and read back by the loop: both tables in use, the loop configured.
    CHECK(rig.storage.tables[0] == table);
    CHECK(rig.loop->telemetry().tables[0].loaded);
    CHECK(rig.loop->configured());
    CHECK(rig.loop->settings().extraction.min_peak_excess == in.settings.extraction.min_peak_excess + 100);

    c.type = protocol::CommandType::StartStreaming;
    c.start_streaming.streams = protocol::kStreamFeatures;
    send_command(rig, c, host_sequence++);
    r = replies(rig, from);
    REQUIRE(r.size() == 1);
    CHECK(r[0].streaming.streams == protocol::kStreamFeatures);
    CHECK(rig.sink->settings().features);
    CHECK_FALSE(rig.sink->settings().profiles);
    CHECK(rig.command_link->counters().reconfigure_failed == 1);
    CHECK(rig.command_link->parser_counters().bytes_skipped == 0);
}
