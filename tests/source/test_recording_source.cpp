// A recording as a source (sdk/source/recording_source.hpp): its frames, DVL lines and IMU
// samples come out in file order with their content; real-time pacing holds their recorded
// spacing (a loose tolerance: the machine is shared), twice the speed half of it, and the fast
// mode is much faster; seek by index and by time and the duration are exact; the callbacks get
// the same items as next(); damage is an event; the calibration comes from the metadata.
#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "slv/recording/recording_writer.hpp"
#include "slv/source/open.hpp"
#include "temp_dir.hpp"

using namespace slv;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::int64_t kStart = recording::kSimulatorEpochUs;
constexpr int kFrames = 11;
constexpr std::int64_t kFrameSpacingUs = 60'000;  // 0.6 s in all

// What the recording holds, item by item, in file order.
struct Expected {
    std::int64_t time_us;
    int kind;  // 0 frame, 1 DVL line, 2 IMU sample
    std::uint32_t index;
};

std::vector<Expected> write_recording(const std::filesystem::path& path) {
    std::vector<Expected> items;
    recording::RecordingWriter writer(path);
    recording::RecordingMetadata metadata;
    metadata.calibration.name = "replay test unit";
    metadata.creator = "test_recording_source";
    metadata.clock_source = recording::kClockSimulated;
    writer.write_metadata(kStart, metadata);
    for (int k = 0; k < kFrames; ++k) {
        const std::int64_t t = kStart + k * kFrameSpacingUs;
        std::vector<std::uint8_t> pixels(4 * 3, static_cast<std::uint8_t>(k));
        writer.write_frame(t, 2000, static_cast<std::uint32_t>(k), 4, 3, pixels);
        items.push_back({t, 0, static_cast<std::uint32_t>(k)});
        recording::ImuSampleRecord imu;
        imu.time_us = t + 10'000;
        imu.specific_force_mps2 = {0.1 * k, 0.0, -9.81};
        imu.angular_rate_rps = {0.0, 0.0, 0.01 * k};
        writer.write_imu_sample(imu);
        items.push_back({imu.time_us, 2, static_cast<std::uint32_t>(k)});
        if (k % 2 == 0) {
            writer.write_dvl_line(t + 30'000, "dvl line " + std::to_string(k) + "\n");
            items.push_back({t + 30'000, 1, static_cast<std::uint32_t>(k)});
        }
    }
    writer.finish();
    return items;
}

// The item matches what was written at that place.
void check_item(const source::Item& item, const Expected& e) {
    CHECK(item.time_us == e.time_us);
    if (e.kind == 0) {
        const auto* f = std::get_if<recording::FrameRecord>(&item.value);
        REQUIRE(f != nullptr);
        CHECK(f->frame_index == e.index);
        CHECK(f->exposure_start_us == e.time_us);
        CHECK(f->width == 4);
        CHECK(f->pixels == std::vector<std::uint8_t>(12, static_cast<std::uint8_t>(e.index)));
    } else if (e.kind == 1) {
        const auto* d = std::get_if<recording::DvlLineRecord>(&item.value);
        REQUIRE(d != nullptr);
        CHECK(d->line == "dvl line " + std::to_string(e.index) + "\n");
    } else {
        const auto* i = std::get_if<recording::ImuSampleRecord>(&item.value);
        REQUIRE(i != nullptr);
        CHECK(i->specific_force_mps2[0] == 0.1 * e.index);
        CHECK(i->angular_rate_rps[2] == 0.01 * e.index);
    }
}

struct Timed {
    source::Item item;
    Clock::duration at;
};

// Every item until End, with its arrival time after the first next() call.
std::vector<Timed> drain(source::Source& s) {
    std::vector<Timed> out;
    const Clock::time_point start = Clock::now();
    while (true) {
        source::NextResult r = s.next(1000ms);
        if (r.status == source::NextStatus::End) break;
        REQUIRE(r.status == source::NextStatus::Item);
        out.push_back({std::move(*r.item), Clock::now() - start});
    }
    return out;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

TEST_CASE("replay: item count, duration, metadata; as fast as possible, in order, with content", "[source][replay]") {
    test::TempDir dir("slv_replay");
    const std::vector<Expected> expected = write_recording(dir / "survey.slvrec");
    source::OpenOptions options;
    options.replay.pacing = source::Pacing::AsFastAsPossible;
    std::unique_ptr<source::Source> src = source::open((dir / "survey.slvrec").string(), options);
    auto& replay = dynamic_cast<source::RecordingSource&>(*src);
    CHECK_FALSE(src->is_live());
    CHECK(replay.item_count() == expected.size());
    CHECK(replay.duration_us() == (kFrames - 1) * kFrameSpacingUs + 30'000);
    CHECK(replay.first_time_us() == kStart);
    const source::SourceInfo info = src->info();
    REQUIRE(info.calibration.has_value());
    CHECK(info.calibration->name == "replay test unit");
    CHECK(info.clock == recording::kClockSimulated);
    CHECK_FALSE(info.device_info.has_value());

    const Clock::time_point start = Clock::now();
    const std::vector<Timed> items = drain(*src);
    const Clock::duration took = Clock::now() - start;
    REQUIRE(items.size() == expected.size());
    for (std::size_t k = 0; k < items.size(); ++k) check_item(items[k].item, expected[k]);
    // Far faster than the 0.63 s it spans (measured: about 1 ms).
    CHECK(ms(took) < 100.0);
    CHECK(src->next(10ms).status == source::NextStatus::End);
}

TEST_CASE("replay: real-time pacing keeps the recorded spacing; speed 2 halves it", "[source][replay]") {
    test::TempDir dir("slv_replay");
    const std::vector<Expected> expected = write_recording(dir / "survey.slvrec");
    for (const double speed : {1.0, 2.0}) {
        source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::RealTime, speed});
        const std::vector<Timed> items = drain(src);
        REQUIRE(items.size() == expected.size());
        for (std::size_t k = 0; k < items.size(); ++k) {
            check_item(items[k].item, expected[k]);
            const double due_ms = double(expected[k].time_us - kStart) / 1000.0 / speed;
            INFO("speed " << speed << " item " << k << " due " << due_ms << " ms, came at " << ms(items[k].at) << " ms");
            CHECK(ms(items[k].at) >= due_ms - 1.0);   // never early
            CHECK(ms(items[k].at) <= due_ms + 40.0);  // late by less than the tolerance
        }
    }
}

TEST_CASE("replay: next() gives Timeout while the next item is not due", "[source][replay]") {
    test::TempDir dir("slv_replay");
    write_recording(dir / "survey.slvrec");
    source::RecordingSource src(dir / "survey.slvrec");
    REQUIRE(src.next(0ms).status == source::NextStatus::Item);     // the first is due at once
    REQUIRE(src.next(0ms).status == source::NextStatus::Timeout);  // the IMU sample, 10 ms later
    const source::NextResult r = src.next(200ms);
    REQUIRE(r.status == source::NextStatus::Item);
    CHECK(std::holds_alternative<recording::ImuSampleRecord>(r.item->value));
}

TEST_CASE("replay: seek by index and by time, exact; out of range refused", "[source][replay]") {
    test::TempDir dir("slv_replay");
    const std::vector<Expected> expected = write_recording(dir / "survey.slvrec");
    source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::AsFastAsPossible, 1.0});
    REQUIRE(src.seek_index(7));
    CHECK(src.position() == 7);
    std::vector<Timed> items = drain(src);
    REQUIRE(items.size() == expected.size() - 7);
    for (std::size_t k = 0; k < items.size(); ++k) check_item(items[k].item, expected[7 + k]);

    // Frame 4's exposure: the first item at or after it is frame 4; a microsecond later, its IMU sample.
    const std::int64_t frame4 = kStart + 4 * kFrameSpacingUs;
    std::size_t at4 = 0;
    while (expected[at4].time_us != frame4) ++at4;
    REQUIRE(src.seek_time(frame4));
    CHECK(src.position() == at4);
    source::NextResult r = src.next(0ms);
    REQUIRE(r.status == source::NextStatus::Item);
    check_item(*r.item, expected[at4]);
    REQUIRE(src.seek_time(frame4 + 1));
    r = src.next(0ms);
    REQUIRE(r.status == source::NextStatus::Item);
    check_item(*r.item, expected[at4 + 1]);

    CHECK(src.seek_index(expected.size()));  // the end itself
    CHECK(src.next(0ms).status == source::NextStatus::End);
    CHECK_FALSE(src.seek_index(expected.size() + 1));
    CHECK_FALSE(src.seek_time(kStart + src.duration_us() + 1));
    CHECK(src.seek_index(0));
    r = src.next(0ms);
    REQUIRE(r.status == source::NextStatus::Item);
    check_item(*r.item, expected[0]);
}

TEST_CASE("replay: callbacks get what next() gives, on one thread, then EndOfStream", "[source][replay]") {
    test::TempDir dir("slv_replay");
    const std::vector<Expected> expected = write_recording(dir / "survey.slvrec");
    source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::AsFastAsPossible, 1.0});
    std::mutex m;
    std::vector<source::Item> got;
    std::vector<std::thread::id> threads;
    REQUIRE(src.start([&](const source::Item& item) {
        std::lock_guard lock(m);
        got.push_back(item);
        threads.push_back(std::this_thread::get_id());
    }));
    CHECK_FALSE(src.start([](const source::Item&) {}));  // once
    src.wait();
    std::lock_guard lock(m);
    REQUIRE(got.size() == expected.size() + 1);
    for (std::size_t k = 0; k < expected.size(); ++k) check_item(got[k], expected[k]);
    const auto* end = std::get_if<source::Event>(&got.back().value);
    REQUIRE(end != nullptr);
    CHECK(end->kind == source::EventKind::EndOfStream);
    for (const std::thread::id id : threads) CHECK(id == threads.front());
    CHECK(threads.front() != std::this_thread::get_id());
}

