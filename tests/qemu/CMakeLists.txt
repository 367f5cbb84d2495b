# Firmware tests under qemu-system-arm (ctest label `qemu`): every board x
# precision x integrator, built by a cross build of this same tree per board
# (ExternalProject), checked against the native build of the same generated
# code, with instruction counts from the project's own TCG plugin.
find_program(IRKGEN_ARM_GCC arm-none-eabi-gcc)
find_program(IRKGEN_QEMU qemu-system-arm)
find_package(Python3 COMPONENTS Interpreter)
if(NOT IRKGEN_ARM_GCC OR NOT IRKGEN_QEMU OR NOT Python3_FOUND)
  message(WARNING "qemu tests disabled: need arm-none-eabi-gcc, qemu-system-arm and python3")
  return()
endif()
include(ExternalProject)

set(IRKGEN_BOARDS mps2-an386 mps2-an500 mps2-an385 netduinoplus2 mps2-an505 mps3-an547)
# The status matrix under every flag set (tests/contract/flag_matrix.py) on
# the cores with an FPU, each in its precision: Cortex-M4F and M33 single,
# Cortex-M7 and M55 double.
set(IRKGEN_STATUS_BOARDS mps2-an386 mps2-an500 mps2-an505 mps3-an547)
# name | model | options | inputs t0 x0 u p
set(crane_inputs 0 0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3 0.1 -0.2)
set(vanderpol_inputs 0 2 0)
set(pendulum_inputs 0 1 -5 1 0.1 -0.5 0.1 -1.5 -0.3 -0.3 -3 19 0)  # t0 x0 z0 u
set(chain_inputs 0 0.3333333333333333 0.6666666666666666 0 0 0 0 0 0 0 0 0 0 1 0 0 0.1 -0.1 0.2)  # N = 4
set(kite_dae_inputs 0 43.30127018922193 0 25 0 10 0 50 0 0 0.8 0 0.4 0 0 0.8)  # t0 x0 z0 u
set(quadrotor_inputs 0 0 0 1 0 0 0 1 0 0 0 0.1 -0.05 0.02 1.3 1.2 1.25 1.22)
set(firmware_specs
    "crane_gl4_n4_single|crane|METHOD,gl4,STEPS,4,PRECISION,single"
    "crane_gl4_n4_double|crane|METHOD,gl4,STEPS,4,PRECISION,double"
    "vanderpol_gl2_n4_single|vanderpol|METHOD,gl2,STEPS,4,PRECISION,single"
    "vanderpol_gl2_n4_double|vanderpol|METHOD,gl2,STEPS,4,PRECISION,double"
    # The Richardson error estimate's companion integration on the boards (status 0: below 1).
    "crane_gl4_n16_estimate_single|crane|METHOD,gl4,STEPS,16,HORIZON,1,PRECISION,single,ERROR_ESTIMATE"
    "crane_gl4_n16_estimate_double|crane|METHOD,gl4,STEPS,16,HORIZON,1,PRECISION,double,ERROR_ESTIMATE"
    # --sens adjoint: the gradient of a seed by the backward sweep (single: every board).
    "crane_gl4_n4_adjoint_single|crane|METHOD,gl4,STEPS,4,PRECISION,single,SENS,adjoint"
    # --hessian: forward IFT-R, the sweep and its second-order terms (single: every board).
    "crane_gl4_n4_hessian_single|crane|METHOD,gl4,STEPS,4,PRECISION,single,SENS,adjoint,HESSIAN"
    "crane_main_single|crane|PRECISION,single"    # the main job: defaults, single precision,
    "crane_main_double|crane|PRECISION,double")   # and its double-precision twin
# The worst case of a call (docs/TARGETS.md): each configuration with
# --worst-path, whose estimated cycles the header's bound must cover, and as
# generated ("nominal"; crane gl4 and Van der Pol gl2 have theirs above). The
# bound's costs were fitted to the first five (bench/worst_case.py); the kite
# DAE and the quadrotor check it on models it was not fitted to.
foreach(spec "crane_gl4_n4|crane|METHOD,gl4,STEPS,4|worst" "crane_radau5_n4|crane|METHOD,radau5,STEPS,4|nominal"
             "pendulum_radau5_n4|pendulum|METHOD,radau5,STEPS,4|nominal"
             "chain4_gl4_n4|chain|METHOD,gl4,STEPS,4,CONST,N=4|nominal" "vanderpol_gl2_n4|vanderpol|METHOD,gl2,STEPS,4|worst"
             "kite_dae_gl4_n4|kite_dae|METHOD,gl4,STEPS,4|worst" "quadrotor_gl4_n4|quadrotor|METHOD,gl4,STEPS,4|worst"
             "crane_esdirk4_n4|crane|METHOD,esdirk4,STEPS,4|nominal")
  string(REPLACE "|" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 model)
  list(GET parts 2 options)
  list(GET parts 3 firmware)
  foreach(precision single double)
    if(firmware STREQUAL "nominal")
      list(APPEND firmware_specs "${name}_${precision}|${model}|${options},PRECISION,${precision}")
    endif()
    list(APPEND firmware_specs "${name}_worst_${precision}|${model}|${options},PRECISION,${precision},WORST_PATH")
  endforeach()
