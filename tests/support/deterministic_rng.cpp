#include "deterministic_rng.hpp"

#include <cmath>

namespace slv::test {

double DeterministicRng::uniform() {
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double DeterministicRng::gaussian() {
    if (has_spare_) {
        has_spare_ = false;
        return spare_;
    }
    double x = 0.0;
    double y = 0.0;
    double s = 0.0;
    do {
        x = 2.0 * uniform() - 1.0;
        y = 2.0 * uniform() - 1.0;
        s = x * x + y * y;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = y * f;
    has_spare_ = true;
    return x * f;
}

double DeterministicRng::poisson(double mean) {
    if (!(mean > 0.0)) return 0.0;
    if (mean < 30.0) {
        const double limit = std::exp(-mean);
        double product = uniform();
        double k = 0.0;
        while (product > limit) {
            product *= uniform();
            k += 1.0;
        }
        return k;
    }
    const double k = std::floor(mean + std::sqrt(mean) * gaussian() + 0.5);
    return k < 0.0 ? 0.0 : k;
}

}  // namespace slv::test
