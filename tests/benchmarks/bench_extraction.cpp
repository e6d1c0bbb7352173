// Stripe extraction speed on full 1280 x 1024 frames, in one run: the memory-read floor (sum of
// every byte), the fixed-point core (StripeExtractor::extract), the OpenCV baseline
// (tests/opencv/) and the core's stages. Prints ms/frame and the ratios core/floor and
// opencv/core from the same run's medians.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bench_core_stages.hpp"
#include "bench_frames.hpp"
#include "opencv_pipeline.hpp"
#include "pgm_mat.hpp"
#include "slv/stripe/extractor.hpp"

namespace {

using slv::bench::BenchFrame;

void set_frame_rate(benchmark::State& state) {
    state.counters["frames/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

// The floor: one pass that reads every byte once, with the same compiler flags as the core.
// Not inlined, so the loop is compiled on its own as the core's loops are.
[[gnu::noinline]] std::uint32_t sum_all_bytes(const std::uint8_t* pixels, std::size_t size) {
    std::uint32_t sum = 0;  // <= 1280 x 1024 x 255 < 2^32
    for (std::size_t i = 0; i < size; ++i) {
        sum += pixels[i];
    }
    return sum;
}

// A frame to work on: the same one every time (hot in the caches) or the next of the stream
// (read from memory, as a new camera frame is).
class FrameSource {
public:
    FrameSource(const BenchFrame* frame, bool streamed) : frame_(frame), streamed_(streamed) {}
    const cv::Mat& next() {
        if (!streamed_) {
            return frame_->image;
        }
        index_ = (index_ + 1) % frame_->stream.size();
        return frame_->stream[index_];
    }

private:
    const BenchFrame* frame_;
    bool streamed_;
    std::size_t index_ = 0;
};

void bench_floor(benchmark::State& state, const BenchFrame* frame, bool streamed) {
    FrameSource source(frame, streamed);
    const std::size_t size = frame->image.total();
    for (auto _ : state) {
        benchmark::DoNotOptimize(sum_all_bytes(source.next().ptr<std::uint8_t>(0), size));
    }
    set_frame_rate(state);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(size));
}

void bench_core(benchmark::State& state, const BenchFrame* frame, bool streamed) {
    static auto extractor = std::make_unique<slv::stripe::StripeExtractor>();  // ~150 KiB: not on the stack
    if (!extractor->configure(frame->settings, frame->geometry).ok) {
        state.SkipWithError("settings refused");
        return;
    }
    FrameSource source(frame, streamed);
    for (auto _ : state) {
        benchmark::DoNotOptimize(&extractor->extract(slv::opencv_reference::image_view(source.next())));
        benchmark::ClobberMemory();
    }
    set_frame_rate(state);
}

// OpenCV on `threads` threads: 1 as the core runs (the baseline), or every core ("opencv_mt").
void bench_opencv(benchmark::State& state, const BenchFrame* frame, int threads, bool streamed) {
    FrameSource source(frame, streamed);
    const int previous_threads = cv::getNumThreads();
    cv::setNumThreads(threads);
    slv::opencv_reference::ReferenceResult result;
    for (auto _ : state) {
        slv::opencv_reference::run_reference_pipeline(source.next(), frame->settings, frame->geometry, result);
        benchmark::DoNotOptimize(result.stripes[0].columns.data());
        benchmark::ClobberMemory();
    }
    cv::setNumThreads(previous_threads);
    set_frame_rate(state);
}

// Console output as usual, and the median real and CPU time of every benchmark, for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
public:
    struct Times {
        double real_ms = 0.0;
        double cpu_ms = 0.0;
    };

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs) {
            const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
            const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
            if (!run.error_occurred && (median || single)) {
                const double to_ms = 1e3 / benchmark::GetTimeUnitMultiplier(run.time_unit);
                times_[run.run_name.function_name] = {run.GetAdjustedRealTime() * to_ms, run.GetAdjustedCPUTime() * to_ms};
            }
        }
    }

    [[nodiscard]] Times get(const std::string& name) const {
        const auto it = times_.find(name);
        return it == times_.end() ? Times{} : it->second;
    }

private:
    std::map<std::string, Times> times_;
};

double ratio(double a, double b) { return b > 0.0 ? a / b : 0.0; }

