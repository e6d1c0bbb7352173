// The USB transport (slv/transport/usb_sensor.hpp) against the emulated sensor (usb_emulator.hpp)
// on umockdev's fake bus: the real libusb and hidapi-libusb code, the device's real packets.
// Runs under umockdev-wrapper (ctest does it); fails loudly when not.
#include <glib.h>
#include <linux/capability.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <umockdev.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "slv/protocol/setting_ids.hpp"
#include "slv/transport/usb_sensor.hpp"
#include "usb_emulator.hpp"

using namespace slv;
using namespace slv::transport;
using Clock = std::chrono::steady_clock;

namespace {

struct Testbed {
    UMockdevTestbed* bed = nullptr;
    Testbed() {
        bed = umockdev_testbed_new();
        REQUIRE(bed != nullptr);
        // Asked after a testbed exists: the answer (does /sys lead into a testbed?) is cached at the first call.
        INFO("run this test under umockdev-wrapper (ctest does): it needs umockdev's preload library");
        REQUIRE(umockdev_in_mock_environment());
    }
    ~Testbed() { g_object_unref(bed); }
    [[nodiscard]] std::string root() const {
        gchar* r = umockdev_testbed_get_root_dir(bed);
        std::string s = r;
        g_free(r);
        return s;
    }
};

test::EmulatorConfig golden_config(std::uint32_t max_frames = 0) {
    test::EmulatorConfig c;
    c.frames = test::golden_source_frames(SLV_GOLDEN_DIR);
    c.max_frames = max_frames;
    return c;
}

// What the callbacks saw, under a lock (they run on the sensor's thread).
struct Seen {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::pair<device::Record, std::uint32_t>> records;
    std::vector<UsbFrame> frames;
    std::vector<UsbEvent> events;
    std::uint64_t bytes = 0;

    UsbSensorCallbacks callbacks() {
        UsbSensorCallbacks c;
        c.on_bytes = [this](std::span<const std::uint8_t> b, std::int64_t) {
            std::lock_guard l(mutex);
            bytes += b.size();
        };
        c.on_record = [this](const device::Record& r, std::uint32_t epoch) {
            std::lock_guard l(mutex);
            records.emplace_back(r, epoch);
        };
        c.on_frame = [this](const UsbFrame& f) {
            std::lock_guard l(mutex);
            frames.push_back(f);
            changed.notify_all();
        };
        c.on_event = [this](const UsbEvent& e) {
            std::lock_guard l(mutex);
            if (std::getenv("SLV_USB_TEST_VERBOSE")) std::printf("event %s: %s\n", describe(e.kind), e.message.c_str());
            events.push_back(e);
            changed.notify_all();
        };
        return c;
    }
    template <typename Pred>
    bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
        std::unique_lock l(mutex);
        return changed.wait_for(l, timeout, [&] { return pred(*this); });
    }
    std::size_t count(UsbEventKind kind) {
        std::size_t n = 0;
        for (const UsbEvent& e : events) n += e.kind == kind;
        return n;
    }
};

// The packet the emulator sent, decoded, equals the record the SDK delivered.
void check_record(const test::SentPacket& sent, const device::Record& record) {
    if (sent.type == static_cast<std::uint8_t>(protocol::PacketType::Feature)) {
        const auto* f = std::get_if<device::FeatureRecord>(&record);
        REQUIRE(f != nullptr);
        REQUIRE(f->header.sequence == sent.sequence);
        protocol::FeaturePacket p;
        REQUIRE(protocol::decode_feature_payload(sent.payload, p).status == protocol::PayloadStatus::Ok);
        REQUIRE(f->packet == p);
    } else {
        const auto* f = std::get_if<device::ProfileRecord>(&record);
        REQUIRE(f != nullptr);
        REQUIRE(f->header.sequence == sent.sequence);
        protocol::ProfilePacket p;
        REQUIRE(protocol::decode_profile_payload(sent.payload, p).status == protocol::PayloadStatus::Ok);
        REQUIRE(f->packet == p);
    }
}

