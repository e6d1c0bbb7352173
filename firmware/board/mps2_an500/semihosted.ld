/* Semihosted flavour (on-target tests, benchmarks): newlib's rdimon C runtime.
   Its crt0 asks the host for the memory layout (SYS_HEAPINFO) and sets the stack pointer and
   __heap_limit from the answer; QEMU 7.2 answers for mps2-an500 with the whole PSRAM:
   heap 0x60000000..0x61000000, stack base 0x61000000 (stack limit 0x60000000).
   rdimon's _sbrk starts the heap at `end` and refuses to pass the stack pointer, so `end` goes
   to the PSRAM base: heap grows up from there, the stack down from its top. Nothing else may be
   placed in PSRAM in this flavour. */
INCLUDE memory.ld
INCLUDE sections.ld

end = ORIGIN(PSRAM);
__end__ = end;
__stack_top = ORIGIN(RAM) + LENGTH(RAM);   /* vector table's SP, used until crt0 moves it */
__stack = ORIGIN(PSRAM) + LENGTH(PSRAM);   /* crt0's SP if the host answers no stack base */