TEST_CASE("replay: next() while started is refused; stop() from the callback", "[source][replay]") {
    test::TempDir dir("slv_replay");
    write_recording(dir / "survey.slvrec");
    source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::RealTime, 1.0});
    int seen = 0;
    REQUIRE(src.start([&](const source::Item&) {
        if (++seen == 3) src.stop();
    }));
    CHECK(src.next(0ms).status == source::NextStatus::Busy);
    src.wait();
    CHECK(seen == 3);
    CHECK_FALSE(src.started());
    CHECK(src.position() == 3);
    CHECK(src.next(0ms).status != source::NextStatus::Busy);
}

TEST_CASE("replay: damage in the file is an event where it was found; bad options refused", "[source][replay]") {
    test::TempDir dir("slv_replay");
    const std::vector<Expected> expected = write_recording(dir / "survey.slvrec");
    // Flip a byte inside frame 3's pixels (the 12-byte payload's last bytes).
    std::size_t frame3_offset = 0;
    {
        recording::RecordingReader reader(dir / "survey.slvrec");
        while (auto r = reader.next()) {
            if (r->is(recording::RecordType::Frame) && r->timestamp_us == kStart + 3 * kFrameSpacingUs) frame3_offset = r->offset;
        }
    }
    REQUIRE(frame3_offset > 0);
    {
        std::fstream f(dir / "survey.slvrec", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(frame3_offset + recording::kRecordHeaderSize + recording::kFramePayloadHeaderSize + 5));
        f.put(static_cast<char>(0x5A));
    }
    std::size_t at3 = 0;
    while (expected[at3].time_us != kStart + 3 * kFrameSpacingUs) ++at3;
    source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::AsFastAsPossible, 1.0});
    CHECK(src.item_count() == expected.size() - 1);
    const std::vector<Timed> items = drain(src);
    REQUIRE(items.size() == expected.size());  // one frame fewer, one damage event more
    std::size_t k = 0;
    for (const Timed& t : items) {
        if (const auto* e = std::get_if<source::Event>(&t.item.value)) {
            CHECK(e->kind == source::EventKind::Damage);
            CHECK_THAT(e->message, Catch::Contains("survey.slvrec") && Catch::Contains("CRC"));
            CHECK(k == at3);  // frame 3's place
            ++k;              // the frame it replaced
            continue;
        }
        check_item(t.item, expected[k++]);
    }
    CHECK_THROWS_WITH(source::RecordingSource(dir / "survey.slvrec", {source::Pacing::RealTime, 0.0}),
                      Catch::Contains("speed") && Catch::Contains("> 0"));
    std::string message;
    try {
        (void)source::open((dir / "nothing.slvrec").string());
    } catch (const source::OpenError& e) {
        message = e.what();
        CHECK(e.problem() == source::OpenProblem::RecordingUnusable);
    }
    CHECK_THAT(message, Catch::Contains("nothing.slvrec"));
}

