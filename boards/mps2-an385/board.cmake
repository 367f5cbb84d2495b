# ARM MPS2 AN385: Cortex-M3, no FPU (soft float).
set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m3 -mthumb -mfloat-abi=soft)
set(IRKGEN_BOARD_CORE cortex-m3)
set(IRKGEN_BOARD_FPU none)
set(IRKGEN_BOARD_QEMU_MACHINE mps2-an385)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/../mps2.ld)
