# ARM MPS2 AN505: Cortex-M33 (Armv8-M Mainline, TrustZone, DSP) with the
# single-precision FPU (FPv5-SP), running in the Secure state it resets in.
set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m33 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard)
set(IRKGEN_BOARD_CORE cortex-m33)
set(IRKGEN_BOARD_FPU single)
set(IRKGEN_BOARD_QEMU_MACHINE mps2-an505)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/mps2-an505.ld)
