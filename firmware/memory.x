/* QEMU mps2-an386 (AN386 FPGA image, Cortex-M4): QEMU maps ZBT SSRAM1 (4 MiB) at 0x00000000,
   where the vector table and code go (it stands in for flash), and ZBT SSRAM2&3 (4 MiB) at
   0x20000000 for data, bss and the stack (hw/arm/mps2.c, the AN385/AN386/AN500 map). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
