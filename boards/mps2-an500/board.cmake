# ARM MPS2 AN500: Cortex-M7 with the double-precision FPU.
set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
set(IRKGEN_BOARD_CORE cortex-m7)
set(IRKGEN_BOARD_FPU double)
set(IRKGEN_BOARD_QEMU_MACHINE mps2-an500)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/../mps2.ld)
