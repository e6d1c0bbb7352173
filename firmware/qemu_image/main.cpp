// The firmware image for QEMU's mps2-an500: the frame loop (firmware/core/) on the board port
// (board/mps2_an500/), with frames and tables from host files and the link on UART0. No heap, no
// exceptions. The semihosting command line picks what it does (docs/firmware.md):
//   run [--period us] [--watchdog us] [--stall stage sequence us] <case.expected>...
//       the frame loop over golden cases (their settings, tables and frame; a case named k times
//       in a row is k frames of one stream), results as text on the UART, telemetry on stderr
//   stream [--telemetry n] [--no-profiles] [--stamp first_us interval_us exposure_us] [--commands n]
//          <case.expected> <frame.pgm>...
//       the frame loop over the frames (the case file gives settings and tables) with the packet
//       sink: feature and profile packets (and telemetry every n frames, 0: none) on UART0; the
//       command link takes commands from UART0; telemetry as text on stderr. --stamp: the frames
//       are a recording, frame k exposed at first_us + k x interval_us (not the device clock's time);
//       --commands: n commands are handled (10 s at most) before the first frame; with it, sheet
//       tables not in the table storage yet are awaited from the host's upload (e2e_survey.sh)
//   uart-pattern <records>   sends records of an 8-digit number and 256 bytes ((b + k) mod 256)
//   uart-echo <bytes>        sends back every byte received until <bytes> have been echoed
//   time-base                checks the 64-bit microsecond clock against a second timer
//   camera-check <frame.pgm> <bad.pgm> <table> <copy>   the camera's frame and row modes agree
//                            on a frame, a broken file is refused by name, and the table storage
//                            writes back the table it read
// Exit status 0 on success; 2 for a bad command line or a refused case; 3 the watchdog expired.
#include <array>
#include <cstdint>
#include <cstring>

#include "../../tests/unit/golden_io.hpp"  // SLV_GOLDEN_SETTINGS: the golden files' setting names
#include "../board/mps2_an500/board.h"
#include "../board/mps2_an500/cmsdk.hpp"
#include "../board/mps2_an500/cmsdk_watchdog.hpp"
#include "../board/mps2_an500/host_camera.hpp"
#include "../board/mps2_an500/host_files.hpp"
#include "../board/mps2_an500/host_table_storage.hpp"
#include "../board/mps2_an500/timer_clock.hpp"
#include "../board/mps2_an500/uart_link.hpp"
#include "../core/command_link.hpp"
#include "../core/frame_loop.hpp"
#include "../core/packet_sink.hpp"
#include "../core/result_text_sink.hpp"

namespace mps2 = slv::board::mps2;
using slv::firmware::Stage;

#if SLV_LINE_STREAMING
// Line streaming (slv_firmware_qemu_line): no frame buffer at all; the camera hands out rows.
static constexpr std::uint8_t* slv_frame_buffer = nullptr;
#else
// The camera's frame buffer in external RAM (NOLOAD: nothing loads or zeroes it).
[[gnu::section(".ext_ram.frame")]] alignas(32) std::uint8_t slv_frame_buffer[slv::image::kMaxHeight * slv::image::kMaxWidth];
#endif

