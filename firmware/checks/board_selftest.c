// Self-test of the board support on QEMU (semihosted flavour), one case per argument:
//   usage | bus | hard | divzero   trigger that fault; the handler must exit 128 + exception no.
//   nmi | irq                      raise an NMI / an external interrupt nobody handles (same).
//   exit <n>                       return n from main; QEMU's exit status must be n.
//   hang                           spin forever; run-m7.sh's timeout must end it (status 124).
//   memory                         check the heap/stack layout against SYS_HEAPINFO and that a
//                                  test can allocate several 1280x1024 frames.
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCB_SHCSR (*(volatile uint32_t*)0xE000ED24u)
#define SCB_ICSR (*(volatile uint32_t*)0xE000ED04u)
#define NVIC_ISER0 (*(volatile uint32_t*)0xE000E100u)
#define NVIC_ISPR0 (*(volatile uint32_t*)0xE000E200u)

extern char end;  // semihosted.ld: heap start

static int check(int ok, const char* what) {
    printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    return ok ? 0 : 1;
}

static int memory_layout(void) {
    // SYS_HEAPINFO (0x16): r1 points to a pointer to {heap base, heap limit, stack base, stack limit}.
    static uint32_t info[4];
    static uint32_t* info_ptr = info;
    register uintptr_t r0 __asm("r0") = 0x16;
    register uintptr_t r1 __asm("r1") = (uintptr_t)&info_ptr;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    uintptr_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    printf("SYS_HEAPINFO: heap 0x%08lx..0x%08lx, stack base 0x%08lx limit 0x%08lx; sp 0x%08lx, end %p\n",
           (unsigned long)info[0], (unsigned long)info[1], (unsigned long)info[2], (unsigned long)info[3],
           (unsigned long)sp, (void*)&end);

    int failures = 0;
    failures += check((uintptr_t)&end == info[0], "the linker script's heap start (end) is the host's heap base");
    failures += check(sp <= info[2] && sp > info[2] - 0x10000u, "the stack runs from the host's stack base");

    enum { kFrame = 1280 * 1024, kFrames = 4 };
    uint8_t* frames[kFrames];
    for (int i = 0; i < kFrames; ++i) {
        frames[i] = malloc(kFrame);
        if (frames[i] == NULL) return check(0, "allocating four 1280x1024 frames");
        memset(frames[i], i + 1, kFrame);
    }
    int intact = 1;
    for (int i = 0; i < kFrames; ++i) intact &= frames[i][0] == i + 1 && frames[i][kFrame - 1] == i + 1;
    failures += check(intact, "four 1280x1024 frames allocated and written (5.2 MB of heap)");
    failures += check((uintptr_t)frames[0] >= info[0] && (uintptr_t)frames[kFrames - 1] + kFrame <= info[1],
                      "the frames lie inside the host's heap range");
    for (int i = 0; i < kFrames; ++i) free(frames[i]);

    void* too_big = malloc(32u << 20);
    failures += check(too_big == NULL, "malloc of 32 MiB fails cleanly (heap stops below the stack)");
    free(too_big);
    return failures == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
    const char* mode = argc > 1 ? argv[1] : "";
    volatile int zero = 0, seven = 7;  // volatile: a real SDIV (GCC turns 1 / x into compares)
    if (strcmp(mode, "usage") == 0) {
        __builtin_trap();  // UDF: undefined instruction
    } else if (strcmp(mode, "bus") == 0) {
        printf("%lu\n", (unsigned long)*(volatile uint32_t*)0xF0000000u);  // nothing is mapped there
    } else if (strcmp(mode, "hard") == 0) {
        SCB_SHCSR &= ~(1u << 18);  // UsageFault disabled: escalates to HardFault
        __builtin_trap();
    } else if (strcmp(mode, "divzero") == 0) {
        printf("%d\n", seven / zero);  // traps: reset.c sets CCR.DIV_0_TRP
    } else if (strcmp(mode, "nmi") == 0) {
        SCB_ICSR = 1u << 31;  // NMIPENDSET
        __asm volatile("dsb\n isb");
    } else if (strcmp(mode, "irq") == 0) {
        NVIC_ISER0 = 1u;  // enable external interrupt 0 (exception 16) and make it pending
        NVIC_ISPR0 = 1u;
        __asm volatile("dsb\n isb");
    } else if (strcmp(mode, "exit") == 0 && argc > 2) {
        printf("exit %s\n", argv[2]);
        return atoi(argv[2]);
    } else if (strcmp(mode, "hang") == 0) {
        for (;;) __asm volatile("");
    } else if (strcmp(mode, "memory") == 0) {
        return memory_layout();
    }
    printf("no fault happened for mode '%s'\n", mode);
    return 1;
}