// This thread without the capability to override file permissions (root passes every check
// otherwise); restored by the destructor. Capabilities are per thread: the test's other threads keep theirs.
struct NoFileOverride {
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct saved[2]{};
    bool dropped = false;
    NoFileOverride() {
        if (geteuid() != 0) return;
        REQUIRE(syscall(SYS_capget, &header, saved) == 0);
        __user_cap_data_struct reduced[2] = {saved[0], saved[1]};
        const unsigned mask = (1u << CAP_DAC_OVERRIDE) | (1u << CAP_DAC_READ_SEARCH) | (1u << CAP_FOWNER);
        reduced[0].effective &= ~mask;
        REQUIRE(syscall(SYS_capset, &header, reduced) == 0);
        dropped = true;
    }
    ~NoFileOverride() {
        if (dropped) syscall(SYS_capset, &header, saved);
    }
};

}  // namespace

TEST_CASE("usb: the sensor is enumerated with its ids and strings, the serial number among them", "[usb]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config());
    emulator.plug();
    const std::vector<UsbSensorInfo> found = enumerate_usb_sensors();
    REQUIRE(found.size() == 1);
    CHECK(found[0].vendor_id == kPlaceholderVendorId);
    CHECK(found[0].product_id == kPlaceholderProductId);
    CHECK(found[0].bus == 1);
    CHECK(found[0].address == 2);
    CHECK(found[0].serial == "SLV-EMU-0001");
    CHECK(found[0].manufacturer == kManufacturerText);
    CHECK(found[0].product == kProductText);
    CHECK(found[0].problem.empty());
    CHECK(enumerate_usb_sensors(0x1234, 0x5678).empty());
}

TEST_CASE("usb: device info, settings, a table upload in chunks and time sync over HID", "[usb]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config());
    emulator.plug();
    Seen seen;
    UsbSensor sensor({}, seen.callbacks());
    CHECK(sensor.info().serial == "SLV-EMU-0001");

    const protocol::DeviceInfo info = sensor.device_info();
    CHECK(std::string(info.serial, info.serial_length) == "SLV-EMU-0001");
    CHECK(info.firmware_major == 1);
    CHECK(info.firmware_minor == 2);
    CHECK(info.firmware_patch == 3);
    CHECK(info.protocol_version == protocol::kProtocolVersion);
    CHECK(std::string(info.build_id, info.build_id_length) == "usb-emulator");

    const auto min_contrast = static_cast<std::uint8_t>(protocol::SettingId::MinContrast);
    CHECK(sensor.set_setting(min_contrast, 17) == 17);
    CHECK(sensor.get_setting(min_contrast) == 17);
    const protocol::AllSettings all = sensor.get_all_settings();
    CHECK(all.count == protocol::kSettingCount);
    // A value the device's validation refuses: a typed error naming it.
    try {
        (void)sensor.set_setting(min_contrast, 0);
        FAIL("a refused setting must throw");
    } catch (const UsbError& e) {
        CHECK(e.code() == UsbErrorCode::Refused);
        CHECK(std::string(e.what()).find("refused") != std::string::npos);
    }
    CHECK(sensor.get_setting(min_contrast) == 17);

    // A stored compact table, 12-byte chunks: dozens of commands, each over several reports.
    std::FILE* f = std::fopen(SLV_GOLDEN_DIR "/sheets_linear_laser1.table", "rb");
    REQUIRE(f != nullptr);
    std::vector<std::uint8_t> table(protocol::kMaxTableBytes);
    table.resize(std::fread(table.data(), 1, table.size(), f));
    std::fclose(f);
    REQUIRE(table.size() > 28);
    const protocol::UploadProgress up = sensor.upload_table(0, table, 500);
    CHECK(up.received == table.size());
    CHECK(up.total == table.size());
    table[40] ^= 0xFF;  // damaged: the device's CRC check refuses the commit
    try {
        (void)sensor.upload_table(0, table, 512);
        FAIL("a damaged table must be refused");
    } catch (const UsbError& e) {
        CHECK(e.code() == UsbErrorCode::Refused);
        CHECK(std::string(e.what()).find("commit") != std::string::npos);
    }

    for (int i = 0; i < 5; ++i) CHECK(sensor.time_sync() != clock::SyncResult::BadExchange);
    CHECK(sensor.clock_estimate().exchanges == 5);
    CHECK(sensor.counters().commands >= 10);
    sensor.close();
    CHECK(emulator.unknown_ioctls() == 0);
}

