/* Linker script for the MPS3 FPGA image AN547 (Cortex-M55) as QEMU models it,
   through the Secure aliases: the 512 KiB ITCM at 0x10000000 holds the code
   (the "flash"), the 512 KiB DTCM at 0x30000000 the data and the stack. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x30000000, LENGTH = 512K
}
STACK_SIZE = 64K;
INCLUDE cortex-m-sections.ld
