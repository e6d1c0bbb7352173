// Board support for QEMU's mps2-an500 (Cortex-M7): the entry points the vector table names.
#pragma once
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// External interrupt lines wired on the AN500 image (QEMU models 32 for the mps2 boards).
#define SLV_BOARD_IRQ_COUNT 32

void Reset_Handler(void);
// Every fault and unexpected exception enters here (naked: passes the stacked frame on).
void slv_fault_entry(void);

// Stops the program with `status` as QEMU's exit status (semihosting); never returns.
__attribute__((noreturn)) void slv_board_exit(int status);
// Writes a NUL-terminated string to the host's stderr (semihosting SYS_WRITE0).
void slv_board_puts(const char* text);

#ifdef __cplusplus
}
#endif
