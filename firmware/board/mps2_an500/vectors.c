// The Cortex-M7 vector table for QEMU's mps2-an500. Placed at 0x00000000 by the linker scripts;
// the core loads the initial stack pointer and the reset vector from it.
#include <stdint.h>

#include "board.h"

extern uint32_t __stack_top;  // linker script: initial main stack, top of on-chip RAM

typedef void (*VectorEntry)(void);

// Exceptions nobody handles on purpose are faults here: report and stop (faults.c).
#define SLV_FAULT_VECTOR ((VectorEntry)slv_fault_entry)

// Designated entries override the range default on purpose.
#pragma GCC diagnostic ignored "-Woverride-init"
__attribute__((section(".isr_vector"), used)) const VectorEntry slv_vector_table[16 + SLV_BOARD_IRQ_COUNT] = {
    (VectorEntry)(uintptr_t)&__stack_top,
    Reset_Handler,
    slv_board_nmi_handler,  // NMI: the CMSDK watchdog's interrupt on mps2-an500
    SLV_FAULT_VECTOR,       // HardFault
    SLV_FAULT_VECTOR,       // MemManage
    SLV_FAULT_VECTOR,       // BusFault
    SLV_FAULT_VECTOR,       // UsageFault
    0,
    0,
    0,
    0,                                                         // reserved
    SLV_FAULT_VECTOR,                                          // SVCall
    SLV_FAULT_VECTOR,                                          // DebugMonitor
    0,                                                         // reserved
    SLV_FAULT_VECTOR,                                          // PendSV
    SLV_FAULT_VECTOR,                                          // SysTick
    [16 ... 16 + SLV_BOARD_IRQ_COUNT - 1] = SLV_FAULT_VECTOR,  // external interrupts nobody handles
    [16 + SLV_BOARD_IRQ_TIMER0] = slv_board_timer0_handler,
};