TEST_CASE("usb: 4 s at 90 frames/s with full profiles, paced by the device: no packet lost or reordered", "[usb]") {
    constexpr std::uint32_t kFrames = 360;
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config(kFrames));
    emulator.plug();
    Seen seen;
    UsbSensor sensor({}, seen.callbacks());
    const auto start = Clock::now();
    CHECK(sensor.start_streaming() == (protocol::kStreamFeatures | protocol::kStreamProfiles));
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= kFrames; }, std::chrono::seconds(15)));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    sensor.stop_streaming();
    sensor.close();

    const std::vector<test::SentPacket> sent = emulator.sent();
    std::lock_guard l(seen.mutex);
    REQUIRE(sent.size() == 3 * kFrames);
    REQUIRE(seen.records.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) {
        CHECK(sent[i].sequence == i);
        check_record(sent[i], seen.records[i].first);
        CHECK(seen.records[i].second == 0);
    }
    REQUIRE(seen.frames.size() == kFrames);
    for (std::uint32_t k = 0; k < kFrames; ++k) {
        const UsbFrame& f = seen.frames[k];
        CHECK(f.epoch == 0);
        CHECK(f.feature.packet.frame_sequence == k);
        REQUIRE(f.profiles[0].has_value());
        REQUIRE(f.profiles[1].has_value());
        CHECK(f.profiles[0]->packet.frame_sequence == k);
        CHECK(f.profiles[1]->packet.laser == 1);
    }
    CHECK(seen.events.empty());
    const UsbSensorCounters c = sensor.counters();
    CHECK(c.decoder.bytes_skipped == 0);
    CHECK(c.decoder.packets_rejected == 0);
    CHECK(c.tracker.packets_lost == 0);
    CHECK(c.tracker.orphan_profiles == 0);
    std::printf("usb stream: %u frames (%zu packets, %llu bytes) in %.2f s: %.1f frames/s, %.0f bytes/s, %llu transfers, %zu reap ioctls\n",
                kFrames, sent.size(), static_cast<unsigned long long>(seen.bytes), seconds, kFrames / seconds, seen.bytes / seconds,
                static_cast<unsigned long long>(c.transfers_completed), emulator.reap_ioctls());
}

TEST_CASE("usb: unplugged and replugged while streaming: both reported, streaming resumes by itself, the reset seen once", "[usb]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config());
    emulator.plug();
    Seen seen;
    UsbSensorOptions options;
    options.reconnect_poll = std::chrono::milliseconds(50);
    UsbSensor sensor(options, seen.callbacks());
    sensor.start_streaming();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= 90; }, std::chrono::seconds(10)));

    emulator.unplug();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::Disconnected) == 1; }, std::chrono::seconds(5)));
    CHECK_FALSE(sensor.connected());
    try {
        (void)sensor.device_info();
        FAIL("a command to a gone sensor must throw");
    } catch (const UsbError& e) {
        CHECK(e.code() == UsbErrorCode::Gone);
        CHECK(std::string(e.what()).find("Reconnected") != std::string::npos);
    }
    const std::vector<test::SentPacket> before = emulator.sent();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));

    emulator.plug(true);  // it restarted: sequence numbers and frames from 0, streaming off
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::Reconnected) == 1; }, std::chrono::seconds(5)));
    CHECK(emulator.streaming());  // start streaming sent again by the SDK
    REQUIRE(seen.wait_for(
        [&](Seen& s) { return !s.frames.empty() && s.frames.back().epoch == 1 && s.frames.back().feature.packet.frame_sequence >= 90; },
        std::chrono::seconds(10)));
    sensor.stop_streaming();
    sensor.close();

    const std::vector<test::SentPacket> sent = emulator.sent();
    std::lock_guard l(seen.mutex);
    // Events: Disconnected, Reconnected, DeviceReset, once each and in that order; nothing lost.
    std::vector<UsbEventKind> kinds;
    for (const UsbEvent& e : seen.events) {
        if (e.kind != UsbEventKind::Garbage) kinds.push_back(e.kind);  // the frame cut by the unplug
    }
    REQUIRE(kinds == std::vector<UsbEventKind>{UsbEventKind::Disconnected, UsbEventKind::Reconnected, UsbEventKind::DeviceReset});
    CHECK(sensor.counters().tracker.packets_lost == 0);
    CHECK(sensor.counters().reconnections == 1);

    // Every packet sent whole reached the SDK, in order, in the epoch of its plug.
    REQUIRE(seen.records.size() == sent.size());
    std::size_t first_after = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) {
        check_record(sent[i], seen.records[i].first);
        CHECK(seen.records[i].second == sent[i].plug);
        if (sent[i].plug == 0) first_after = i + 1;
    }
    CHECK(first_after == before.size());
    CHECK(sent[first_after].sequence == 0);
    // Frames: numbered from 0 in each epoch without a gap, complete but the one cut by the unplug.
    std::uint32_t expected[2] = {0, 0};
    for (std::size_t i = 0; i < seen.frames.size(); ++i) {
        const UsbFrame& f = seen.frames[i];
        REQUIRE(f.epoch <= 1);
        CHECK(f.feature.packet.frame_sequence == expected[f.epoch]++);
        const bool last_before = f.epoch == 0 && (i + 1 == seen.frames.size() || seen.frames[i + 1].epoch == 1);
        if (!last_before || f.profiles[0]) {
            if (!last_before) REQUIRE((f.profiles[0] && f.profiles[1]));
            if (f.profiles[0]) CHECK(f.profiles[0]->packet.frame_sequence == f.feature.packet.frame_sequence);
            if (f.profiles[1]) CHECK(f.profiles[1]->packet.frame_sequence == f.feature.packet.frame_sequence);
        }
    }
    CHECK(expected[0] >= 90);
    CHECK(expected[1] >= 90);
}

