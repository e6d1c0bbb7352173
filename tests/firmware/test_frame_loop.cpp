// The portable frame loop (firmware/core/) on a fake board, on the host and on the M7 (semihosted):
// settings refusals, the tables' state, the stages and their telemetry, drops per reason, overruns
// and the watchdog. The QEMU port and the image are tested in firmware/qemu_image/tests/.
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "../../firmware/core/frame_loop.hpp"
#include "../unit/golden_io.hpp"
#include "fake_board.hpp"
#include "golden_input.hpp"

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

// Keeps what the loop emitted (the result as golden text) and can refuse.
class RecordingSink final : public slv::firmware::FrameSink {
public:
    bool refuse = false;
    std::vector<std::string> results;
    std::vector<bool> pose_present;
    std::vector<std::uint32_t> sequences;
    std::vector<slv::stripe::FrameStatus> statuses;
    std::vector<slv::protocol::LineMode> modes;
    bool emit(const slv::firmware::FrameReport& report) override {
        if (refuse) return false;
        statuses.push_back(report.result.status);
        modes.push_back(report.line_mode);
        results.push_back(test::golden::format_result(report.result, report.frame.width));
        pose_present.push_back(report.pose_present);
        sequences.push_back(report.frame.sequence);
        return true;
    }
};

class RecordingCommands final : public slv::firmware::CommandInput {
public:
    std::vector<std::uint8_t> bytes;
    void receive(std::span<const std::uint8_t> in) override { bytes.insert(bytes.end(), in.begin(), in.end()); }
};

struct Rig {
    FakeCamera camera;
    FakeLink link;
    SteppingClock clock;
    BytesStorage storage;
    CountingWatchdog watchdog;
    board::Board board{camera, link, clock, storage, watchdog};
    RecordingSink sink;
    RecordingCommands commands;
    // Whole frames, or with `line` line streaming (LineExtraction).
    std::unique_ptr<stripe::StripeExtractor> extractor = std::make_unique<stripe::StripeExtractor>();
    std::unique_ptr<firmware::WholeFrameExtraction> whole = std::make_unique<firmware::WholeFrameExtraction>(*extractor);
    std::unique_ptr<firmware::LineStreamingState> line_state = std::make_unique<firmware::LineStreamingState>();
    std::unique_ptr<firmware::LineExtraction> line = std::make_unique<firmware::LineExtraction>(*line_state);
    std::unique_ptr<firmware::FrameLoop> loop;
    explicit Rig(bool line_streaming = false) {
        firmware::FrameExtraction& extraction = line_streaming ? static_cast<firmware::FrameExtraction&>(*line) : *whole;
        loop = std::make_unique<firmware::FrameLoop>(board, extraction, sink, &commands);
    }
};

void run_to_end(Rig& rig) {
    int steps = 0;
    while (rig.loop->step() != firmware::StepResult::EndOfStream && ++steps < 1000) {
    }
}

}  // namespace

TEST_CASE("loop settings: a refusal names the field and keeps the previous settings", "[firmware]") {
    Rig rig;
    firmware::LoopSettings good{};
    REQUIRE(firmware::validate(good).ok);
    (void)rig.loop->configure(good);  // taken; without tables the extractor then refuses the geometry
    firmware::LoopSettings bad = good;
    bad.frame_period_us = 50;
    CHECK(std::string(rig.loop->configure(bad).field) == "frame_period_us");
    bad = good;
    bad.watchdog_timeout_us = good.frame_period_us;  // less than two periods
    CHECK(std::string(rig.loop->configure(bad).field) == "watchdog_timeout_us");
    bad = good;
    bad.extraction.image_width = 8;
    CHECK(std::string(rig.loop->configure(bad).field) == "image_width");
    bad = good;
    bad.feature_check.v_threshold_q8 = 0;
    CHECK(std::string(rig.loop->configure(bad).field) == "v_threshold_q8");
    CHECK(rig.loop->settings().frame_period_us == good.frame_period_us);
}

TEST_CASE("without tables every frame goes out as not configured, 3D absent, and the tables' state says why", "[firmware]") {
    Rig rig;
    GoldenInput in = read_golden_input("straight_pipe_noisy");
    const stripe::SettingsCheck check = rig.loop->configure(in.settings);
    CHECK_FALSE(check.ok);  // the extractor refuses a geometry without tables
    CHECK_FALSE(rig.loop->configured());
    const auto& t = rig.loop->telemetry();
    CHECK(t.tables[0].storage == board::StorageStatus::Empty);
    CHECK_FALSE(t.tables[0].loaded);
    rig.camera.frames = {ScriptedFrame{board::CameraStatus::Ready, 0, in.frame.view()}};
    run_to_end(rig);
    CHECK(t.frames_seen == 1);
    CHECK(t.frames_extracted == 0);
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::NotConfigured)] == 0);
    CHECK(t.frames_emitted == 1);
    REQUIRE(rig.sink.results.size() == 1);
    CHECK(rig.sink.statuses[0] == stripe::FrameStatus::NotConfigured);
    CHECK_FALSE(rig.sink.pose_present[0]);
    // A sink that cannot take it: then the frame is dropped, as not configured.
    rig.sink.refuse = true;
    rig.camera.frames.push_back(ScriptedFrame{board::CameraStatus::Ready, 1, in.frame.view()});
    run_to_end(rig);
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::NotConfigured)] == 1);
    CHECK(t.frames_seen == t.frames_emitted + firmware::total_dropped(t));
}

