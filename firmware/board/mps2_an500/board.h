// Board support for QEMU's mps2-an500 (Cortex-M7): the entry points the vector table names.
#pragma once
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// External interrupt lines wired on the AN500 image (QEMU models 32 for the mps2 boards).
#define SLV_BOARD_IRQ_COUNT 32
// CMSDK APB timer 0 (0x40000000): the time base's period interrupt.
#define SLV_BOARD_IRQ_TIMER0 8

void Reset_Handler(void);
// Every fault and unexpected exception enters here (naked: passes the stacked frame on).
void slv_fault_entry(void);
// The NMI (the CMSDK watchdog's interrupt) and timer 0's interrupt: the fault entry unless a
// driver defines them (cmsdk_watchdog.cpp, timer_clock.cpp).
void slv_board_nmi_handler(void);
void slv_board_timer0_handler(void);

// Stops the program with `status` as QEMU's exit status (semihosting); never returns.
__attribute__((noreturn)) void slv_board_exit(int status);
// Writes a NUL-terminated string to the host's stderr (semihosting SYS_WRITE0).
void slv_board_puts(const char* text);
// A semihosting call (operation in r0, argument block in r1); returns the host's r0.
uintptr_t slv_board_semihost(uintptr_t op, uintptr_t arg);

#ifdef __cplusplus
}
#endif