TEST_CASE("usb: replugged without a restart: the numbers go on, no reset, only the packet cut by the unplug lost", "[usb]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config());
    emulator.plug();
    Seen seen;
    UsbSensorOptions options;
    options.reconnect_poll = std::chrono::milliseconds(50);
    UsbSensor sensor(options, seen.callbacks());
    sensor.start_streaming();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= 45; }, std::chrono::seconds(10)));
    emulator.unplug();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::Disconnected) == 1; }, std::chrono::seconds(5)));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    emulator.plug(false);
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::Reconnected) == 1; }, std::chrono::seconds(5)));
    const std::size_t frames_back = seen.frames.size();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= frames_back + 45; }, std::chrono::seconds(10)));
    sensor.stop_streaming();
    sensor.close();

    const std::vector<test::SentPacket> sent = emulator.sent();
    std::lock_guard l(seen.mutex);
    // The emulator's log has a gap where a packet was cut (or none, if the unplug fell between two).
    std::uint64_t missing = 0;
    std::uint32_t missing_sequence = 0;
    for (std::size_t i = 1; i < sent.size(); ++i) {
        missing += sent[i].sequence - sent[i - 1].sequence - 1;
        if (sent[i].sequence != sent[i - 1].sequence + 1) missing_sequence = sent[i - 1].sequence + 1;
    }
    CHECK(missing <= 1);
    CHECK(seen.count(UsbEventKind::DeviceReset) == 0);
    CHECK(seen.count(UsbEventKind::PacketsLost) == missing);
    CHECK(sensor.counters().tracker.packets_lost == missing);
    REQUIRE(seen.records.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) {
        check_record(sent[i], seen.records[i].first);
        CHECK(seen.records[i].second == 0);
    }
    // Every frame once, in order; only a cut feature packet (sequence 3k: three packets a frame) loses its frame.
    const bool feature_lost = missing == 1 && missing_sequence % 3 == 0;
    std::uint32_t expected = 0;
    for (const UsbFrame& f : seen.frames) {
        CHECK(f.epoch == 0);
        if (feature_lost && expected == missing_sequence / 3) ++expected;
        CHECK(f.feature.packet.frame_sequence == expected++);
    }
}

