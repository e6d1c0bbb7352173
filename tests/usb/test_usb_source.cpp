// The USB transport behind the source interface (slv/transport/usb_link.hpp, source::open) against
// the emulated sensor (usb_emulator.hpp) on umockdev's fake bus. Runs under umockdev-wrapper.
#include <glib.h>
#include <umockdev.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "slv/source/open.hpp"
#include "slv/transport/usb_link.hpp"
#include "usb_emulator.hpp"

using namespace slv;
using Clock = std::chrono::steady_clock;

namespace {

struct Testbed {
    UMockdevTestbed* bed = nullptr;
    Testbed() {
        bed = umockdev_testbed_new();
        REQUIRE(bed != nullptr);
        INFO("run this test under umockdev-wrapper (ctest does): it needs umockdev's preload library");
        REQUIRE(umockdev_in_mock_environment());
    }
    ~Testbed() { g_object_unref(bed); }
};

test::EmulatorConfig golden_config(std::uint32_t max_frames) {
    test::EmulatorConfig c;
    c.frames = test::golden_source_frames(SLV_GOLDEN_DIR);
    c.max_frames = max_frames;
    return c;
}

// What next() gave, sorted by kind.
struct Taken {
    std::vector<device::Record> packets;  // features and profiles, in order
    std::vector<source::Event> events;
    std::size_t replies = 0;
    std::size_t commands = 0;  // sent by take()
};

// Reads until `done` or the deadline; with `command_every`, sends GetDeviceInfo after every that
// many packets (so that replies come back while the stream runs).
template <typename Done>
Taken take(source::Source& s, Done done, std::chrono::seconds limit, std::size_t command_every = 0) {
    Taken t;
    const auto deadline = Clock::now() + limit;
    while (!done(t) && Clock::now() < deadline) {
        source::NextResult r = s.next(std::chrono::milliseconds(100));
        if (r.status != source::NextStatus::Item) continue;
        const bool packet =
            std::holds_alternative<device::FeatureRecord>(r.item->value) || std::holds_alternative<device::ProfileRecord>(r.item->value);
        if (packet && command_every != 0 && (t.packets.size() + 1) % command_every == 0) {
            protocol::Command c;
            c.type = protocol::CommandType::GetDeviceInfo;
            static_cast<source::LiveSource&>(s).send(c);
            ++t.commands;
        }
        if (const auto* f = std::get_if<device::FeatureRecord>(&r.item->value)) t.packets.emplace_back(*f);
        if (const auto* p = std::get_if<device::ProfileRecord>(&r.item->value)) t.packets.emplace_back(*p);
        if (const auto* e = std::get_if<source::Event>(&r.item->value)) t.events.push_back(*e);
        t.replies += std::holds_alternative<device::ReplyRecord>(r.item->value);
    }
    return t;
}

// The packet the emulator sent, decoded, equals the record the source delivered.
void check_record(const test::SentPacket& sent, const device::Record& record) {
    if (sent.type == static_cast<std::uint8_t>(protocol::PacketType::Feature)) {
        const auto* f = std::get_if<device::FeatureRecord>(&record);
        REQUIRE(f != nullptr);
        CHECK(f->header.sequence == sent.sequence);
        protocol::FeaturePacket p;
        REQUIRE(protocol::decode_feature_payload(sent.payload, p).status == protocol::PayloadStatus::Ok);
        CHECK(f->packet == p);
    } else {
        const auto* f = std::get_if<device::ProfileRecord>(&record);
        REQUIRE(f != nullptr);
        CHECK(f->header.sequence == sent.sequence);
        protocol::ProfilePacket p;
        REQUIRE(protocol::decode_profile_payload(sent.payload, p).status == protocol::PayloadStatus::Ok);
        CHECK(f->packet == p);
    }
}

}  // namespace

TEST_CASE("usb source: open(usb://serial) streams the emulator's packets in order, with its device info", "[usb][source]") {
    constexpr std::uint32_t kFrames = 90;
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config(kFrames));
    emulator.plug();
    const std::string uri = GENERATE(std::string("usb://SLV-EMU-0001"), std::string("usb://"));
    std::unique_ptr<source::Source> s = source::open(uri);
    CHECK(s->is_live());
    // A command every 7 packets: each reply must land between two packets, never inside one.
    const Taken t = take(
        *s, [&](const Taken& x) { return x.packets.size() >= 3 * kFrames && x.replies == 1 + x.commands; }, std::chrono::seconds(10), 7);
    const source::SourceInfo info = s->info();
    CHECK(info.uri == uri);
    CHECK_THAT(info.description, Catch::Contains("SLV-EMU-0001"));
    REQUIRE(info.device_info.has_value());
    CHECK(std::string(info.device_info->serial, info.device_info->serial_length) == "SLV-EMU-0001");
    // The connect's GetDeviceInfo and take()'s, passed on from HID into the stream.
    CHECK(t.commands >= 3 * kFrames / 7 - 1);
    CHECK(t.replies == 1 + t.commands);
    REQUIRE(!t.events.empty());
    CHECK(t.events.front().kind == source::EventKind::Connected);
    CHECK(t.events.size() == 1);

    const std::vector<test::SentPacket> sent = emulator.sent();
    REQUIRE(sent.size() == 3 * kFrames);
    REQUIRE(t.packets.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) check_record(sent[i], t.packets[i]);
    const auto status = static_cast<source::LiveSource&>(*s).status();
    CHECK(status.decoder.bytes_skipped == 0);
    CHECK(status.decoder.packets_rejected == 0);
}

