#pragma once
// The time base on QEMU's mps2-an500: CMSDK APB timer 0, a 32-bit down counter at 25 MHz (40 ns
// ticks), reloaded every `period_us`; its interrupt (IRQ 8) counts the periods in 64 bits, and
// now_us() adds the ticks into the current period. Resolution 1 us; no wrap in 584,000 years.
// Under QEMU the timer runs on QEMU's virtual clock: host time, unless -icount makes it follow
// the instruction count (docs/firmware.md).
#include <cstdint>

#include "../board.hpp"

namespace slv::board::mps2 {

class TimerClock final : public Clock {
public:
    // 1 s periods by default: one interrupt a second. period_us 1..171,000,000 (32-bit ticks).
    void init(std::uint32_t period_us = 1'000'000);
    std::uint64_t now_us() override;
    [[nodiscard]] std::uint64_t periods() const { return periods_; }

    void on_interrupt();  // the timer's IRQ handler calls this

private:
    volatile std::uint64_t periods_ = 0;
    std::uint32_t period_us_ = 1'000'000;
    std::uint32_t reload_ = 0;
};

// The one time base of the image (the IRQ handler needs it).
TimerClock& timer_clock();

}  // namespace slv::board::mps2