TEST_CASE("replay: a frame record with a good CRC and a malformed payload is a Damage event, not a crash", "[source][replay]") {
    test::TempDir dir("slv_replay");
    {
        recording::RecordingWriter writer(dir / "bad.slvrec");
        writer.write_metadata(kStart, recording::RecordingMetadata{});
        writer.write_frame(kStart, 2000, 0, 2, 2, std::vector<std::uint8_t>(4, 7));
        const std::vector<std::uint8_t> short_payload{1, 2, 3};  // no frame header
        writer.write_record(static_cast<std::uint16_t>(recording::RecordType::Frame), kStart + 1000, {short_payload});
        writer.write_frame(kStart + 2000, 2000, 2, 2, 2, std::vector<std::uint8_t>(4, 9));
        writer.finish();
    }
    source::RecordingSource src(dir / "bad.slvrec", {source::Pacing::AsFastAsPossible, 1.0});
    CHECK(src.item_count() == 3);
    const std::vector<Timed> items = drain(src);
    REQUIRE(items.size() == 3);
    CHECK(std::get<recording::FrameRecord>(items[0].item.value).frame_index == 0);
    const auto* e = std::get_if<source::Event>(&items[1].item.value);
    REQUIRE(e != nullptr);
    CHECK(e->kind == source::EventKind::Damage);
    CHECK(std::get<recording::FrameRecord>(items[2].item.value).frame_index == 2);
    CHECK(src.position() == 3);
}

TEST_CASE("replay: a callback that throws ends the delivery, the program goes on", "[source][replay]") {
    test::TempDir dir("slv_replay");
    write_recording(dir / "survey.slvrec");
    source::RecordingSource src(dir / "survey.slvrec", {source::Pacing::AsFastAsPossible, 1.0});
    int calls = 0;
    REQUIRE(src.start([&](const source::Item&) {
        if (++calls == 2) throw std::runtime_error("the application's bug");
    }));
    src.wait();
    CHECK(calls == 2);
    CHECK_FALSE(src.started());
}
