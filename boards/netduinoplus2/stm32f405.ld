/* Linker script for the STM32F405RG of the Netduino Plus 2: 1 MiB flash at
   0x08000000 (aliased at 0 at boot), 128 KiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
STACK_SIZE = 16K;
INCLUDE cortex-m-sections.ld
