/* Linker script for the MPS2 FPGA images AN385, AN386 and AN500 as QEMU
   models them: 4 MiB ZBT SSRAM1 at 0x00000000 holds the code (the "flash"),
   4 MiB SSRAM2/3 at 0x20000000 the data and the stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
STACK_SIZE = 64K;
INCLUDE cortex-m-sections.ld
