#pragma once
// A board for the frame loop's tests on the host and the M7 (semihosted): scripted camera frames,
// a link into memory, a clock that the test steps, tables from bytes, a watchdog that counts kicks.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../../firmware/board/board.hpp"

namespace slv::test::firmware {

struct ScriptedFrame {
    board::CameraStatus status = board::CameraStatus::Ready;
    std::uint32_t sequence = 0;
    image::ImageView view{};
};

class FakeCamera final : public board::Camera {
public:
    std::vector<ScriptedFrame> frames;
    std::size_t next = 0;
    board::CameraStatus frame_ready(board::FrameInfo& info, image::ImageView& view) override {
        if (next >= frames.size()) return board::CameraStatus::EndOfStream;
        const ScriptedFrame& f = frames[next++];
        info.sequence = f.sequence;
        info.width = f.view.width;
        info.height = f.view.height;
        view = f.view;
        return f.status;
    }
    void release_frame() override {}
    // The same frames row by row (line streaming); a frame whose status is not Ready is that
    // status once, in place of its rows.
    std::uint16_t row_next = 0;
    board::CameraStatus row_ready(board::RowView& row) override {
        if (next >= frames.size()) return board::CameraStatus::EndOfStream;
        const ScriptedFrame& f = frames[next];
        row.frame = board::FrameInfo{f.sequence, 0, 0, f.view.width, f.view.height};
        if (f.status != board::CameraStatus::Ready) {
            ++next;
            return f.status;
        }
        row.v = row_next;
        row.pixels = f.view.row(row_next);
        if (++row_next == f.view.height) {
            row_next = 0;
            ++next;
        }
        return board::CameraStatus::Ready;
    }
};

class FakeLink final : public board::Link {
public:
    std::vector<std::uint8_t> sent;
    std::vector<std::uint8_t> to_receive;
    board::LinkCounters link_counters{};
    std::size_t capacity = static_cast<std::size_t>(-1);  // bytes it takes in all (a link that stops taking)
    std::size_t write(std::span<const std::uint8_t> bytes) override {
        const std::size_t room = capacity > sent.size() ? capacity - sent.size() : 0;
        const std::size_t n = bytes.size() < room ? bytes.size() : room;
        sent.insert(sent.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
        link_counters.bytes_out += n;
        link_counters.write_refused += static_cast<std::uint32_t>(bytes.size() - n);
        return n;
    }
    std::size_t read(std::span<std::uint8_t> out) override {
        const std::size_t n = out.size() < to_receive.size() ? out.size() : to_receive.size();
        for (std::size_t i = 0; i < n; ++i) out[i] = to_receive[i];
        to_receive.erase(to_receive.begin(), to_receive.begin() + static_cast<std::ptrdiff_t>(n));
        link_counters.bytes_in += n;
        return n;
    }
    void service() override {}
    [[nodiscard]] std::size_t pending() const override { return 0; }
    [[nodiscard]] board::LinkCounters counters() const override { return link_counters; }
};

// Every read advances the time by `step_us`.
class SteppingClock final : public board::Clock {
public:
    std::uint64_t now = 1'000'000;
    std::uint32_t step_us = 1;
    std::uint64_t now_us() override {
        now += step_us;
        return now;
    }
};

class BytesStorage final : public board::TableStorage {
public:
    std::vector<std::uint8_t> tables[2];
    board::StorageStatus read_table(int laser, std::span<std::uint8_t> out, std::size_t& size) override {
        const std::vector<std::uint8_t>& t = tables[laser];
        if (t.empty()) return board::StorageStatus::Empty;
        if (t.size() > out.size()) return board::StorageStatus::TooLarge;
        for (std::size_t i = 0; i < t.size(); ++i) out[i] = t[i];
        size = t.size();
        return board::StorageStatus::Ok;
    }
    board::StorageStatus write_table(int laser, std::span<const std::uint8_t> bytes) override {
        tables[laser].assign(bytes.begin(), bytes.end());
        return board::StorageStatus::Ok;
    }
};

class CountingWatchdog final : public board::Watchdog {
public:
    std::uint32_t kicks = 0;
    std::uint32_t timeout_us = 0;
    ExpiryHook hook = nullptr;
    void* context = nullptr;
    void start(std::uint32_t timeout, ExpiryHook h, void* c) override {
        timeout_us = timeout;
        hook = h;
        context = c;
    }
    void kick() override { ++kicks; }
    [[nodiscard]] std::uint32_t expiries() const override { return 2; }  // "two before this boot"
    void expire() { hook(context); }
};

}  // namespace slv::test::firmware