endforeach()

# The single-versus-double study (scripts/study.sh): more models, methods and
# step counts, in both precisions, not part of the test suite.
option(IRKGEN_STUDY "Build the firmware of the single-versus-double study (scripts/study.sh)" OFF)
if(IRKGEN_STUDY)
  foreach(study crane:gl2:4:16:64 crane:gl4:2:8:32 crane:gl6:2:4:8
                vanderpol:gl2:4:16:64 vanderpol:gl4:4:8:16 vanderpol:radau3:4:8:16)
    string(REPLACE ":" ";" study "${study}")
    list(GET study 0 model)
    list(GET study 1 method)
    list(SUBLIST study 2 -1 counts)
    foreach(n ${counts})
      foreach(precision single double)
        list(APPEND firmware_specs "study_${model}_${method}_n${n}_${precision}|${model}|METHOD,${method},STEPS,${n},PRECISION,${precision}")
      endforeach()
    endforeach()
  endforeach()
endif()

set(list_file ${CMAKE_CURRENT_BINARY_DIR}/firmware_list.cmake)
set(list_text "")
set(vector_files "")
foreach(spec ${firmware_specs})
  string(REPLACE "|" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 model)
  list(GET parts 2 options)
  string(REPLACE "," ";" options "${options}")
  list(JOIN options " " options_text)
  # The native build of the same generated code, and its test vector.
  irkgen_generate(native_${name} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk ${options} PREFIX native_${name}_)
  set(PREFIX native_${name}_)
  string(TOUPPER "${PREFIX}" MACRO)
  set(NAME ${name})
  configure_file(make_vectors.c.in ${CMAKE_CURRENT_BINARY_DIR}/make_vectors_${name}.c @ONLY)
  add_executable(make_vectors_${name} ${CMAKE_CURRENT_BINARY_DIR}/make_vectors_${name}.c)
  target_link_libraries(make_vectors_${name} PRIVATE native_${name})
  set(vectors ${CMAKE_CURRENT_BINARY_DIR}/vectors/${name}_vectors.h)
  add_custom_command(OUTPUT ${vectors}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/vectors
                     COMMAND make_vectors_${name} ${vectors} ${${model}_inputs}
                     DEPENDS make_vectors_${name} VERBATIM)
  list(APPEND vector_files ${vectors})
  string(APPEND list_text "list(APPEND IRKGEN_FIRMWARE ${name})\n"
         "set(IRKGEN_FIRMWARE_${name} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk ${options_text} VECTORS ${vectors})\n")
endforeach()
file(CONFIGURE OUTPUT ${list_file} CONTENT "${list_text}")
add_custom_target(firmware_vectors DEPENDS ${vector_files})

# The instruction-count plugin, a host shared library.
add_library(insn_count MODULE ${PROJECT_SOURCE_DIR}/qemu/plugin/insn_count.c)
set_target_properties(insn_count PROPERTIES PREFIX "" C_STANDARD 99)
target_compile_options(insn_count PRIVATE -Wall -Wextra)

