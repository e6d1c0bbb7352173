#pragma once
// A seeded random source whose output is the same with every standard library: std::mt19937_64
// is fully specified by the standard, the distributions of <random> are not, so the transforms
// to uniform, Gaussian and Poisson variates are written out here.
#include <cstdint>
#include <random>

namespace slv::test {

class DeterministicRng {
public:
    explicit DeterministicRng(std::uint64_t seed) : engine_(seed) {}

    [[nodiscard]] std::uint64_t next_u64() { return engine_(); }
    // Uniform in [0, 1), 53 random bits.
    [[nodiscard]] double uniform();
    // Uniform in [lo, hi).
    [[nodiscard]] double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Standard normal (Marsaglia polar method; the second variate of each pair is kept for the next call).
    [[nodiscard]] double gaussian();
    // Poisson with mean `mean` >= 0: exact (Knuth) below 30, a rounded Gaussian approximation above.
    [[nodiscard]] double poisson(double mean);

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace slv::test
