// Reset: enable the FPU, set up fault reporting, copy .data, then enter the C runtime's _start
// (newlib's rdimon crt0 in the semihosted flavour, image_start.c in the firmware image).
#include <stdint.h>
#include <string.h>

#include "board.h"

#define SCB_SHCSR (*(volatile uint32_t*)0xE000ED24u)
#define SCB_CCR (*(volatile uint32_t*)0xE000ED14u)

extern uint32_t __data_start__, __data_end__, __data_load__;  // linker script
extern void _start(void);

__attribute__((noreturn, used)) void slv_board_reset(void) {
    // MemManage, BusFault and UsageFault get their own handlers (reported by name) instead of
    // escalating to HardFault; integer division by zero traps instead of returning 0.
    SCB_SHCSR |= (1u << 16) | (1u << 17) | (1u << 18);
    SCB_CCR |= (1u << 4);
    // Initialised data lives in flash (LMA) and runs from RAM (VMA); neither crt0 copies it.
    memcpy(&__data_start__, &__data_load__, (size_t)((char*)&__data_end__ - (char*)&__data_start__));
    _start();
    slv_board_exit(1);  // _start never returns; if it did, that is a failure
}

// Naked and in assembly: the FPU (CP10/CP11 in CPACR) must be on before any compiled code runs,
// since GCC may use FPU registers for anything under the hard-float ABI.
__attribute__((naked)) void Reset_Handler(void) {
    __asm volatile(
        "ldr r0, =0xE000ED88\n"
        "ldr r1, [r0]\n"
        "orr r1, r1, #0xF00000\n"
        "str r1, [r0]\n"
        "dsb\n"
        "isb\n"
        "b slv_board_reset\n"
        ".ltorg\n");
}
