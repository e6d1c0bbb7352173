// The stream tracker's sequence bookkeeping and frame grouping, on records made by hand.
#include <catch2/catch.hpp>
#include <random>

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

TEST_CASE("usb tracker: 3,000 seeded frames with lost packets and resets: every frame in its epoch with its own profiles", "[usb]") {
    // The device's stream with faults: each packet lost with probability 1/40, a reset (numbers
    // and frames from 0) after a frame with probability 1/300, never losing the last packet before
    // a reset nor any of the first frame after one (those losses cannot be seen: the numbers start
    // again, from wherever the first packet that arrives says). Raw mt19937 draws: the same sequence everywhere.
    std::mt19937 random(20261218);
    Run run;
    std::uint32_t seq = 0;
    std::uint32_t frame = 0;
    std::uint32_t epoch = 0;
    std::uint64_t lost = 0;
    std::uint64_t orphans = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> sent_frames;  // (epoch, frame) of every feature sent
    std::vector<int> profiles_sent;                                    // profiles that went out with it
    for (int k = 0; k < 3000; ++k) {
        const bool reset_after = random() % 300 == 0;
        bool feature_sent = false;
        for (int p = 0; p < 3; ++p) {
            const bool last = p == 2;
            const bool drop = !(reset_after && last) && frame != 0 && random() % 40 == 0;
            const std::uint32_t s = seq++;
            if (drop) {
                ++lost;
                continue;
            }
            if (p == 0) {
                run.feed(feature(s, frame));
                sent_frames.emplace_back(epoch, frame);
                profiles_sent.push_back(0);
                feature_sent = true;
            } else {
                run.feed(profile(s, frame, static_cast<std::uint8_t>(p - 1)));
                if (feature_sent) {
                    ++profiles_sent.back();
                } else {
                    ++orphans;
                }
            }
        }
        ++frame;
        if (reset_after) {
            seq = 0;
            frame = 0;
            ++epoch;
        }
    }
    std::vector<UsbFrame> rest;
    run.tracker.on_link_lost(rest);
    run.frames.insert(run.frames.end(), rest.begin(), rest.end());

    REQUIRE(epoch > 3);  // the seed gives resets and losses to check
    REQUIRE(lost > 30);
    CHECK(run.tracker.epoch() == epoch);
    CHECK(run.tracker.counters().resets == epoch);
    CHECK(run.tracker.counters().packets_lost == lost);
    CHECK(run.tracker.counters().orphan_profiles == orphans);
    std::uint64_t reported_lost = 0;
    std::size_t reported_resets = 0;
    for (const UsbEvent& e : run.events) {
        if (e.kind == UsbEventKind::PacketsLost) reported_lost += e.count;
        if (e.kind == UsbEventKind::DeviceReset) ++reported_resets;
    }
    CHECK(reported_lost == lost);
    CHECK(reported_resets == epoch);
    REQUIRE(run.frames.size() == sent_frames.size());
    for (std::size_t i = 0; i < run.frames.size(); ++i) {
        const UsbFrame& f = run.frames[i];
        REQUIRE(f.epoch == sent_frames[i].first);
        REQUIRE(f.feature.packet.frame_sequence == sent_frames[i].second);
        int with = 0;
        for (const auto& p : f.profiles) {
            if (!p) continue;
            ++with;
            REQUIRE(p->packet.frame_sequence == f.feature.packet.frame_sequence);
        }
        REQUIRE(with == profiles_sent[i]);
    }
}
