#pragma once
// The CMSDK APB peripherals of the mps2-an500 image that the port uses, at the addresses QEMU's
// mps2 model maps them (`info qtree`; ARM's CMSDK reference manual for the register layouts).
// All are clocked at 25 MHz under QEMU (the board's SYSCLK).
#include <cstdint>

namespace slv::board::mps2 {

inline constexpr std::uint32_t kPeripheralClockHz = 25'000'000;

inline volatile std::uint32_t& reg(std::uint32_t base, std::uint32_t offset) {
    return *reinterpret_cast<volatile std::uint32_t*>(base + offset);
}

// CMSDK APB UART: UART0..4 at 0x40004000, 0x40005000, 0x40006000, 0x40007000, 0x40009000.
// QEMU's -serial options connect to them in that order; UART0's RX interrupt is IRQ 0, TX IRQ 1.
namespace uart {
inline constexpr std::uint32_t kUart0 = 0x40004000u;
inline constexpr std::uint32_t kData = 0x000;
inline constexpr std::uint32_t kState = 0x004;  // bit 0 TX full, 1 RX full, 2 TX overrun, 3 RX overrun (write 1 clears)
inline constexpr std::uint32_t kCtrl = 0x008;   // bit 0 TX enable, 1 RX enable, 2..5 interrupt enables
inline constexpr std::uint32_t kIntStatus = 0x00C;
inline constexpr std::uint32_t kBaudDiv = 0x010;  // >= 16; baud = clock / BAUDDIV
inline constexpr std::uint32_t kStateTxFull = 1u << 0;
inline constexpr std::uint32_t kStateRxFull = 1u << 1;
inline constexpr std::uint32_t kStateRxOverrun = 1u << 3;
inline constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
inline constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
}  // namespace uart

// CMSDK APB timer: timer 0 at 0x40000000 (IRQ 8), timer 1 at 0x40001000 (IRQ 9). 32-bit down
// counter from RELOAD to 0, then reloads; the interrupt is raised as it reaches 0.
namespace timer {
inline constexpr std::uint32_t kTimer0 = 0x40000000u;
inline constexpr std::uint32_t kTimer1 = 0x40001000u;
inline constexpr std::uint32_t kCtrl = 0x000;  // bit 0 enable, bit 3 interrupt enable
inline constexpr std::uint32_t kValue = 0x004;
inline constexpr std::uint32_t kReload = 0x008;
inline constexpr std::uint32_t kIntStatus = 0x00C;  // write 1 to clear
inline constexpr std::uint32_t kCtrlEnable = 1u << 0;
inline constexpr std::uint32_t kCtrlIrqEnable = 1u << 3;
}  // namespace timer

// CMSDK APB watchdog at 0x40008000; its interrupt is the NMI on mps2-an500.
namespace watchdog {
inline constexpr std::uint32_t kWatchdog = 0x40008000u;
inline constexpr std::uint32_t kLoad = 0x000;
inline constexpr std::uint32_t kValue = 0x004;
inline constexpr std::uint32_t kControl = 0x008;   // bit 0 interrupt enable, bit 1 reset enable
inline constexpr std::uint32_t kIntClear = 0x00C;  // any write: clears the interrupt, reloads the counter
inline constexpr std::uint32_t kRawIntStatus = 0x010;
inline constexpr std::uint32_t kLock = 0xC00;
inline constexpr std::uint32_t kUnlockKey = 0x1ACCE551u;
inline constexpr std::uint32_t kControlIntEnable = 1u << 0;
inline constexpr std::uint32_t kControlResetEnable = 1u << 1;
}  // namespace watchdog

// Cortex-M7 NVIC.
inline volatile std::uint32_t& nvic_iser(unsigned irq) {
    return *reinterpret_cast<volatile std::uint32_t*>(0xE000E100u + 4u * (irq / 32u));
}

}  // namespace slv::board::mps2