void print_ratios(const SummaryReporter& reporter, const std::vector<BenchFrame>& frames, const std::string& prefix,
                  const char* title) {
    std::printf("\n%s: median ms/frame, real time (cpu time)\n", title);
    std::printf("%-26s %16s %16s %16s %16s %11s %12s\n", "frame", "floor", "core", "opencv", "opencv_mt",
                "core/floor", "opencv/core");
    SummaryReporter::Times floor_total;
    SummaryReporter::Times core_total;
    SummaryReporter::Times opencv_total;
    for (const BenchFrame& frame : frames) {
        const auto floor = reporter.get(prefix + "floor/" + frame.name);
        const auto core = reporter.get(prefix + "core/" + frame.name);
        const auto opencv = reporter.get(prefix + "opencv/" + frame.name);
        const auto opencv_mt = reporter.get(prefix + "opencv_mt/" + frame.name);
        if (floor.real_ms <= 0.0 || core.real_ms <= 0.0 || opencv.real_ms <= 0.0) {
            continue;  // filtered out of this run
        }
        floor_total = {floor_total.real_ms + floor.real_ms, floor_total.cpu_ms + floor.cpu_ms};
        core_total = {core_total.real_ms + core.real_ms, core_total.cpu_ms + core.cpu_ms};
        opencv_total = {opencv_total.real_ms + opencv.real_ms, opencv_total.cpu_ms + opencv.cpu_ms};
        std::printf("%-26s %7.3f (%6.3f) %7.3f (%6.3f) %7.3f (%6.3f) %7.3f (%6.3f) %11.2f %12.2f\n", frame.name.c_str(),
                    floor.real_ms, floor.cpu_ms, core.real_ms, core.cpu_ms, opencv.real_ms, opencv.cpu_ms,
                    opencv_mt.real_ms, opencv_mt.cpu_ms, ratio(core.real_ms, floor.real_ms),
                    ratio(opencv.real_ms, core.real_ms));
    }
    std::printf("\nratio core/floor = %.2f, opencv/core = %.2f (real time, sums over the frames; opencv on 1 thread)\n",
                ratio(core_total.real_ms, floor_total.real_ms), ratio(opencv_total.real_ms, core_total.real_ms));
    std::printf("cpu time:  core/floor = %.2f, opencv/core = %.2f. Targets: core/floor <= 3, opencv/core >= 5.\n",
                ratio(core_total.cpu_ms, floor_total.cpu_ms), ratio(opencv_total.cpu_ms, core_total.cpu_ms));
}

void print_summary(const SummaryReporter& reporter, const std::vector<BenchFrame>& frames) {
    print_ratios(reporter, frames, "", "frame hot in the caches (the same frame every time)");
    print_ratios(reporter, frames, "stream_",
                 "frames from memory (a new copy every time, as from the camera: the floor is memory-bound)");
    if (reporter.get("stage/row_sums/" + frames.front().name).real_ms <= 0.0 ||
        reporter.get("core/" + frames.front().name).real_ms <= 0.0) {
        return;  // the stages (or the core) were filtered out of this run
    }
    std::printf("\ncore stages, median ms/frame (real time), both stripes:\n%-24s", "stage");
    for (const BenchFrame& frame : frames) {
        std::printf(" %26s", frame.name.c_str());
    }
    std::printf("\n");
    std::vector<double> stage_sum(frames.size(), 0.0);
    for (const std::string& stage : slv::bench::core_stage_names()) {
        std::printf("%-24s", stage.c_str());
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const double ms = reporter.get("stage/" + stage + "/" + frames[f].name).real_ms;
            const double core = reporter.get("core/" + frames[f].name).real_ms;
            stage_sum[f] += ms;
            std::printf(" %16.3f (%5.1f %%)", ms, 100.0 * ratio(ms, core));
        }
        std::printf("\n");
    }
    std::printf("%-24s", "sum of stages");
    for (std::size_t f = 0; f < frames.size(); ++f) {
        std::printf(" %16.3f (%5.1f %%)", stage_sum[f], 100.0 * ratio(stage_sum[f], reporter.get("core/" + frames[f].name).real_ms));
    }
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    // Defaults that keep a run under a minute on 2 cores; later command-line flags override them.
    std::vector<char*> args{argv[0]};
    std::string repetitions = "--benchmark_repetitions=5";
    std::string aggregates = "--benchmark_report_aggregates_only=true";
    std::string min_time = "--benchmark_min_time=0.1";
    args.insert(args.end(), {repetitions.data(), aggregates.data(), min_time.data()});
    args.insert(args.end(), argv + 1, argv + argc);
    int count = static_cast<int>(args.size());
    benchmark::Initialize(&count, args.data());
    if (benchmark::ReportUnrecognizedArguments(count, args.data())) {
        return 1;
    }
    const std::vector<BenchFrame> frames = slv::bench::load_reference_frames();
    for (const bool streamed : {false, true}) {
        const std::string prefix = streamed ? "stream_" : "";
        for (const BenchFrame& frame : frames) {
            benchmark::RegisterBenchmark((prefix + "floor/" + frame.name).c_str(), bench_floor, &frame, streamed)
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark((prefix + "core/" + frame.name).c_str(), bench_core, &frame, streamed)
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark((prefix + "opencv/" + frame.name).c_str(), bench_opencv, &frame, 1, streamed)
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark((prefix + "opencv_mt/" + frame.name).c_str(), bench_opencv, &frame,
                                         cv::getNumberOfCPUs(), streamed)
                ->Unit(benchmark::kMillisecond);
        }
    }
    slv::bench::register_core_stage_benchmarks(frames);
    SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_summary(reporter, frames);
    benchmark::Shutdown();
    return 0;
}
