/* Linker script for the MPS2 FPGA image AN505 (Cortex-M33) as QEMU models it,
   through the Secure aliases the core resets in (the Secure vector table is
   at 0x10000000): 4 MiB ZBT SSRAM1 at 0x10000000 holds the code (the
   "flash"), 4 MiB SSRAM2/3 at 0x38000000 the data and the stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x38000000, LENGTH = 4M
}
STACK_SIZE = 64K;
INCLUDE cortex-m-sections.ld