TEST_CASE("a damaged stored table is refused with its problem named", "[firmware]") {
    Rig rig;
    GoldenInput in = read_golden_input("straight_pipe_noisy");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    rig.storage.tables[1][100] ^= 0x01;  // a node byte: the CRC no longer matches
    CHECK_FALSE(rig.loop->configure(in.settings).ok);
    const auto& t = rig.loop->telemetry();
    CHECK(t.tables[0].loaded);
    CHECK(t.tables[1].storage == board::StorageStatus::Ok);
    CHECK(t.tables[1].problem == triangulation::CompactTableProblem::BadChecksum);
    CHECK_FALSE(t.tables[1].loaded);
}

TEST_CASE("golden frames through the loop: the sink gets the extractor's own result, with eq. 5's pose", "[firmware]") {
    for (const char* name : {"straight_pipe_noisy", "one_stripe"}) {
        INFO(name);
        Rig rig;
        GoldenInput in = read_golden_input(name);
        rig.storage.tables[0] = in.tables[0];
        rig.storage.tables[1] = in.tables[1];
        REQUIRE(rig.loop->configure(in.settings).ok);
        rig.camera.frames = {ScriptedFrame{board::CameraStatus::Ready, 7, in.frame.view()},
                             ScriptedFrame{board::CameraStatus::Ready, 8, in.frame.view()}};
        run_to_end(rig);

        // The same frame through a bare extractor.
        auto extractor = std::make_unique<stripe::StripeExtractor>();
        triangulation::CompactSheetTable tables[2];
        REQUIRE(triangulation::load_table(in.tables[0].data(), in.tables[0].size(), tables[0]) == triangulation::CompactTableProblem::None);
        REQUIRE(triangulation::load_table(in.tables[1].data(), in.tables[1].size(), tables[1]) == triangulation::CompactTableProblem::None);
        REQUIRE(extractor->configure(in.settings.extraction, stripe::SheetGeometry{{&tables[0], &tables[1]}}).ok);
        const stripe::FrameResult& direct = extractor->extract(in.frame.view());
        const std::string expected = test::golden::format_result(direct, in.frame.width);

        REQUIRE(rig.sink.results.size() == 2);
        CHECK(rig.sink.results[0] == expected);
        CHECK(rig.sink.sequences == std::vector<std::uint32_t>{7, 8});
        const bool features = direct.status == stripe::FrameStatus::FeaturesFound;
        CHECK(rig.sink.pose_present[0] == features);
        const auto& t = rig.loop->telemetry();
        CHECK(t.frames_seen == 2);
        CHECK(t.frames_extracted == 2);
        CHECK(t.frames_emitted == 2);
        CHECK(t.frames_with_features == (features ? 2u : 0u));
        CHECK(t.frames_with_pose == (features ? 2u : 0u));
        CHECK(firmware::total_dropped(t) == 0);
        // The stepping clock advances 1 us a read: every stage is timed from the clock.
        for (const auto& stage : t.stages) CHECK(stage.worst_us >= 1);
        CHECK(t.loop_worst_us >= 4);
        CHECK(rig.watchdog.kicks >= 2);
    }
}

TEST_CASE("drops are counted per reason and every frame seen is emitted or dropped", "[firmware]") {
    Rig rig;
    GoldenInput in = read_golden_input("one_stripe");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    REQUIRE(rig.loop->configure(in.settings).ok);
    test::golden::Frame small;
    small.width = 64;
    small.height = 64;
    small.pixels.assign(64 * 64, 0);
    rig.camera.frames = {
        ScriptedFrame{board::CameraStatus::Ready, 0, in.frame.view()},
        ScriptedFrame{board::CameraStatus::Ready, 3, in.frame.view()},  // 1 and 2 missed
        ScriptedFrame{board::CameraStatus::Error, 4, {}},
        ScriptedFrame{board::CameraStatus::Ready, 5, small.view()},  // not the configured size
        ScriptedFrame{board::CameraStatus::NotReady, 6, {}},
        ScriptedFrame{board::CameraStatus::Ready, 6, in.frame.view()},
    };
    run_to_end(rig);
    const auto& t = rig.loop->telemetry();
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::Missed)] == 2);
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::CameraError)] == 1);
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::FrameMismatch)] == 1);
    CHECK(t.frames_emitted == 3);
    CHECK(t.frames_seen == 7);
    CHECK(t.frames_seen == t.frames_emitted + firmware::total_dropped(t));

    rig.sink.refuse = true;
    rig.camera.frames.push_back(ScriptedFrame{board::CameraStatus::Ready, 7, in.frame.view()});
    run_to_end(rig);
    CHECK(t.dropped[static_cast<int>(firmware::DropReason::SinkRefused)] == 1);
    CHECK(t.frames_seen == t.frames_emitted + firmware::total_dropped(t));
}

