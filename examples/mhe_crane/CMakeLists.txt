# Moving horizon estimation of the overhead crane with multi-rate measurements
# (thesis chapters 1 and 5), built out of tree against the installed package
# like examples/nmpc_crane:
#   natively:  cmake -S examples/mhe_crane -B build-mhe -DCMAKE_PREFIX_PATH=<prefix>
#   firmware:  ... -DMHE_BOARD=mps2-an386 -DMHE_PRECISION=single
#              -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/irkgen/toolchains/arm-none-eabi.cmake
# Three estimators on the same simulated data (mhe_config.h): continuous
# output at every high-rate instant, the interval's samples averaged, one step
# per sample; and the crane NMPC fed by the first.
cmake_minimum_required(VERSION 3.20)
project(mhe_crane C)
find_package(irkgen REQUIRED)

set(MHE_PRECISION double CACHE STRING "single or double, estimator, controller and plant")
set(MHE_BOARD "" CACHE STRING "a board of the irkgen package for a firmware build; empty: native")
set(MHE_OPTIMIZE -O2 CACHE STRING "optimisation flag of the example's code")
set(MHE_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/../../models/crane_mhe.irk CACHE FILEPATH "the estimation model")
set(NMPC_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../nmpc_crane)

function(mhe_executable name)
  add_executable(${name} ${ARGN} mhe.c scenario.c)
  target_compile_options(${name} PRIVATE ${MHE_OPTIMIZE} -std=c89 -pedantic -Wall -Wextra -Werror)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(MHE_PRECISION STREQUAL "single")
    target_compile_definitions(${name} PRIVATE NMPC_SINGLE)
  endif()
  if(MHE_BOARD)
    target_sources(${name} PRIVATE timing_target.c)
    irkgen_add_board_support(${name} BOARD ${MHE_BOARD})
    set_target_properties(${name} PROPERTIES SUFFIX .elf)
  else()
    target_sources(${name} PRIVATE timing_native.c ${IRKGEN_SHARE_DIR}/target/semihost.c)
    target_include_directories(${name} PRIVATE ${IRKGEN_SHARE_DIR}/target)
    target_compile_definitions(${name} PRIVATE IRKGEN_HOSTED)
    target_link_libraries(${name} PRIVATE m)
  endif()
endfunction()

# The estimator's integrator: gl4 with the NMPC controller's settings (one
# Newton iteration per step from warm stages, examples/nmpc_crane); the
# variants differ in steps and output points.
set(estimator PRECISION ${MHE_PRECISION} METHOD gl4 NEWTON 1 NEWTON_INIT 0 INIT warm PREFIX crane_mhe_)
mhe_executable(estimate_continuous estimate.c)
irkgen_add_integrator(estimate_continuous MODEL ${MHE_MODEL} STEPS 2 HORIZON 0.1 OUTPUT gyro:25 ${estimator}
                      LIBRARY continuous_integrator)
mhe_executable(estimate_averaged estimate.c)
target_compile_definitions(estimate_averaged PRIVATE MHE_AVERAGE=1)
irkgen_add_integrator(estimate_averaged MODEL ${MHE_MODEL} STEPS 2 HORIZON 0.1 OUTPUT gyro:1 ${estimator}
                      LIBRARY averaged_integrator)
mhe_executable(estimate_brute_force estimate.c)
target_compile_definitions(estimate_brute_force PRIVATE MHE_CALLS=25)
irkgen_add_integrator(estimate_brute_force MODEL ${MHE_MODEL} STEPS 1 HORIZON 0.004 ${estimator}
                      LIBRARY brute_force_integrator)
# The truth: radau5, four steps per high-rate period, no sensitivities.
irkgen_add_integrator(estimate_continuous MODEL ${MHE_MODEL} METHOD radau5 STEPS 4 HORIZON 0.004 SENS none
                      PRECISION ${MHE_PRECISION} PREFIX plant_)
target_link_libraries(estimate_averaged PRIVATE plant_integrator)
target_link_libraries(estimate_brute_force PRIVATE plant_integrator)

# The NMPC fed by the continuous-output estimator, with the NMPC example's
# controller integrator (examples/nmpc_crane/CMakeLists.txt).
mhe_executable(closed_loop closed_loop.c ${NMPC_DIR}/nmpc.c ${NMPC_DIR}/qp.c ${NMPC_DIR}/reference.c)
target_include_directories(closed_loop PRIVATE ${NMPC_DIR})
target_link_libraries(closed_loop PRIVATE continuous_integrator plant_integrator)
irkgen_add_integrator(closed_loop MODEL ${CMAKE_CURRENT_SOURCE_DIR}/../../models/crane.irk METHOD gl4 STEPS 2
                      HORIZON 0.1 NEWTON 1 NEWTON_INIT 0 INIT warm PRECISION ${MHE_PRECISION} PREFIX crane_)

if(NOT MHE_BOARD)
  # The estimator's Gauss-Newton step against the dense normal equations, and
  # its failure paths. Differences of the re-simulated residuals match the
  # sensitivities only when they are the derivative of the integrator's map:
  # the test's integrator iterates Newton to convergence (one iteration per
  # step leaves a difference of about 1% of the step).
  mhe_executable(test_mhe test_mhe.c)
  irkgen_add_integrator(test_mhe MODEL ${MHE_MODEL} METHOD gl4 STEPS 2 HORIZON 0.1 OUTPUT gyro:25 NEWTON 3
                        PRECISION ${MHE_PRECISION} PREFIX crane_mhe_ LIBRARY converged_integrator)
  target_link_libraries(test_mhe PRIVATE plant_integrator)
endif()
