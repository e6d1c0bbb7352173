// The semihosting calls the board code needs by itself (no C library): exit and write, and the
// raw call for the host-file devices of the firmware image (host_files.cpp).
// QEMU implements them with -semihosting-config enable=on; a debugger implements them on a board.
#include <stdint.h>

#include "board.h"

enum {
    kSysWrite0 = 0x04,
    kSysExit = 0x18,
    kSysExitExtended = 0x20,
    kAdpStoppedApplicationExit = 0x20026,
    kAdpStoppedRunTimeErrorUnknown = 0x20023,
};

uintptr_t slv_board_semihost(uintptr_t op, uintptr_t arg) {
    register uintptr_t r0 __asm("r0") = op;
    register uintptr_t r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void slv_board_puts(const char* text) { slv_board_semihost(kSysWrite0, (uintptr_t)text); }

void slv_board_exit(int status) {
    // SYS_EXIT_EXTENDED carries the status itself; plain SYS_EXIT on A32/T32 only tells
    // success (0) from failure (1), used if the host lacks the extension.
    const uint32_t block[2] = {kAdpStoppedApplicationExit, (uint32_t)status};
    slv_board_semihost(kSysExitExtended, (uintptr_t)block);
    slv_board_semihost(kSysExit, status == 0 ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown);
    for (;;) {
    }
}
