# irkgen_add_board_support(<target> BOARD <name> [BOARDS_DIR dir] [TARGET_DIR dir])
#
# Makes <target> (an executable) a firmware for a board of boards/: its CPU and
# FPU flags, its linker script, and the startup, semihosting and counter code
# of target/ (vector table, FPU enable, fault handler).
function(irkgen_add_board_support target)
  cmake_parse_arguments(B "" "BOARD;BOARDS_DIR;TARGET_DIR" "" ${ARGN})
  if(NOT B_BOARDS_DIR)
    set(B_BOARDS_DIR ${IRKGEN_SHARE_DIR}/boards)
  endif()
  if(NOT B_TARGET_DIR)
    set(B_TARGET_DIR ${IRKGEN_SHARE_DIR}/target)
  endif()
  include(${B_BOARDS_DIR}/${B_BOARD}/board.cmake)
  target_sources(${target} PRIVATE ${B_TARGET_DIR}/startup.c ${B_TARGET_DIR}/semihost.c ${B_TARGET_DIR}/counter.c)
  target_include_directories(${target} PRIVATE ${B_TARGET_DIR})
  target_compile_options(${target} PRIVATE ${IRKGEN_BOARD_CPU_FLAGS})
  target_link_options(${target} PRIVATE ${IRKGEN_BOARD_CPU_FLAGS} -T ${IRKGEN_BOARD_LINKER_SCRIPT} -L ${B_BOARDS_DIR}
                      --specs=nosys.specs)
  target_link_libraries(${target} PRIVATE m c gcc)
  add_custom_command(TARGET ${target} POST_BUILD
                     COMMAND arm-none-eabi-objcopy -O binary $<TARGET_FILE:${target}> $<TARGET_FILE:${target}>.bin
                     COMMAND arm-none-eabi-size $<TARGET_FILE:${target}>
                     VERBATIM)
endfunction()
