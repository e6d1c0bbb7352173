/* Firmware-image flavour: its own stack in on-chip RAM (counted in the static RAM budget), no
   heap at all (no `end` symbol: anything pulling in _sbrk fails to link), frame buffers in
   external RAM (NOLOAD: the camera DMA fills them, nothing is loaded or zeroed). */
INCLUDE memory.ld
INCLUDE sections.ld

__stack_size = DEFINED(__stack_size) ? __stack_size : 0x8000;

SECTIONS
{
  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM AT > RAM :ram

  .ext_ram (NOLOAD) : ALIGN(32) { *(.ext_ram .ext_ram.*) } > PSRAM AT > PSRAM :ext
}
