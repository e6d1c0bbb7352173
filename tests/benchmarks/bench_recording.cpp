// Reading a recording: the reader's CRC-32 work (each record's CRC and the register pass its
// resynchronisation uses) on 24 full frames of 1280 x 1024, intact and with every fourth record
// damaged. The recording is written once to a temporary file and read from memory, so the disk
// is not measured.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "slv/recording/recording_reader.hpp"
#include "slv/recording/recording_writer.hpp"

namespace {

constexpr int kFrames = 24;
constexpr std::uint16_t kWidth = 1280, kHeight = 1024;

std::vector<std::uint8_t> make_recording() {
    const auto path = std::filesystem::temp_directory_path() / "slv_bench_recording.slvrec";
    {
        slv::recording::RecordingWriter writer(path);
        std::vector<std::uint8_t> pixels(std::size_t{kWidth} * kHeight);
        std::uint32_t x = 12345;
        for (int f = 0; f < kFrames; ++f) {
            for (auto& p : pixels) p = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);
            writer.write_frame(f * 11111, 2000, static_cast<std::uint32_t>(f), kWidth, kHeight, pixels);
        }
        writer.finish();
    }
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    return bytes;
}

void read_all(benchmark::State& state, const std::vector<std::uint8_t>& bytes) {
    for (auto _ : state) {
        slv::recording::RecordingReader reader(bytes, "bench");
        std::size_t records = 0;
        while (reader.next()) ++records;
        benchmark::DoNotOptimize(records);
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(bytes.size()));
}

void BM_RecordingReadIntact(benchmark::State& state) {
    static const std::vector<std::uint8_t> bytes = make_recording();
    read_all(state, bytes);
}

void BM_RecordingReadDamaged(benchmark::State& state) {
    static const std::vector<std::uint8_t> bytes = [] {
        std::vector<std::uint8_t> b = make_recording();
        const std::size_t record = b.size() / kFrames;
        for (std::size_t at = record / 2; at < b.size(); at += 4 * record) b[at] ^= 0x5A;  // payload CRCs fail
        return b;
    }();
    read_all(state, bytes);
}

}  // namespace

BENCHMARK(BM_RecordingReadIntact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecordingReadDamaged)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
