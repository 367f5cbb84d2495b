# ARM MPS2 AN386: Cortex-M4F, single-precision FPU. The default board.
set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
set(IRKGEN_BOARD_CORE cortex-m4)      # instruction timings for the cycle estimate
set(IRKGEN_BOARD_FPU single)          # single, double or none
set(IRKGEN_BOARD_QEMU_MACHINE mps2-an386)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/../mps2.ld)
