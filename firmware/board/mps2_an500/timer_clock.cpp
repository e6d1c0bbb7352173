#include "timer_clock.hpp"

#include "board.h"
#include "cmsdk.hpp"

namespace slv::board::mps2 {
namespace {
constexpr std::uint32_t kTicksPerUs = kPeripheralClockHz / 1'000'000;
TimerClock the_clock;
}  // namespace

TimerClock& timer_clock() { return the_clock; }

void TimerClock::init(std::uint32_t period_us) {
    period_us_ = period_us;
    reload_ = period_us * kTicksPerUs - 1;  // the counter runs reload..0: period_us * 25 ticks a period
    periods_ = 0;
    interrupts_ = 0;
    last_value_ = reload_;
    read_since_interrupt_ = true;
    reg(timer::kTimer0, timer::kCtrl) = 0;
    reg(timer::kTimer0, timer::kReload) = reload_;
    reg(timer::kTimer0, timer::kValue) = reload_;
    reg(timer::kTimer0, timer::kIntStatus) = 1;
    nvic_iser(SLV_BOARD_IRQ_TIMER0) = 1u << (SLV_BOARD_IRQ_TIMER0 % 32);
    reg(timer::kTimer0, timer::kCtrl) = timer::kCtrlEnable | timer::kCtrlIrqEnable;
}

std::uint64_t TimerClock::observe(bool from_interrupt) {
    // A down counter that reads higher than last time has reloaded once since (it is read at least
    // once a period). The interrupt follows a reload: with no read since the last interrupt, it
    // counts that reload whatever the value (two interrupt reads a period apart may show any order).
    const std::uint32_t value = reg(timer::kTimer0, timer::kValue);
    if (value > last_value_ || (from_interrupt && !read_since_interrupt_)) {
        ++periods_;
    }
    last_value_ = value;
    read_since_interrupt_ = !from_interrupt;
    const std::uint32_t elapsed_ticks = reload_ - (value <= reload_ ? value : reload_);
    return periods_ * period_us_ + elapsed_ticks / kTicksPerUs;
}

std::uint64_t TimerClock::now_us() {
    // The interrupt observes the counter too: no interrupt between the read and the update.
    std::uint32_t primask = 0;
    __asm volatile("mrs %0, primask\n cpsid i" : "=r"(primask)::"memory");
    const std::uint64_t now = observe(false);
    __asm volatile("msr primask, %0" ::"r"(primask) : "memory");
    return now;
}

void TimerClock::on_interrupt() {
    reg(timer::kTimer0, timer::kIntStatus) = 1;
    interrupts_ = interrupts_ + 1;
    (void)observe(true);
}

}  // namespace slv::board::mps2

extern "C" void slv_board_timer0_handler(void) { slv::board::mps2::timer_clock().on_interrupt(); }
