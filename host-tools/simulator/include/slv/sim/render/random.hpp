#pragma once
// Seeded random numbers that give the same bytes with every standard library: std::mt19937_64 is
// fully specified, the <random> distributions are not, so the transforms are written out here.
#include <cmath>
#include <cstdint>
#include <random>

namespace slv::sim::render {

class Random {
public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    // Uniform in [0, 1), 53 random bits.
    double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
    // Standard normal, Marsaglia polar method (the pair's second value is kept).
    double gaussian() {
        if (has_spare_) { has_spare_ = false; return spare_; }
        double x, y, r2;
        do {  // both coordinates from one 64-bit draw (32 bits each is plenty for image noise)
            const std::uint64_t bits = engine_();
            x = static_cast<double>(bits >> 32) * (2.0 / 4294967296.0) - 1.0;
            y = static_cast<double>(bits & 0xFFFFFFFFULL) * (2.0 / 4294967296.0) - 1.0;
            r2 = x * x + y * y;
        } while (r2 >= 1.0 || r2 == 0.0);
        const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
        spare_ = y * scale;
        has_spare_ = true;
        return x * scale;
    }
    // Poisson: exact (Knuth) below a mean of 30, rounded Gaussian above.
    double poisson(double mean) {
        if (mean <= 0.0) return 0.0;
        if (mean >= 30.0) return std::max(0.0, std::round(mean + std::sqrt(mean) * gaussian()));
        const double limit = std::exp(-mean);
        double k = 0.0, p = uniform();
        while (p > limit) { p *= uniform(); k += 1.0; }
        return k;
    }

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace slv::sim::render
