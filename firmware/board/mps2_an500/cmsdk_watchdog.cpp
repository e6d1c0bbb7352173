#include "cmsdk_watchdog.hpp"

#include "board.h"
#include "cmsdk.hpp"

namespace slv::board::mps2 {
namespace {
CmsdkWatchdog the_watchdog;

char* append_decimal(char* out, std::uint32_t value) {
    char digits[10];
    int n = 0;
    do {
        digits[n++] = static_cast<char>('0' + value % 10u);
        value /= 10u;
    } while (value != 0u);
    while (n > 0) *out++ = digits[--n];
    return out;
}
}  // namespace

CmsdkWatchdog& cmsdk_watchdog() { return the_watchdog; }

void CmsdkWatchdog::start(std::uint32_t timeout_us, ExpiryHook hook, void* context) {
    hook_ = hook;
    context_ = context;
    timeout_us_ = timeout_us;
    const std::uint32_t ticks_per_us = kPeripheralClockHz / 1'000'000;
    const std::uint32_t max_us = 0xFFFFFFFFu / ticks_per_us;
    reg(watchdog::kWatchdog, watchdog::kLock) = watchdog::kUnlockKey;
    reg(watchdog::kWatchdog, watchdog::kLoad) = (timeout_us < max_us ? timeout_us : max_us) * ticks_per_us;
    reg(watchdog::kWatchdog, watchdog::kIntClear) = 1;
    reg(watchdog::kWatchdog, watchdog::kControl) = watchdog::kControlIntEnable;
    reg(watchdog::kWatchdog, watchdog::kLock) = 0;
}

void CmsdkWatchdog::kick() {
    reg(watchdog::kWatchdog, watchdog::kLock) = watchdog::kUnlockKey;
    reg(watchdog::kWatchdog, watchdog::kIntClear) = 1;  // clears and reloads the counter
    reg(watchdog::kWatchdog, watchdog::kLock) = 0;
}

void CmsdkWatchdog::on_expiry() {
    if (hook_ != nullptr) {
        hook_(context_);
    }
    char line[96];
    char* out = line;
    for (const char* t = "\n*** WATCHDOG: frame loop stuck, no kick within "; *t != '\0'; ++t) *out++ = *t;
    out = append_decimal(out, timeout_us_);
    for (const char* t = " us\n"; *t != '\0'; ++t) *out++ = *t;
    *out = '\0';
    slv_board_puts(line);
    slv_board_exit(kWatchdogExitStatus);
}

}  // namespace slv::board::mps2

extern "C" void slv_board_nmi_handler(void) {
    // The NMI is the watchdog's only when its interrupt is raised; anything else is a fault.
    if ((slv::board::mps2::reg(slv::board::mps2::watchdog::kWatchdog, slv::board::mps2::watchdog::kRawIntStatus) & 1u) == 0) {
        slv_board_puts("\n*** FAULT: NMI (exception 2), not the watchdog's\n");
        slv_board_exit(128 + 2);
    }
    slv::board::mps2::cmsdk_watchdog().on_expiry();
}
