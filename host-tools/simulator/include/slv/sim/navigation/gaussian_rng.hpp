#pragma once
// Seeded random numbers that are the same with every standard library: std::mt19937_64 is fully
// specified by the standard, std::normal_distribution is not, so the Gaussian transform
// (Marsaglia's polar method) and the uniform mapping are ours.
#include <cmath>
#include <cstdint>
#include <random>

namespace slv::sim {

class GaussianRng {
public:
    explicit GaussianRng(std::uint64_t seed) : engine_(seed) {}

    // Uniform in [0, 1) from the top 53 bits.
    double uniform01() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
    double uniform(double low, double high) { return low + (high - low) * uniform01(); }

    // Standard normal sample (Marsaglia polar method; the second value of each pair is kept).
    double standardNormal()
    {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        double u = 0.0;
        double v = 0.0;
        double s = 0.0;
        do {
            u = 2.0 * uniform01() - 1.0;
            v = 2.0 * uniform01() - 1.0;
            s = u * u + v * v;
        } while (s >= 1.0 || s == 0.0);
        const double factor = std::sqrt(-2.0 * std::log(s) / s);
        spare_ = v * factor;
        has_spare_ = true;
        return u * factor;
    }
    double normal(double mean, double sigma) { return mean + sigma * standardNormal(); }

    std::uint64_t nextRaw() { return engine_(); }

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

} // namespace slv::sim
