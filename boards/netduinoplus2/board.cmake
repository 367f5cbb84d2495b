# Netduino Plus 2: STM32F405RG, Cortex-M4F, 1 MiB flash at 0x08000000, 128 KiB
# SRAM at 0x20000000 (the 64 KiB CCM is not used). The part a user flashes.
set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
set(IRKGEN_BOARD_CORE cortex-m4)
set(IRKGEN_BOARD_FPU single)
set(IRKGEN_BOARD_QEMU_MACHINE netduinoplus2)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/stm32f405.ld)