namespace {

mps2::UartLink uart{mps2::uart::kUart0};
mps2::HostFileCamera camera;
mps2::HostTableStorage storage;
slv::board::Board board{camera, uart, mps2::timer_clock(), storage, mps2::cmsdk_watchdog()};
// The mode picks where frames go: text results (run) or packets (stream).
class ModeSink final : public slv::firmware::FrameSink {
public:
    slv::firmware::FrameSink* target = nullptr;
    bool emit(const slv::firmware::FrameReport& report) override { return target != nullptr && target->emit(report); }
};

// Received bytes go to the command link in stream mode (it needs the loop: set after both exist).
class ModeCommands final : public slv::firmware::CommandInput {
public:
    slv::firmware::CommandInput* target = nullptr;
    void receive(std::span<const std::uint8_t> bytes) override {
        if (target != nullptr) target->receive(bytes);
    }
};

slv::firmware::ResultTextSink text_sink{uart};
slv::firmware::PacketSink packet_sink{uart, mps2::timer_clock()};
ModeSink sink;
ModeCommands commands;
#if SLV_LINE_STREAMING
slv::firmware::LineStreamingState line_state;
slv::firmware::LineExtraction extraction{line_state};
#else
slv::stripe::StripeExtractor extractor;
slv::firmware::WholeFrameExtraction extraction{extractor};
#endif
slv::firmware::FrameLoop loop{board, extraction, sink, &commands};
slv::firmware::CommandLink command_link{loop, packet_sink, mps2::timer_clock()};

// ---- stderr text (semihosting), no C library
class Line {
public:
    Line& text(const char* s) {
        while (*s != '\0' && used_ + 1 < sizeof buffer_) buffer_[used_++] = *s++;
        return *this;
    }
    Line& number(std::uint64_t value) {
        char digits[21];
        int n = 0;
        do {
            digits[n++] = static_cast<char>('0' + value % 10u);
            value /= 10u;
        } while (value != 0u);
        while (n > 0 && used_ + 1 < sizeof buffer_) buffer_[used_++] = digits[--n];
        return *this;
    }
    void put() {
        text("\n");
        buffer_[used_] = '\0';
        slv_board_puts(buffer_);
        used_ = 0;
    }

private:
    char buffer_[200] = {};
    std::size_t used_ = 0;
};

bool parse_number64(const char* s, std::uint64_t& out) {
    std::uint64_t v = 0;
    if (*s == '\0') return false;
    for (; *s != '\0'; ++s) {
        if (*s < '0' || *s > '9' || v > (0xFFFFFFFFFFFFFFFFull - 9u) / 10u) return false;
        v = v * 10u + static_cast<std::uint64_t>(*s - '0');
    }
    out = v;
    return true;
}

bool parse_number(const char* s, std::uint32_t& out) {
    std::uint64_t v = 0;
    if (!parse_number64(s, v) || v > 0xFFFFFFFFu) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
}

int fail(const char* what, const char* detail = "") {
    Line().text("slv_firmware_qemu: ").text(what).text(detail).put();
    return 2;
}

void print_telemetry(const slv::firmware::TelemetryCounters& t) {
    Line().text("telemetry frames_seen ").number(t.frames_seen).put();
    Line().text("telemetry frames_extracted ").number(t.frames_extracted).put();
    Line().text("telemetry frames_with_features ").number(t.frames_with_features).put();
    Line().text("telemetry frames_with_pose ").number(t.frames_with_pose).put();
    Line().text("telemetry frames_emitted ").number(t.frames_emitted).put();
    for (int r = 0; r < slv::firmware::kDropReasonCount; ++r) {
        Line()
            .text("telemetry dropped ")
            .number(static_cast<unsigned>(r))
            .text(" ")
            .number(t.dropped[static_cast<std::size_t>(r)])
            .text(" (")
            .text(describe(static_cast<slv::firmware::DropReason>(r)))
            .text(")")
            .put();
    }
    for (int s = 0; s < slv::firmware::kStageCount; ++s) {
        const auto& st = t.stages[static_cast<std::size_t>(s)];
        Line()
            .text("telemetry stage ")
            .text(describe(static_cast<Stage>(s)))
            .text(" last_us ")
            .number(st.last_us)
            .text(" worst_us ")
            .number(st.worst_us)
            .text(" overruns ")
            .number(st.overruns)
            .put();
    }
    Line().text("telemetry loop_last_us ").number(t.loop_last_us).text(" loop_worst_us ").number(t.loop_worst_us).put();
    Line().text("telemetry frame_overruns ").number(t.frame_overruns).put();
    Line().text("telemetry watchdog_expiries ").number(t.watchdog_expiries).put();
    Line()
        .text("telemetry link_bytes_out ")
        .number(t.link_bytes_out)
        .text(" link_bytes_in ")
        .number(t.link_bytes_in)
        .text(" link_write_refused ")
        .number(t.link_write_refused)
        .text(" link_bytes_lost_in ")
        .number(t.link_bytes_lost_in)
        .put();
    for (int laser = 0; laser < 2; ++laser) {
        const auto& tb = t.tables[static_cast<std::size_t>(laser)];
        Line()
            .text("telemetry table ")
            .number(static_cast<unsigned>(laser))
            .text(" loaded ")
            .number(tb.loaded ? 1 : 0)
            .text(" storage ")
            .text(describe(tb.storage))
            .text(" check ")
            .text(describe(tb.problem))
            .put();
    }
}

// ---- golden cases: settings, table and frame names from the head of a .expected file
struct GoldenCase {
    slv::firmware::LoopSettings settings{};
    char frame[256] = {};
    char tables[2][256] = {};
};

std::array<char, 4096> text_buffer{};
// Holds every frame path of one stream (the same path repeated).
const char* stream_paths[mps2::HostFileCamera::kMaxFrames] = {};

bool directory_join(char* out, std::size_t capacity, const char* file_path, const char* name) {
    const char* slash = std::strrchr(file_path, '/');
    const std::size_t dir = slash == nullptr ? 0 : static_cast<std::size_t>(slash - file_path + 1);
    const std::size_t name_length = std::strlen(name);
    if (dir + name_length + 1 > capacity) return false;
    std::memcpy(out, file_path, dir);
    std::memcpy(out + dir, name, name_length + 1);
    return true;
}

// The word after `key` at the start of a line, copied into `out`; false if missing.
bool word_after(const char* text, const char* key, int index, char* out, std::size_t capacity) {
    const char* at = std::strstr(text, key);
    if (at == nullptr) return false;
    at += std::strlen(key);
    for (int i = 0; i <= index; ++i) {
        while (*at == ' ') ++at;
        const char* end = at;
        while (*end != '\0' && *end != ' ' && *end != '\n') ++end;
        if (end == at) return false;
        if (i == index) {
            const auto n = static_cast<std::size_t>(end - at);
            if (n + 1 > capacity) return false;
            std::memcpy(out, at, n);
            out[n] = '\0';
        }
        at = end;
    }
    return true;
}

const char* read_case(const char* path, GoldenCase& c) {
    mps2::HostFile file;
    if (!file.open(path, mps2::HostFile::Mode::ReadBinary)) return "cannot open the case file ";
    const long n = file.read(std::span<std::uint8_t>(reinterpret_cast<std::uint8_t*>(text_buffer.data()), text_buffer.size() - 1));
    if (n <= 0) return "cannot read the case file ";
    text_buffer[static_cast<std::size_t>(n)] = '\0';
    const char* text = text_buffer.data();
    char name[200];
    // Frames of the golden folder only ("golden:<file>"); reference frames are not here.
    if (!word_after(text, "\nframe golden:", 0, name, sizeof name) || !directory_join(c.frame, sizeof c.frame, path, name)) {
        return "no golden frame named in ";
    }
    for (int k = 0; k < 2; ++k) {
        if (!word_after(text, "\ntables ", k, name, sizeof name) || !directory_join(c.tables[k], sizeof c.tables[k], path, name)) {
            return "no sheet tables named in ";
        }
    }
    int found = 0;
    char value_text[24];
    std::uint32_t value = 0;
#define SLV_READ_SETTING(field)                                                                                           \
    if (word_after(text, "\nsetting " #field " ", 0, value_text, sizeof value_text) && parse_number(value_text, value)) { \
        c.settings.extraction.field = static_cast<decltype(c.settings.extraction.field)>(value);                          \
        ++found;                                                                                                          \
    }
    SLV_GOLDEN_SETTINGS(SLV_READ_SETTING)
#undef SLV_READ_SETTING
    if (found != slv::test::golden::kGoldenSettingCount) return "a setting is missing in ";
    return nullptr;
}

int run(int argc, const char** argv) {
    std::uint32_t period_us = 0;  // 0: frames unpaced (every file a frame)
    std::uint32_t watchdog_us = 0;
    int i = 0;
    for (; i < argc && argv[i][0] == '-'; ++i) {
        std::uint32_t stall_sequence = 0;
        std::uint32_t stall_us = 0;
        if (std::strcmp(argv[i], "--period") == 0 && i + 1 < argc && parse_number(argv[i + 1], period_us)) {
            ++i;
        } else if (std::strcmp(argv[i], "--watchdog") == 0 && i + 1 < argc && parse_number(argv[i + 1], watchdog_us)) {
            ++i;
        } else if (std::strcmp(argv[i], "--stall") == 0 && i + 3 < argc && parse_number(argv[i + 2], stall_sequence) &&
                   parse_number(argv[i + 3], stall_us)) {
            int stage = -1;
            for (int s = 0; s < slv::firmware::kStageCount; ++s) {
                if (std::strcmp(argv[i + 1], describe(static_cast<Stage>(s))) == 0) stage = s;
            }
            if (stage < 0) return fail("--stall: unknown stage ", argv[i + 1]);
            loop.inject_stall(static_cast<Stage>(stage), stall_sequence, stall_us);
            i += 3;
        } else {
            return fail("bad option ", argv[i]);
        }
    }
    if (i == argc) return fail("run: no case files");
    sink.target = &text_sink;
    bool watchdog_started = false;
    static GoldenCase golden;
    while (i < argc) {
        const char* path = argv[i];
        int frames = 0;
        while (i < argc && std::strcmp(argv[i], path) == 0 && frames < mps2::HostFileCamera::kMaxFrames) {
            ++frames;
            ++i;
        }
        golden = GoldenCase{};
        if (const char* problem = read_case(path, golden)) return fail(problem, path);
        if (period_us > 0) golden.settings.frame_period_us = period_us;
        if (watchdog_us > 0) golden.settings.watchdog_timeout_us = watchdog_us;
        for (int f = 0; f < frames; ++f) stream_paths[f] = golden.frame;
        storage.init(golden.tables[0], golden.tables[1]);
        const slv::stripe::SettingsCheck check = loop.configure(golden.settings);
        if (!check.ok) {
            Line().text("slv_firmware_qemu: ").text(path).text(": refused ").text(check.field).text(": ").text(check.reason).put();
            return 2;
        }
        if (!watchdog_started) {
            loop.start_watchdog([](const slv::firmware::TelemetryCounters& t) { print_telemetry(t); });
            watchdog_started = true;
        }
        camera.init(mps2::timer_clock(), stream_paths, frames, slv_frame_buffer, period_us, 0);
        while (loop.step() != slv::firmware::StepResult::EndOfStream) {
        }
        if (camera.last_problem() != mps2::PgmProblem::None) {
            Line().text("camera: ").text(camera.last_path()).text(": ").text(describe(camera.last_problem())).put();
        }
    }
    uart.flush();
    print_telemetry(loop.telemetry());
    return 0;
}

// The stream: one case's settings and tables, then every frame through the packet sink.
int stream(int argc, const char** argv) {
    slv::firmware::PacketSinkSettings sink_settings{};
    bool stamped = false;
    std::uint64_t first_us = 0;
    std::uint32_t interval_us = 0;
    std::uint32_t exposure_us = 0;
    std::uint32_t commands_first = 0;
    int i = 0;
    for (; i < argc && argv[i][0] == '-'; ++i) {
        if (std::strcmp(argv[i], "--commands") == 0 && i + 1 < argc && parse_number(argv[i + 1], commands_first)) {
            ++i;
        } else if (std::strcmp(argv[i], "--telemetry") == 0 && i + 1 < argc &&
                   parse_number(argv[i + 1], sink_settings.telemetry_every_frames)) {
            ++i;
        } else if (std::strcmp(argv[i], "--no-profiles") == 0) {
            sink_settings.profiles = false;
        } else if (std::strcmp(argv[i], "--stamp") == 0 && i + 3 < argc && parse_number64(argv[i + 1], first_us) &&
                   parse_number(argv[i + 2], interval_us) && parse_number(argv[i + 3], exposure_us)) {
            stamped = true;
            i += 3;
        } else {
            return fail("stream: bad option ", argv[i]);
        }
    }
    if (argc - i < 2) return fail("stream: needs a case file and at least one frame");
    const int frames = argc - i - 1;
    if (frames > mps2::HostFileCamera::kMaxFrames) return fail("stream: more than 64 frames");
    static GoldenCase golden;
    if (const char* problem = read_case(argv[i], golden)) return fail(problem, argv[i]);
    for (int f = 0; f < frames; ++f) stream_paths[f] = argv[i + 1 + f];
    storage.init(golden.tables[0], golden.tables[1]);
    const slv::stripe::SettingsCheck check = loop.configure(golden.settings);
    // With commands first, tables not yet stored are awaited from the host's upload: the loop
    // keeps the settings and stays unconfigured (its frames dropped, counted) until both arrive.
    const bool awaiting_tables = commands_first > 0 && !check.ok && std::strcmp(check.field, "geometry") == 0;
    if (!check.ok && !awaiting_tables) {
        Line().text("slv_firmware_qemu: ").text(argv[i]).text(": refused ").text(check.field).text(": ").text(check.reason).put();
        return 2;
    }
    if (awaiting_tables) Line().text("stream: no sheet tables stored yet (").text(check.reason).text("): awaiting the upload").put();
    sink.target = &packet_sink;
    packet_sink.set(sink_settings);
    packet_sink.attach(&loop, &command_link.parser_counters());
    commands.target = &command_link;
    slv::protocol::DeviceInfo info{};
    const char serial[] = "QEMU-MPS2-AN500";
    const char build[] = "slv_firmware_qemu";
    info.serial_length = static_cast<std::uint8_t>(sizeof serial - 1);
    std::memcpy(info.serial, serial, sizeof serial - 1);
    info.firmware_major = 0;
    info.firmware_minor = 1;
    info.protocol_version = slv::protocol::kProtocolVersion;
    info.build_id_length = static_cast<std::uint8_t>(sizeof build - 1);
    std::memcpy(info.build_id, build, sizeof build - 1);
    command_link.start(info);
    loop.start_watchdog([](const slv::firmware::TelemetryCounters& t) { print_telemetry(t); });
    // Commands first: the loop with a camera that has no frames only takes bytes from the link.
    camera.init(mps2::timer_clock(), stream_paths, 0, slv_frame_buffer, 0, exposure_us);
    const std::uint64_t wait_until = mps2::timer_clock().now_us() + 10'000'000u;
    while (command_link.counters().commands < commands_first && mps2::timer_clock().now_us() < wait_until) {
        (void)loop.step();
        packet_sink.service();
    }
    if (command_link.counters().commands < commands_first) {
        Line().text("stream: only ").number(command_link.counters().commands).text(" commands within 10 s").put();
        return 1;
    }
    camera.init(mps2::timer_clock(), stream_paths, frames, slv_frame_buffer, 0, exposure_us);
    if (stamped) camera.stamp_recorded(first_us, interval_us);
    while (loop.step() != slv::firmware::StepResult::EndOfStream) {
        packet_sink.service();
    }
    if (camera.last_problem() != mps2::PgmProblem::None) {
        Line().text("camera: ").text(camera.last_path()).text(": ").text(describe(camera.last_problem())).put();
    }
    while (packet_sink.queued() > 0) {
        packet_sink.service();
        mps2::cmsdk_watchdog().kick();
    }
    uart.flush();
    print_telemetry(loop.telemetry());
    const slv::firmware::PacketSinkCounters& c = packet_sink.counters();
    Line()
        .text("packets queued ")
        .number(c.packets_queued)
        .text(" frames_refused ")
        .number(c.frames_refused)
        .text(" packets_refused ")
        .number(c.packets_refused)
        .text(" link_short_writes ")
        .number(c.link_short_writes)
        .text(" encode_failures ")
        .number(c.encode_failures)
        .put();
    const slv::firmware::CommandLinkCounters& k = command_link.counters();
    Line()
        .text("commands handled ")
        .number(k.commands)
        .text(" not_commands ")
        .number(k.not_commands)
        .text(" replies_refused ")
        .number(k.replies_refused)
        .text(" reconfigure_failed ")
        .number(k.reconfigure_failed)
        .text(" rx_bytes_skipped ")
        .number(command_link.parser_counters().bytes_skipped)
        .put();
    return 0;
}

int uart_pattern(std::uint32_t records) {
    std::array<std::uint8_t, 264> record{};
    const std::uint64_t start = mps2::timer_clock().now_us();
    for (std::uint32_t k = 0; k < records; ++k) {
        std::uint32_t v = k;
        for (int d = 7; d >= 0; --d) {
            record[static_cast<std::size_t>(d)] = static_cast<std::uint8_t>('0' + v % 10u);
            v /= 10u;
        }
        for (std::size_t b = 0; b < 256; ++b) record[8 + b] = static_cast<std::uint8_t>(b + k);
        std::size_t sent = 0;
        while (sent < record.size()) {
            sent += uart.write(std::span<const std::uint8_t>(record.data() + sent, record.size() - sent));
        }
    }
    uart.flush();
    const std::uint64_t us = mps2::timer_clock().now_us() - start;
    const std::uint64_t bytes = std::uint64_t{records} * record.size();
    Line()
        .text("uart-pattern bytes ")
        .number(bytes)
        .text(" device_us ")
        .number(us)
        .text(" bytes_per_s ")
        .number(us > 0 ? bytes * 1'000'000u / us : 0)
        .put();
    return uart.counters().bytes_out == bytes ? 0 : 1;
}

int uart_echo(std::uint32_t count) {
    std::array<std::uint8_t, 64> buffer{};
    std::uint32_t echoed = 0;
    std::uint64_t last = mps2::timer_clock().now_us();
    while (echoed < count) {
        const std::size_t n = uart.read(std::span<std::uint8_t>(buffer.data(), count - echoed < 64 ? count - echoed : 64));
        if (n == 0) {
            if (mps2::timer_clock().now_us() - last > 10'000'000u) {
                Line().text("uart-echo: nothing received for 10 s, echoed ").number(echoed).put();
                return 1;
            }
            continue;
        }
        last = mps2::timer_clock().now_us();
        std::size_t sent = 0;
        while (sent < n) sent += uart.write(std::span<const std::uint8_t>(buffer.data() + sent, n - sent));
        echoed += static_cast<std::uint32_t>(n);
    }
    uart.flush();
    const slv::board::LinkCounters c = uart.counters();
    Line().text("uart-echo bytes ").number(echoed).text(" lost ").number(c.bytes_lost_in).put();
    return c.bytes_lost_in == 0 ? 0 : 1;
}

// The clock against timer 1 counting raw 25 MHz ticks down from 2^32 - 1 (no interrupt): over
// many of the clock's short periods, with interrupts on and with them masked across a reload.
int time_base() {
    auto& clock = mps2::timer_clock();
    clock.init(100);  // 100 us periods: many reloads in a short run
    auto& t1 = mps2::reg(mps2::timer::kTimer1, mps2::timer::kValue);
    mps2::reg(mps2::timer::kTimer1, mps2::timer::kCtrl) = 0;
    mps2::reg(mps2::timer::kTimer1, mps2::timer::kReload) = 0xFFFFFFFFu;
    mps2::reg(mps2::timer::kTimer1, mps2::timer::kValue) = 0xFFFFFFFFu;
    mps2::reg(mps2::timer::kTimer1, mps2::timer::kCtrl) = mps2::timer::kCtrlEnable;
    const std::uint32_t raw_start = t1;
    const std::uint64_t start = clock.now_us();
    std::uint64_t previous = start;
    std::uint32_t backwards = 0;
    std::uint32_t reads = 0;
    int worst_error_us = 0;
    for (int round = 0; round < 40; ++round) {
        const bool masked = round % 2 == 1;
        if (masked) __asm volatile("cpsid i" ::: "memory");
        const std::uint64_t round_end = clock.now_us() + (masked ? 90 : 500);  // masked: under one period
        for (std::uint64_t now = clock.now_us(); now < round_end; now = clock.now_us()) {
            backwards += now < previous ? 1u : 0u;
            previous = now;
            ++reads;
        }
        const std::uint32_t raw = t1;
        const std::uint64_t now = clock.now_us();
        if (masked) __asm volatile("cpsie i" ::: "memory");
        const auto raw_us = static_cast<std::int64_t>((raw_start - raw) / (mps2::kPeripheralClockHz / 1'000'000));
        const auto err = static_cast<int>(static_cast<std::int64_t>(now - start) - raw_us);
        const int magnitude = err < 0 ? -err : err;
        worst_error_us = magnitude > worst_error_us ? magnitude : worst_error_us;
    }
    const std::uint64_t periods = clock.periods();
    const std::uint32_t interrupts = clock.interrupts();  // IRQ 8 taken (not only the loop's reads)
    Line().text("time-base interrupts ").number(interrupts).put();
    Line()
        .text("time-base reads ")
        .number(reads)
        .text(" backwards ")
        .number(backwards)
        .text(" periods ")
        .number(periods)
        .text(" elapsed_us ")
        .number(clock.now_us() - start)
        .text(" worst_error_us ")
        .number(static_cast<unsigned>(worst_error_us))
        .put();
    return backwards == 0 && periods >= 100 && interrupts >= periods / 2 && worst_error_us <= 2 ? 0 : 1;
}

#if !SLV_LINE_STREAMING
int camera_check(const char* frame_path, const char* bad_path, const char* table_path, const char* copy_path) {
    int failures = 0;
    const char* paths[3] = {frame_path, frame_path, bad_path};
    camera.init(mps2::timer_clock(), paths, 3, slv_frame_buffer, 0, 0);
    slv::board::FrameInfo info{};
    slv::image::ImageView view{};
    if (camera.frame_ready(info, view) != slv::board::CameraStatus::Ready) {
        return fail("camera-check: frame mode refused ", frame_path);
    }
    // Row mode over the same file (the second path): every row equals the frame's.
    std::uint32_t rows = 0;
    std::uint32_t differing = 0;
    slv::board::RowView row{};
    while (rows < info.height && camera.row_ready(row) == slv::board::CameraStatus::Ready) {
        differing += std::memcmp(row.pixels, view.row(row.v), view.width) != 0 || row.v != rows ? 1u : 0u;
        ++rows;
    }
    Line()
        .text("camera-check frame ")
        .number(info.width)
        .text(" x ")
        .number(info.height)
        .text(" rows ")
        .number(rows)
        .text(" differing ")
        .number(differing)
        .text(" sequence ")
        .number(row.frame.sequence)
        .put();
    failures += rows == info.height && differing == 0 && row.frame.sequence == 1 ? 0 : 1;
    const slv::board::CameraStatus bad = camera.frame_ready(info, view);
    Line()
        .text("camera-check bad file: ")
        .text(describe(bad))
        .text(": ")
        .text(camera.last_path())
        .text(": ")
        .text(describe(camera.last_problem()))
        .put();
    failures += bad == slv::board::CameraStatus::Error ? 0 : 1;
    failures += camera.frame_ready(info, view) == slv::board::CameraStatus::EndOfStream ? 0 : 1;

    // Table storage: read one table file, write it to another.
    // In external RAM: a test's buffer, not to count in the on-chip budget.
    [[gnu::section(".ext_ram.table_check")]] static std::array<std::uint8_t, slv::firmware::FrameLoop::kTableBytes> bytes;
    std::size_t size = 0;
    storage.init(table_path, copy_path);
    const slv::board::StorageStatus read = storage.read_table(0, bytes, size);
    const slv::board::StorageStatus written = storage.write_table(1, std::span<const std::uint8_t>(bytes.data(), size));
    Line()
        .text("camera-check table read ")
        .text(describe(read))
        .text(" ")
        .number(size)
        .text(" bytes, written ")
        .text(describe(written))
        .put();
    failures += read == slv::board::StorageStatus::Ok && written == slv::board::StorageStatus::Ok ? 0 : 1;
    return failures == 0 ? 0 : 1;
}
#endif

}  // namespace

int main() {
    static char command_line[1024];
    const char* args[72] = {};
    const int argc = mps2::host_command_line(command_line, sizeof command_line, args, 72);
    mps2::timer_clock().init();
    uart.init();
    if (argc < 2) return fail("usage: run|uart-pattern|uart-echo|time-base ...");
    const char* mode = args[1];
    std::uint32_t n = 0;
    if (std::strcmp(mode, "run") == 0) return run(argc - 2, args + 2);
    if (std::strcmp(mode, "stream") == 0) return stream(argc - 2, args + 2);
    if (std::strcmp(mode, "uart-pattern") == 0 && argc == 3 && parse_number(args[2], n)) return uart_pattern(n);
    if (std::strcmp(mode, "uart-echo") == 0 && argc == 3 && parse_number(args[2], n)) return uart_echo(n);
    if (std::strcmp(mode, "time-base") == 0) return time_base();
#if !SLV_LINE_STREAMING
    if (std::strcmp(mode, "camera-check") == 0 && argc == 6) return camera_check(args[2], args[3], args[4], args[5]);
#endif
    return fail("unknown mode or arguments: ", mode);
}
