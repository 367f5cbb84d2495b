# ARM MPS3 AN547: Cortex-M55 (Armv8.1-M Mainline) with the double-precision
# FPU and the M-profile Vector Extension (MVE, Helium), running in the Secure
# state it resets in. gcc -O2 may use MVE (its very cheap vectoriser pairs
# some of the generated code's float operations); -DIRKGEN_M55_MVE=OFF builds
# without it (-mcpu=cortex-m55+nomve), for the comparison in docs/TARGETS.md.
if(DEFINED IRKGEN_M55_MVE AND NOT IRKGEN_M55_MVE)
  set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m55+nomve -mthumb -mfloat-abi=hard)
else()
  set(IRKGEN_BOARD_CPU_FLAGS -mcpu=cortex-m55 -mthumb -mfloat-abi=hard)
endif()
set(IRKGEN_BOARD_CORE cortex-m55)
set(IRKGEN_BOARD_FPU double)
set(IRKGEN_BOARD_QEMU_MACHINE mps3-an547)
set(IRKGEN_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/mps3-an547.ld)
