# Real-time iteration NMPC of the overhead crane (thesis section 6.8) with an
# irkgen integrator, built out of tree against the installed package:
#   natively (the closed loop with wall-clock timing, and the QP solver's tests)
#     cmake -S examples/nmpc_crane -B build-nmpc -DCMAKE_PREFIX_PATH=<prefix>
#   or as firmware for a board of boards/ (run under qemu-system-arm)
#     cmake -S examples/nmpc_crane -B build-nmpc-m4 -DNMPC_BOARD=mps2-an386 -DNMPC_PRECISION=single \
#       -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/irkgen/toolchains/arm-none-eabi.cmake -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.20)
project(nmpc_crane C)
find_package(irkgen REQUIRED)

set(NMPC_METHOD gl4 CACHE STRING "the controller's integration method")
set(NMPC_STEPS 2 CACHE STRING "the controller's integrator steps per 0.1 s sample (gl4: 1e-3 accurate over the horizon with two, docs/NMPC.md)")
set(NMPC_PRECISION double CACHE STRING "single or double, controller and plant")
set(NMPC_BOARD "" CACHE STRING "a board of the irkgen package for a firmware build; empty: native")
set(NMPC_OPTIMIZE -O2 CACHE STRING "optimisation flag of the controller and the QP solver")
set(NMPC_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/../../models/crane.irk CACHE FILEPATH "the crane model")

# An executable of the example's C89 sources, in the controller's precision.
function(nmpc_executable name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${NMPC_OPTIMIZE} -std=c89 -pedantic -Wall -Wextra -Werror)
  if(NMPC_PRECISION STREQUAL "single")
    target_compile_definitions(${name} PRIVATE NMPC_SINGLE)
  endif()
endfunction()

nmpc_executable(closed_loop closed_loop.c nmpc.c qp.c reference.c)
if(NMPC_BOARD)
  target_sources(closed_loop PRIVATE timing_target.c)
  irkgen_add_board_support(closed_loop BOARD ${NMPC_BOARD})
  set_target_properties(closed_loop PROPERTIES SUFFIX .elf)
else()
  target_sources(closed_loop PRIVATE timing_native.c ${IRKGEN_SHARE_DIR}/target/semihost.c)
  target_include_directories(closed_loop PRIVATE ${IRKGEN_SHARE_DIR}/target)
  target_compile_definitions(closed_loop PRIVATE IRKGEN_HOSTED TIMING_REPEATS=5)
  target_link_libraries(closed_loop PRIVATE m)
endif()
# The controller's integrator: one sample per call, with sensitivities. Every
# step takes one Newton iteration (NEWTON 1), which has no convergence test
# and hence no recovery: the integration takes the same time at every
# sample. A call's first step starts from K = 0 without the default's extra
# iteration (NEWTON_INIT 0), its second from the first step's stages (INIT
# warm): after one iteration the collocation polynomial extrapolates worse
# than it is, and warm stages keep the horizon within 1e-3 with two steps
# (2.6e-3 extrapolated, docs/NMPC.md).
irkgen_add_integrator(closed_loop MODEL ${NMPC_MODEL} METHOD ${NMPC_METHOD} STEPS ${NMPC_STEPS} HORIZON 0.1
                      NEWTON 1 NEWTON_INIT 0 INIT warm PRECISION ${NMPC_PRECISION} PREFIX crane_)
# The plant: Radau IIA order 5, 100 steps per sample in ten calls, no sensitivities.
irkgen_add_integrator(closed_loop MODEL ${NMPC_MODEL} METHOD radau5 STEPS 10 HORIZON 0.01 SENS none
                      PRECISION ${NMPC_PRECISION} PREFIX plant_)

if(NOT NMPC_BOARD)
  # The QP solver's tests, at the example's sizes and precision (the
  # integrator's header gives the sizes).
  nmpc_executable(test_qp test_qp.c qp.c)
  target_link_libraries(test_qp PRIVATE crane_integrator m)
  # QP_STATUS_MAX_ITERATIONS, with the limit lowered to 2.
  nmpc_executable(test_qp_limit test_qp_limit.c qp.c)
  target_compile_definitions(test_qp_limit PRIVATE QP_MAX_ITERATIONS=2)
  target_link_libraries(test_qp_limit PRIVATE crane_integrator m)
  # The real-time iteration's failure paths and its condensed QP. Checking
  # the condensing against differences of the simulated trajectory needs
  # sensitivities that are the derivative of the integrator's map: the
  # test's integrator iterates Newton to convergence (the controller's one
  # iteration per step leaves a difference of about 2e-5 of the Hessian).
  nmpc_executable(test_nmpc test_nmpc.c nmpc.c qp.c)
  irkgen_add_integrator(test_nmpc MODEL ${NMPC_MODEL} METHOD ${NMPC_METHOD} STEPS ${NMPC_STEPS} HORIZON 0.1
                        NEWTON 3 PRECISION ${NMPC_PRECISION} PREFIX crane_ LIBRARY crane_converged_integrator)
  target_link_libraries(test_nmpc PRIVATE m)
endif()
