#pragma once
// Per-stage timing of StripeExtractor::extract, by calling the core's stage functions in the
// same order on the same inputs (both stripes per frame): tells where the core's time goes.
#include <string>
#include <vector>

#include "bench_frames.hpp"

namespace slv::bench {

// Stage names in pipeline order; the benchmarks are named "stage/<stage>/<frame>".
[[nodiscard]] const std::vector<std::string>& core_stage_names();

// `frames` must outlive the benchmark run.
void register_core_stage_benchmarks(const std::vector<BenchFrame>& frames);

}  // namespace slv::bench
