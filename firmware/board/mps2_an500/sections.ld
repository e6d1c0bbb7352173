/* Output sections common to both link flavours: code and constants in FLASH, .data copied to
   RAM by reset.c, .bss zeroed by the C runtime's _start. */
ENTRY(Reset_Handler)

/* Program headers by hand: left to itself the linker puts .bss in .data's segment, whose physical
   address is .data's load address in FLASH, and a loader that zero-fills a segment at its physical
   address (QEMU's) then clears FLASH and beyond (the code region is 4 MB) instead of RAM. */
PHDRS
{
  flash PT_LOAD;  /* code, constants, .data's load image */
  data PT_LOAD;   /* .data at its RAM address, loaded from FLASH */
  ram PT_LOAD;    /* NOLOAD sections in on-chip RAM, at their RAM address (AT > RAM) */
  ext PT_LOAD;    /* NOLOAD sections in external RAM (the image's frame buffers) */
}

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH :flash

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    *(.eh_frame*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables for C++ exceptions (semihosted tests only; the image has none). */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .data : ALIGN(8)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    *(.tm_clone_table)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH :data
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM AT > RAM :ram
}
