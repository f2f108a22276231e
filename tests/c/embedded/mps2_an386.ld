/* Linker script for QEMU's mps2-an386 (Cortex-M4F): ZBT SSRAM1 at 0x00000000 stands in for
   flash (vector table, code, read-only data, .data's initial image); SSRAM2&3 at 0x20000000
   hold .data, .bss, the newlib heap and the stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = 16K;
ENTRY(Reset_Handler)

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .data : ALIGN(8)
  {
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* newlib's _sbrk grows the heap from `end` towards the stack. */
  . = ALIGN(8);
  end = .;
  __end__ = .;

  __stack_top__ = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit__ = __stack_top__ - STACK_SIZE;
  ASSERT(__end__ <= __stack_limit__, "RAM overflow: data + bss run into the stack")
}
