// C runtime start of the firmware image (linked with -nostartfiles instead of newlib's crt0):
// zero .bss, run static constructors, call main. No heap, no atexit, no argv. On the board main
// never returns; under QEMU its return value becomes the exit status (semihosting).
#include <stdint.h>
#include <string.h>

#include "board.h"

extern uint32_t __bss_start__, __bss_end__;
typedef void (*InitFunction)(void);
extern const InitFunction __preinit_array_start[], __preinit_array_end[];
extern const InitFunction __init_array_start[], __init_array_end[];

int main(void);

__attribute__((noreturn)) void _start(void) {
    memset(&__bss_start__, 0, (size_t)((char*)&__bss_end__ - (char*)&__bss_start__));
    for (const InitFunction* f = __preinit_array_start; f != __preinit_array_end; ++f) (*f)();
    for (const InitFunction* f = __init_array_start; f != __init_array_end; ++f) (*f)();
    slv_board_exit(main());
}

// Static C++ objects register their destructors here. The firmware never exits, so nothing is
// recorded, and newlib's atexit (which may allocate) stays out of the image.
int __aeabi_atexit(void* object, void (*destructor)(void*), void* dso_handle) {
    (void)object;
    (void)destructor;
    (void)dso_handle;
    return 0;
}
void* __dso_handle = &__dso_handle;