TEST_CASE("a stage longer than the frame period is an overrun; a watchdog expiry is counted", "[firmware]") {
    Rig rig;
    GoldenInput in = read_golden_input("one_stripe");
    rig.storage.tables[0] = in.tables[0];
    rig.storage.tables[1] = in.tables[1];
    in.settings.frame_period_us = 1000;
    in.settings.watchdog_timeout_us = 5000;
    REQUIRE(rig.loop->configure(in.settings).ok);
    rig.loop->inject_stall(firmware::Stage::Features, 1, 2000);
    rig.camera.frames = {ScriptedFrame{board::CameraStatus::Ready, 0, in.frame.view()},
                         ScriptedFrame{board::CameraStatus::Ready, 1, in.frame.view()},
                         ScriptedFrame{board::CameraStatus::Ready, 2, in.frame.view()}};
    rig.loop->start_watchdog();
    CHECK(rig.watchdog.timeout_us == 5000);
    const auto& t = rig.loop->telemetry();
    CHECK(t.watchdog_expiries == 2);  // the board's count from before this boot
    run_to_end(rig);
    CHECK(t.stages[static_cast<int>(firmware::Stage::Features)].overruns == 1);
    CHECK(t.stages[static_cast<int>(firmware::Stage::Features)].worst_us >= 2000);
    CHECK(t.stages[static_cast<int>(firmware::Stage::Extract)].overruns == 0);
    CHECK(t.frame_overruns == 1);
    rig.watchdog.expire();
    CHECK(t.watchdog_expiries == 3);
}

TEST_CASE("received link bytes go to the command input", "[firmware]") {
    Rig rig;
    for (int i = 0; i < 200; ++i) rig.link.to_receive.push_back(static_cast<std::uint8_t>(i * 7));
    const std::vector<std::uint8_t> sent = rig.link.to_receive;
    CHECK(rig.loop->step() == firmware::StepResult::EndOfStream);
    CHECK(rig.commands.bytes == sent);
    CHECK(rig.loop->telemetry().link_bytes_in == 200);
}

TEST_CASE("line streaming through the loop: two frames acquire, the rest are tracked, a jump is lost and acquired again",
          "[firmware][line]") {
    Rig rig(true);
    auto& [camera, link, clock, storage, watchdog, board, sink, commands, extractor, whole, line_state, extraction, loop] = rig;
    GoldenInput in = read_golden_input("straight_pipe_noisy");
    storage.tables[0] = in.tables[0];
    storage.tables[1] = in.tables[1];
    REQUIRE(loop->configure(in.settings).ok);
    // The frame moved down 20 rows: out of the 32-row windows.
    std::vector<std::uint8_t> moved(in.frame.pixels.size(), in.frame.pixels[0]);
    const std::size_t w = in.frame.width;
    std::copy(in.frame.pixels.begin(), in.frame.pixels.end() - static_cast<std::ptrdiff_t>(20 * w),
              moved.begin() + static_cast<std::ptrdiff_t>(20 * w));
    const image::ImageView jumped{moved.data(), in.frame.width, in.frame.height, in.frame.width};
    const image::ImageView still = in.frame.view();
    using board::CameraStatus;
    camera.frames = {{CameraStatus::Ready, 1, still}, {CameraStatus::Ready, 2, still}, {CameraStatus::Ready, 3, still},
                     {CameraStatus::Error, 4, still}, {CameraStatus::Ready, 5, still}, {CameraStatus::Ready, 6, jumped},
                     {CameraStatus::Ready, 7, still}, {CameraStatus::Ready, 8, still}, {CameraStatus::Ready, 9, still}};
    int steps = 0;
    while (loop->step() != firmware::StepResult::EndOfStream && ++steps < 100) {
    }
    using protocol::LineMode;
    CHECK(sink.modes == std::vector<LineMode>{LineMode::Acquiring, LineMode::Acquiring, LineMode::Tracked, LineMode::Tracked,
                                              LineMode::Lost, LineMode::Acquiring, LineMode::Acquiring, LineMode::Tracked});
    CHECK(sink.sequences == std::vector<std::uint32_t>{1, 2, 3, 5, 6, 7, 8, 9});
    // Tracked frames: the whole frame's status and eq. 5's pose; the others no stripes.
    for (std::size_t i = 0; i < sink.modes.size(); ++i) {
        INFO("frame " << sink.sequences[i]);
        const bool tracked = sink.modes[i] == LineMode::Tracked;
        CHECK(sink.statuses[i] == (tracked ? stripe::FrameStatus::FeaturesFound : stripe::FrameStatus::NoStripe));
        CHECK(sink.pose_present[i] == tracked);
    }
    CHECK(loop->telemetry().dropped[static_cast<std::size_t>(firmware::DropReason::CameraError)] == 1);
    CHECK(extraction->phase() == firmware::LineExtraction::Phase::Track);
}
