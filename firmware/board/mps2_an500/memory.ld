/* QEMU mps2-an500 memory map (Cortex-M7). The code region is RAM in QEMU, loaded from the ELF. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M   /* code, vector table at 0 */
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M   /* on-chip data RAM: .data, .bss, stack */
  PSRAM (rw)  : ORIGIN = 0x60000000, LENGTH = 16M  /* external RAM: frame buffers, semihosting heap */
}
