/* Memory map of QEMU's mps2-an386 (Cortex-M4F): code in ZBT SSRAM1 at 0x0 (4 MiB),
   data and stack in ZBT SSRAM2 at 0x20000000 (4 MiB). QEMU loads the ELF's load
   addresses, so .data's initial values sit in the code region and startup.c copies them. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(reset_handler)
_stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(8);
  } > CODE

  /* Unwind tables of libgcc's soft-float routines (never used: nothing throws). */
  .ARM.exidx : { *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*) } > CODE

  .data :
  {
    . = ALIGN(8);
    _data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    _data_end = .;
  } > RAM AT > CODE
  _data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    _bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    _bss_end = .;
  } > RAM
}