set(runner ${PROJECT_SOURCE_DIR}/qemu/run.py)
set(baseline ${CMAKE_CURRENT_SOURCE_DIR}/baseline.txt)
foreach(board ${IRKGEN_BOARDS})
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${board})
  set(status_matrix OFF)
  if(board IN_LIST IRKGEN_STATUS_BOARDS)
    set(status_matrix ON)
  endif()
  ExternalProject_Add(firmware_${board}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${dir}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi.cmake
               -DCMAKE_BUILD_TYPE=Release -DIRKGEN_BOARD=${board}
               -DIRKGEN_EXECUTABLE=$<TARGET_FILE:irkgen> -DIRKGEN_FIRMWARE_LIST=${list_file}
               -DIRKGEN_STATUS_MATRIX=${status_matrix}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    DEPENDS irkgen firmware_vectors)
  include(${PROJECT_SOURCE_DIR}/boards/${board}/board.cmake)
  foreach(spec ${firmware_specs})
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 name)
    if(name MATCHES "_double$" AND IRKGEN_BOARD_FPU STREQUAL "single")
      continue()
    endif()
    if(name MATCHES "_main_|^study_")
      continue()  # run by scripts/main.sh (qemu/main_job.py) and scripts/study.sh (qemu/study.py)
    endif()
    set(elf ${dir}/target/${name}.elf)
    set(common --board ${board} --machine ${IRKGEN_BOARD_QEMU_MACHINE} --core ${IRKGEN_BOARD_CORE}
               --elf ${elf} --plugin $<TARGET_FILE:insn_count>)
    add_test(NAME qemu.${board}.${name} COMMAND ${Python3_EXECUTABLE} ${runner} ${common} --baseline ${baseline})
    add_test(NAME qemu.${board}.${name}.deterministic COMMAND ${Python3_EXECUTABLE} ${runner} ${common} --repeat 2)
    add_test(NAME qemu.${board}.${name}.symbols COMMAND ${Python3_EXECUTABLE} ${runner} ${common} --symbols-only
             --fpu ${IRKGEN_BOARD_FPU})
    set_tests_properties(qemu.${board}.${name} qemu.${board}.${name}.deterministic qemu.${board}.${name}.symbols
                         PROPERTIES LABELS qemu TIMEOUT 120)
    if(name MATCHES "_worst_")
      add_test(NAME qemu.${board}.${name}.bound COMMAND ${Python3_EXECUTABLE} ${runner} ${common} --worst-bound)
      set_tests_properties(qemu.${board}.${name}.bound PROPERTIES LABELS qemu TIMEOUT 120)
    endif()
  endforeach()
  if(status_matrix)
    include(${PROJECT_SOURCE_DIR}/tests/contract/status_matrix.cmake)
    irkgen_status_precision(${IRKGEN_BOARD_FPU} precision)
    add_test(NAME qemu.${board}.status_matrix
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/contract/flag_matrix.py qemu
                     --precision ${precision} --machine ${IRKGEN_BOARD_QEMU_MACHINE}
                     --plugin $<TARGET_FILE:insn_count> --elf-dir ${dir}/target ${IRKGEN_FLAG_SET_ARGS})
    set_tests_properties(qemu.${board}.status_matrix PROPERTIES LABELS qemu TIMEOUT 300)
  endif()
endforeach()

# The out-of-tree example against the installed package (cmake --install).
add_test(NAME qemu.netduinoplus2.example
         COMMAND bash ${PROJECT_SOURCE_DIR}/examples/netduinoplus2/test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/example)
set_tests_properties(qemu.netduinoplus2.example PROPERTIES LABELS qemu TIMEOUT 300)
# The crane NMPC's closed loop as firmware, against the native double loop;
# on the Cortex-M4F every sample within 1 ms at 168 MHz (issue 36's deadline,
# estimated cycles of deterministic instruction counts, docs/NMPC.md).
foreach(run mps2-an386:single:168000 mps2-an500:double mps2-an505:single mps3-an547:double)
  string(REPLACE ":" ";" run "${run}")
  list(GET run 0 board)
  list(GET run 1 precision)
  set(deadline "")
  list(LENGTH run fields)
  if(fields GREATER 2)
    list(GET run 2 deadline)
  endif()
  add_test(NAME qemu.${board}.nmpc_crane
           COMMAND bash ${PROJECT_SOURCE_DIR}/examples/nmpc_crane/test.sh ${board} ${precision} ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/nmpc_crane_${board} ${PROJECT_BINARY_DIR}/tests/nmpc_crane/native.json
                   ${deadline})
  set_tests_properties(qemu.${board}.nmpc_crane PROPERTIES LABELS qemu TIMEOUT 300 FIXTURES_REQUIRED nmpc_crane_native)
endforeach()
# The crane MHE's continuous-output estimator and its closed loop with the
# NMPC as firmware, against the native double run.
foreach(run mps2-an386:single mps2-an500:double)
  string(REPLACE ":" ";" run "${run}")
  list(GET run 0 board)
  list(GET run 1 precision)
  add_test(NAME qemu.${board}.mhe_crane
           COMMAND bash ${PROJECT_SOURCE_DIR}/examples/mhe_crane/test.sh ${board} ${precision} ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/mhe_crane_${board} ${PROJECT_BINARY_DIR}/tests/mhe_crane/double)
  set_tests_properties(qemu.${board}.mhe_crane PROPERTIES LABELS qemu TIMEOUT 300 FIXTURES_REQUIRED mhe_crane_native)
endforeach()
