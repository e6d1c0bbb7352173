#pragma once
// The time base on QEMU's mps2-an500: CMSDK APB timer 0, a 32-bit down counter at 25 MHz (40 ns
// ticks), reloaded every `period_us`. Every read of the counter (now_us() and the timer's
// interrupt, IRQ 8, once a period) counts a reload when the value is above the last one read: the
// periods in 64 bits plus the ticks into the current one. Resolution 1 us; no wrap in 584,000
// years. Not the interrupt alone: under QEMU the counter shows the reload before the interrupt
// flag is set, and the measured clock stepped back by a period when the two were combined.
// Under QEMU the timer runs on QEMU's virtual clock: host time, unless -icount makes it follow
// the instruction count (docs/firmware.md). Correct as long as the counter is read at least once
// a period: interrupts must not stay masked for a whole period.
#include <cstdint>

#include "../board.hpp"

namespace slv::board::mps2 {

class TimerClock final : public Clock {
public:
    // 1 s periods by default: one interrupt a second. period_us 1..171,000,000 (32-bit ticks).
    void init(std::uint32_t period_us = 1'000'000);
    std::uint64_t now_us() override;
    [[nodiscard]] std::uint64_t periods() const { return periods_; }
    [[nodiscard]] std::uint32_t interrupts() const { return interrupts_; }

    void on_interrupt();  // the timer's IRQ handler calls this

private:
    std::uint64_t observe(bool from_interrupt);  // with the interrupt masked (or from it)

    std::uint64_t periods_ = 0;
    std::uint32_t last_value_ = 0;
    bool read_since_interrupt_ = true;
    volatile std::uint32_t interrupts_ = 0;
    std::uint32_t period_us_ = 1'000'000;
    std::uint32_t reload_ = 0;
};

// The one time base of the image (the IRQ handler needs it).
TimerClock& timer_clock();

}  // namespace slv::board::mps2
