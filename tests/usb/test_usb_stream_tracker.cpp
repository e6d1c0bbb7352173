// The stream tracker's sequence bookkeeping and frame grouping, on records made by hand.
#include <catch2/catch.hpp>

#include "slv/transport/usb_stream_tracker.hpp"

using namespace slv;
using namespace slv::transport;

namespace {

device::Record feature(std::uint32_t sequence, std::uint32_t frame) {
    device::FeatureRecord r{};
    r.header.type = 0x01;
    r.header.sequence = sequence;
    r.packet.frame_sequence = frame;
    return r;
}

device::Record profile(std::uint32_t sequence, std::uint32_t frame, std::uint8_t laser) {
    device::ProfileRecord r{};
    r.header.type = 0x02;
    r.header.sequence = sequence;
    r.packet.frame_sequence = frame;
    r.packet.laser = laser;
    return r;
}

struct Run {
    UsbStreamTracker tracker;
    std::vector<UsbEvent> events;
    std::vector<UsbFrame> frames;
    void feed(const device::Record& r) { tracker.on_record(r, events, frames); }
    void frame(std::uint32_t& sequence, std::uint32_t k) {
        feed(feature(sequence++, k));
        feed(profile(sequence++, k, 0));
        feed(profile(sequence++, k, 1));
    }
};

}  // namespace

TEST_CASE("usb tracker: frames in step give frames, no event; the counter's wrap is a step of one", "[usb]") {
    Run run;
    std::uint32_t seq = 0xFFFFFFFFu - 4;
    for (std::uint32_t k = 0; k < 4; ++k) run.frame(seq, k);
    CHECK(run.events.empty());
    REQUIRE(run.frames.size() == 4);
    for (std::uint32_t k = 0; k < 4; ++k) {
        CHECK(run.frames[k].feature.packet.frame_sequence == k);
        CHECK((run.frames[k].profiles[0] && run.frames[k].profiles[1]));
    }
}

TEST_CASE("usb tracker: a gap is one PacketsLost event with the count; a profile of another frame is not attached", "[usb]") {
    Run run;
    std::uint32_t seq = 10;
    run.frame(seq, 0);
    run.feed(feature(seq++, 1));
    seq += 2;  // both profiles of frame 1 and the feature of frame 2 lost
    ++seq;
    run.feed(profile(seq++, 2, 0));
    run.feed(profile(seq++, 2, 1));
    REQUIRE(run.events.size() == 1);
    CHECK(run.events[0].kind == UsbEventKind::PacketsLost);
    CHECK(run.events[0].count == 3);
    CHECK(run.tracker.counters().orphan_profiles == 2);
    run.frame(seq, 3);
    REQUIRE(run.frames.size() == 3);
    CHECK(run.frames[1].feature.packet.frame_sequence == 1);
    CHECK_FALSE(run.frames[1].profiles[0]);
    CHECK(run.frames[2].feature.packet.frame_sequence == 3);
}

TEST_CASE("usb tracker: a restart of the numbers is one DeviceReset and a new epoch, never mixed with the old frame", "[usb]") {
    Run run;
    std::uint32_t seq = 100;
    run.frame(seq, 40);
    run.feed(feature(seq++, 41));
    run.feed(profile(seq++, 41, 0));  // laser 2's profile never comes: the device restarted
    std::vector<UsbFrame> cut;
    run.tracker.on_link_lost(cut);
    REQUIRE(cut.size() == 1);
    CHECK_FALSE(cut[0].profiles[1]);
    seq = 0;
    run.feed(profile(seq++, 41, 1));  // a stale number from the new epoch's start: not frame 41 of before
    run.frame(seq, 0);
    run.frame(seq, 1);
    REQUIRE(run.events.size() == 1);
    CHECK(run.events[0].kind == UsbEventKind::DeviceReset);
    CHECK(run.events[0].epoch == 1);
    CHECK(run.tracker.epoch() == 1);
    CHECK(run.tracker.counters().orphan_profiles == 1);
    REQUIRE(run.frames.size() == 3);
    CHECK(run.frames[1].epoch == 1);
    CHECK(run.frames[1].feature.packet.frame_sequence == 0);
    CHECK(run.frames[2].epoch == 1);
}

TEST_CASE("usb tracker: frame numbers going back with the link numbers in step are a reset too", "[usb]") {
    Run run;
    std::uint32_t seq = 0;
    run.frame(seq, 7);
    run.frame(seq, 0);
    REQUIRE(run.events.size() == 1);
    CHECK(run.events[0].kind == UsbEventKind::DeviceReset);
    CHECK(run.frames.back().epoch == 1);
}

TEST_CASE("usb: every event kind and error code has a description", "[usb]") {
    for (int k = 0; k <= static_cast<int>(UsbEventKind::ReconnectFailed); ++k) {
        CHECK(std::string(describe(static_cast<UsbEventKind>(k))) != "unknown USB event");
    }
}

TEST_CASE("usb tracker: link numbers going back with the frame numbers still rising are a reset", "[usb]") {
    Run run;
    std::uint32_t seq = 500;
    run.frame(seq, 7);
    seq = 3;
    run.frame(seq, 8);
    REQUIRE(run.events.size() == 1);
    CHECK(run.events[0].kind == UsbEventKind::DeviceReset);
    CHECK(run.events[0].message.find("sequence 3 after 502") != std::string::npos);
    REQUIRE(run.frames.size() == 2);
    CHECK(run.frames[0].epoch == 0);
    CHECK(run.frames[1].epoch == 1);
}
