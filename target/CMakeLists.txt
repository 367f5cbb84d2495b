# Cross build: the test firmware for one board (IRKGEN_BOARD), one ELF per
# integrator listed in IRKGEN_FIRMWARE_LIST (written by tests/qemu in the
# native build: name, model, options, and the test vector from the native
# build of the same generated code).
if(NOT IRKGEN_BOARD)
  message(FATAL_ERROR "set IRKGEN_BOARD to a folder of boards/")
endif()
include(${PROJECT_SOURCE_DIR}/boards/${IRKGEN_BOARD}/board.cmake)

set(target_flags ${IRKGEN_BOARD_CPU_FLAGS} -O2 -std=c89 -pedantic -Wall -Wextra -Werror)
# What the runners need to know about the board.
file(WRITE ${CMAKE_BINARY_DIR}/board.txt
     "board ${IRKGEN_BOARD}\nmachine ${IRKGEN_BOARD_QEMU_MACHINE}\ncore ${IRKGEN_BOARD_CORE}\nfpu ${IRKGEN_BOARD_FPU}\n")
add_library(irkgen_target STATIC startup.c semihost.c counter.c)
target_compile_options(irkgen_target PRIVATE ${target_flags})
target_include_directories(irkgen_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

if(IRKGEN_FIRMWARE_LIST)
  include(${IRKGEN_FIRMWARE_LIST})
endif()
foreach(fw ${IRKGEN_FIRMWARE})
  set(args ${IRKGEN_FIRMWARE_${fw}})
  cmake_parse_arguments(F "" "MODEL;VECTORS;PRECISION" "" ${args})
  if(F_PRECISION STREQUAL "double" AND IRKGEN_BOARD_FPU STREQUAL "single")
    continue()  # double on a single-precision FPU is soft float: not a configuration we test
  endif()
  list(FILTER args EXCLUDE REGEX "^VECTORS$")
  list(REMOVE_ITEM args "${F_VECTORS}")
  string(TOUPPER "${fw}_" MACRO)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${fw}_config/firmware_config.h
       "#include \"${fw}_integrator.h\"\n"
       "#define TEST_NAME \"${fw}\"\n#define TEST_MEMORY ${fw}_memory\n#define TEST_REAL ${fw}_real\n"
       "#define TEST_INIT ${fw}_init\n#define TEST_INTEGRATE ${fw}_integrate\n#define TEST_NX ${MACRO}NX\n"
       "#define TEST_NZ ${MACRO}NZ\n"
       "#define TEST_NW ${MACRO}NW\n#define TEST_SENSITIVITIES ${MACRO}SENSITIVITIES\n"
       "#ifdef ${MACRO}ADJOINT\n#define TEST_ADJOINT\n#endif\n"
       "#ifdef ${MACRO}HESSIAN\n#define TEST_HESSIAN\n#define TEST_HESS_SIZE ${MACRO}HESS_SIZE\n#endif\n"
       "#include \"${F_VECTORS}\"\n")
  add_executable(${fw}.elf firmware.c)
  target_compile_options(${fw}.elf PRIVATE ${target_flags})
  target_include_directories(${fw}.elf PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/${fw}_config)
  target_link_libraries(${fw}.elf PRIVATE irkgen_target)
  # The generated integrator, as a firmware project would add it; with the
  # per-function stack (.su) and the call graph with it (.ci) for the worst case.
  irkgen_add_integrator(${fw}.elf ${args} PREFIX ${fw}_ LIBRARY ${fw})
  target_compile_options(${fw} PRIVATE -fstack-usage -fcallgraph-info=su)
  target_link_options(${fw}.elf PRIVATE ${IRKGEN_BOARD_CPU_FLAGS} -T ${IRKGEN_BOARD_LINKER_SCRIPT}
                      -L ${PROJECT_SOURCE_DIR}/boards -Wl,-Map=${fw}.map --specs=nosys.specs)
  target_link_libraries(${fw}.elf PRIVATE m c gcc)
  add_custom_command(TARGET ${fw}.elf POST_BUILD
                     COMMAND arm-none-eabi-objcopy -O binary ${fw}.elf ${fw}.bin
                     COMMAND arm-none-eabi-size ${fw}.elf $<TARGET_FILE:${fw}> > ${fw}.size
                     VERBATIM)
endforeach()

# The status matrix (tests/contract/flag_matrix.py): target/status_matrix.c
# and its integrators, in the board's FPU precision, once per flag set of
# tests/contract/status_matrix.cmake: status_<tag>.elf.
if(IRKGEN_STATUS_MATRIX)
  include(${PROJECT_SOURCE_DIR}/tests/contract/status_matrix.cmake)
  irkgen_status_precision(${IRKGEN_BOARD_FPU} precision)
  irkgen_status_sources(${precision} status status_sources)
  set(status_dirs "")
  foreach(source ${status_sources})
    get_filename_component(dir ${source} DIRECTORY)
    list(APPEND status_dirs ${dir})
  endforeach()
  foreach(spec ${IRKGEN_FLAG_SETS})
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 tag)
    list(GET parts 1 flags)
    string(REPLACE "," ";" flags "${flags}")
    add_executable(status_${tag}.elf status_matrix.c ${status_sources})
    target_compile_options(status_${tag}.elf PRIVATE ${IRKGEN_BOARD_CPU_FLAGS} ${flags} -std=c89)
    if(precision STREQUAL "single")
      target_compile_definitions(status_${tag}.elf PRIVATE STATUS_MATRIX_SINGLE)
    endif()
    target_include_directories(status_${tag}.elf PRIVATE ${status_dirs})
    target_link_libraries(status_${tag}.elf PRIVATE irkgen_target m c gcc)
    target_link_options(status_${tag}.elf PRIVATE ${IRKGEN_BOARD_CPU_FLAGS} -T ${IRKGEN_BOARD_LINKER_SCRIPT}
                        -L ${PROJECT_SOURCE_DIR}/boards --specs=nosys.specs)
  endforeach()
endif()