TEST_CASE("usb source: another serial, or no sensor, is LinkFailed / NotFound with the serials seen", "[usb][source]") {
    Testbed tb;
    SECTION("another serial") {
        test::UsbSensorEmulator emulator(tb.bed, golden_config(0));
        emulator.plug();
        try {
            (void)source::open("usb://SLV-OTHER");
            FAIL("opened a sensor that is not there");
        } catch (const source::OpenError& e) {
            CHECK(e.problem() == source::OpenProblem::LinkFailed);
            CHECK(e.link_status() == transport::LinkStatus::NotFound);
            CHECK_THAT(std::string(e.what()), Catch::Contains("no SLV sensor (1209:0001) with serial SLV-OTHER on the bus") &&
                                                  Catch::Contains("serials seen: SLV-EMU-0001") && Catch::Contains("check the cable"));
        }
    }
    SECTION("no sensor at all") {
        try {
            (void)source::open("usb://");
            FAIL("opened a sensor on an empty bus");
        } catch (const source::OpenError& e) {
            CHECK(e.link_status() == transport::LinkStatus::NotFound);
            CHECK_THAT(std::string(e.what()), Catch::Contains("no SLV sensor (1209:0001) on the bus"));
        }
    }
}

TEST_CASE("usb source: unplugged and replugged, the source says Gone, reconnects by itself and streams again", "[usb][source]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config(0));
    emulator.plug();
    source::OpenOptions o;
    o.live.silence_timeout = std::chrono::milliseconds(0);  // the unplug, not the silence, must end the link
    std::unique_ptr<source::Source> s = source::open("usb://SLV-EMU-0001", o);
    Taken before = take(
        *s, [](const Taken& x) { return x.packets.size() >= 30; }, std::chrono::seconds(5));
    REQUIRE(before.packets.size() >= 30);
    emulator.unplug();
    Taken gone = take(
        *s,
        [](const Taken& x) {
            for (const source::Event& e : x.events) {
                if (e.kind == source::EventKind::Disconnected) return true;
            }
            return false;
        },
        std::chrono::seconds(5));
    REQUIRE(!gone.events.empty());
    const source::Event& down = gone.events.back();
    CHECK(down.kind == source::EventKind::Disconnected);
    CHECK(down.cause == transport::LinkStatus::Gone);
    CHECK_THAT(down.message, Catch::Contains("SLV-EMU-0001") && Catch::Contains("left the bus") && Catch::Contains("reconnecting"));
    emulator.plug();  // restarted: numbering from 0, streaming off until the source starts it again
    Taken after = take(
        *s, [](const Taken& x) { return x.packets.size() >= 30; }, std::chrono::seconds(10));
    REQUIRE(after.packets.size() >= 30);
    bool connected = false;
    for (const source::Event& e : after.events) connected = connected || e.kind == source::EventKind::Connected;
    CHECK(connected);
    const auto* first = std::get_if<device::FeatureRecord>(&after.packets.front());
    REQUIRE(first != nullptr);
    CHECK(first->packet.frame_sequence == 0);
    CHECK(static_cast<source::LiveSource&>(*s).status().connections >= 2);
}

TEST_CASE("usb link: a reader that falls behind gets Overrun after the bytes that fit, never a silent gap", "[usb][source]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config(0));
    emulator.plug();
    transport::UsbLinkOptions o;
    o.queue_bytes = 16 * 1024;
    transport::LinkOpen opened = transport::open_usb(o);
    REQUIRE(opened.ok());
    // The stream runs at 90 frames/s; nobody reads for 1 s.
    std::this_thread::sleep_for(std::chrono::seconds(1));
    std::vector<std::uint8_t> buffer(4096);
    std::size_t total = 0;
    transport::LinkResult r;
    for (int i = 0; i < 100; ++i) {
        r = opened.link->read(buffer, std::chrono::milliseconds(100));
        if (!r.ok()) break;
        total += r.bytes;
    }
    CHECK(r.status == transport::LinkStatus::Overrun);
    CHECK(total <= o.queue_bytes);
    CHECK(total > o.queue_bytes / 2);
    CHECK_THAT(r.message, Catch::Contains("fell behind") && Catch::Contains("queue_bytes"));
    opened.link->close();
    CHECK(opened.link->read(buffer, std::chrono::milliseconds(0)).status == transport::LinkStatus::Closed);
}