TEST_CASE("usb: a silent link, garbage in the stream and a command without reply are reported; the stream goes on", "[usb]") {
    Testbed tb;
    test::UsbSensorEmulator emulator(tb.bed, golden_config());
    emulator.plug();
    Seen seen;
    UsbSensorOptions options;
    options.silence_timeout = std::chrono::milliseconds(300);
    options.command_timeout = std::chrono::milliseconds(200);
    UsbSensor sensor(options, seen.callbacks());
    sensor.start_streaming();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= 20; }, std::chrono::seconds(5)));
    CHECK(seen.events.empty());

    // 100 bytes without a sync byte between two frames: skipped, counted, reported.
    std::vector<std::uint8_t> garbage(100);
    for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<std::uint8_t>(i * 7 % 160);
    emulator.inject_garbage(garbage);
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::Garbage) == 1; }, std::chrono::seconds(3)));
    {
        std::lock_guard l(seen.mutex);
        CHECK(seen.events.back().count == 100);
        CHECK(seen.events.back().message.find("100 bytes skipped") != std::string::npos);
    }

    emulator.set_stalled(true);
    REQUIRE(seen.wait_for([&](Seen& s) { return s.count(UsbEventKind::LinkSilent) == 1; }, std::chrono::seconds(3)));
    emulator.set_stalled(false);
    const std::size_t frames_at_resume = seen.frames.size();
    REQUIRE(seen.wait_for([&](Seen& s) { return s.frames.size() >= frames_at_resume + 20; }, std::chrono::seconds(5)));

    emulator.set_commands_ignored(true);
    const auto asked = Clock::now();
    try {
        (void)sensor.device_info();
        FAIL("a command without reply must throw");
    } catch (const UsbError& e) {
        CHECK(e.code() == UsbErrorCode::Timeout);
        CHECK(std::string(e.what()).find("no reply within 200 ms") != std::string::npos);
    }
    const double waited = std::chrono::duration<double>(Clock::now() - asked).count();
    CHECK(waited >= 0.2);
    CHECK(waited < 1.0);
    emulator.set_commands_ignored(false);
    const protocol::DeviceInfo info = sensor.device_info();
    CHECK(std::string(info.serial, info.serial_length) == "SLV-EMU-0001");
    sensor.stop_streaming();
    sensor.close();

    const std::vector<test::SentPacket> sent = emulator.sent();
    std::lock_guard l(seen.mutex);
    REQUIRE(seen.records.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) check_record(sent[i], seen.records[i].first);
    CHECK(sensor.counters().decoder.bytes_skipped == 100);
    CHECK(sensor.counters().tracker.packets_lost == 0);
    CHECK(seen.count(UsbEventKind::LinkSilent) == 1);
}

TEST_CASE("usb: not found, permission denied and busy are typed errors that say what to do", "[usb]") {
    Testbed tb;
    SECTION("no sensor on the bus") {
        try {
            UsbSensor sensor({}, {});
            FAIL("opening without a sensor must throw");
        } catch (const UsbError& e) {
            CHECK(e.code() == UsbErrorCode::NotFound);
            CHECK(std::string(e.what()).find("no SLV sensor (1209:0001) on the bus") != std::string::npos);
            CHECK(std::string(e.what()).find("check the cable") != std::string::npos);
        }
    }
    SECTION("another serial") {
        test::UsbSensorEmulator emulator(tb.bed, golden_config());
        emulator.plug();
        UsbSensorOptions o;
        o.serial = "SLV-OTHER";
        try {
            UsbSensor sensor(o, {});
            FAIL("opening another serial must throw");
        } catch (const UsbError& e) {
            CHECK(e.code() == UsbErrorCode::NotFound);
            CHECK(std::string(e.what()).find("serials seen: SLV-EMU-0001") != std::string::npos);
        }
    }
    SECTION("the device node is not ours") {
        test::UsbSensorEmulator emulator(tb.bed, golden_config());
        emulator.plug();
        const std::string node = tb.root() + emulator.dev_node();
        struct stat st {};
        REQUIRE(stat(node.c_str(), &st) == 0);
        REQUIRE(chmod(node.c_str(), 0) == 0);
        {
            NoFileOverride no_override;
            try {
                UsbSensor sensor({}, {});
                FAIL("opening a node without permission must throw");
            } catch (const UsbError& e) {
                CHECK(e.code() == UsbErrorCode::PermissionDenied);
                CHECK(std::string(e.what()).find("permission denied") != std::string::npos);
                CHECK(std::string(e.what()).find("udev rule") != std::string::npos);
            }
            const std::vector<UsbSensorInfo> found = enumerate_usb_sensors();
            REQUIRE(found.size() == 1);
            CHECK(found[0].serial.empty());
            CHECK(found[0].problem.find("permission denied") != std::string::npos);
        }
        REQUIRE(chmod(node.c_str(), st.st_mode & 07777) == 0);
        UsbSensor sensor({}, {});  // and with the permission back it opens
        CHECK(sensor.info().serial == "SLV-EMU-0001");
    }
    SECTION("claimed by another sensor object") {
        test::UsbSensorEmulator emulator(tb.bed, golden_config());
        emulator.plug();
        UsbSensor first({}, {});
        try {
            UsbSensor second({}, {});
            FAIL("a second open must throw");
        } catch (const UsbError& e) {
            CHECK(e.code() == UsbErrorCode::Busy);
            CHECK(std::string(e.what()).find("close that one first") != std::string::npos);
        }
    }
}
