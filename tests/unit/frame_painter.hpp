#pragma once
// Draws small stripe frames for the unit tests with integer arithmetic only, so the same frame
// appears on the host and on the Cortex-M7 target.
#include <cstdint>
#include <vector>

#include "slv/image/image_view.hpp"

namespace slv::test {

class FramePainter {
public:
    FramePainter(std::uint16_t width, std::uint16_t height, std::uint8_t background)
        : width_(width), height_(height), pixels_(std::size_t{width} * height, background) {}

    // A stripe cross-section in column u: a tent of given peak above the current value, centred at
    // centre_q8 (1/256 px), half-width in px. Its gray-gravity centre over the whole tent is the
    // tent's centre up to the sampling error of a 1-px grid (< 0.01 px for half-widths >= 3).
    void tent(std::uint16_t u, std::int32_t centre_q8, std::int32_t half_width, std::int32_t peak) {
        for (std::int32_t v = (centre_q8 >> 8) - half_width - 1; v <= (centre_q8 >> 8) + half_width + 1; ++v) {
            if (v < 0 || v >= height_) {
                continue;
            }
            const std::int32_t distance_q8 = v * 256 - centre_q8;
            const std::int32_t d = distance_q8 < 0 ? -distance_q8 : distance_q8;
            const std::int32_t level = peak * (half_width * 256 - d) / (half_width * 256);
            if (level > 0) {
                add(u, static_cast<std::uint16_t>(v), level);
            }
        }
    }

    // A horizontal stripe over columns [u0, u1] at a constant centre.
    void stripe(std::uint16_t u0, std::uint16_t u1, std::int32_t centre_q8, std::int32_t half_width,
                std::int32_t peak) {
        for (std::uint16_t u = u0; u <= u1; ++u) {
            tent(u, centre_q8, half_width, peak);
        }
    }

    void add(std::uint16_t u, std::uint16_t v, std::int32_t amount) {
        std::uint8_t& p = pixels_[std::size_t{v} * width_ + u];
        const std::int32_t value = p + amount;
        p = static_cast<std::uint8_t>(value > 255 ? 255 : (value < 0 ? 0 : value));
    }

    void set(std::uint16_t u, std::uint16_t v, std::uint8_t value) { pixels_[std::size_t{v} * width_ + u] = value; }

    // A filled square blob of given side and gray value.
    void blob(std::uint16_t u, std::uint16_t v, std::uint16_t side, std::uint8_t value) {
        for (std::uint16_t dv = 0; dv < side; ++dv) {
            for (std::uint16_t du = 0; du < side; ++du) {
                set(static_cast<std::uint16_t>(u + du), static_cast<std::uint16_t>(v + dv), value);
            }
        }
    }

    // Deterministic pseudo-random noise of +-amplitude (a 32-bit LCG: identical everywhere).
    void noise(std::int32_t amplitude, std::uint32_t seed) {
        std::uint32_t state = seed;
        for (auto& p : pixels_) {
            state = state * 1664525U + 1013904223U;
            const auto r = static_cast<std::int32_t>((state >> 16) % static_cast<std::uint32_t>(2 * amplitude + 1)) - amplitude;
            const std::int32_t value = p + r;
            p = static_cast<std::uint8_t>(value > 255 ? 255 : (value < 0 ? 0 : value));
        }
    }

    [[nodiscard]] image::ImageView view() const { return image::ImageView{pixels_.data(), width_, height_, width_}; }
    [[nodiscard]] std::vector<std::uint8_t>& pixels() { return pixels_; }

private:
    std::uint16_t width_;
    std::uint16_t height_;
    std::vector<std::uint8_t> pixels_;
};

}  // namespace slv::test
