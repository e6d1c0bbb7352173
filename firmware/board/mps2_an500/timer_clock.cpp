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
    reg(timer::kTimer0, timer::kCtrl) = 0;
    reg(timer::kTimer0, timer::kReload) = reload_;
    reg(timer::kTimer0, timer::kValue) = reload_;
    reg(timer::kTimer0, timer::kIntStatus) = 1;
    nvic_iser(SLV_BOARD_IRQ_TIMER0) = 1u << (SLV_BOARD_IRQ_TIMER0 % 32);
    reg(timer::kTimer0, timer::kCtrl) = timer::kCtrlEnable | timer::kCtrlIrqEnable;
}

std::uint64_t TimerClock::now_us() {
    std::uint64_t before = 0;
    std::uint64_t after = 0;
    std::uint32_t value = 0;
    std::uint32_t pending = 0;
    do {  // again if the interrupt counted a period meanwhile
        before = periods_;
        value = reg(timer::kTimer0, timer::kValue);
        pending = reg(timer::kTimer0, timer::kIntStatus) & 1u;
        after = periods_;
    } while (before != after);
    // The counter reloaded but the interrupt has not run yet (interrupts masked, or its latency):
    // a value read just after the reload is high, count that period. A low value with the flag set
    // was read before the reload, in the period the flag ends.
    if (pending != 0 && value > reload_ / 2) {
        ++before;
    }
    const std::uint32_t elapsed_ticks = reload_ - (value <= reload_ ? value : reload_);
    return before * period_us_ + elapsed_ticks / kTicksPerUs;
}

void TimerClock::on_interrupt() {
    reg(timer::kTimer0, timer::kIntStatus) = 1;
    periods_ = periods_ + 1;
}

}  // namespace slv::board::mps2

extern "C" void slv_board_timer0_handler(void) { slv::board::mps2::timer_clock().on_interrupt(); }
