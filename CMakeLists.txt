cmake_minimum_required(VERSION 3.20)
project(irkgen VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/Irkgen.cmake)

# The cross build (toolchains/arm-none-eabi.cmake): the firmware only, with a
# host-built generator (IRKGEN_EXECUTABLE) and a board (IRKGEN_BOARD).
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(target)
  return()
endif()

option(IRKGEN_BUILD_TESTS "Build the native tests (GoogleTest, SUNDIALS)" ON)
option(IRKGEN_BUILD_BENCH "Build the benchmarks (SUNDIALS)" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(generator)

# cmake --install: the generator, and what a firmware project needs to use it
# (find_package(irkgen): irkgen_generate, irkgen_add_integrator,
# irkgen_add_board_support; the boards, the toolchain file, the target code).
install(TARGETS irkgen RUNTIME DESTINATION bin)
configure_file(cmake/irkgenConfig.cmake.in ${CMAKE_BINARY_DIR}/irkgenConfig.cmake @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/irkgenConfig.cmake cmake/Irkgen.cmake cmake/IrkgenBoard.cmake
        DESTINATION lib/cmake/irkgen)
install(DIRECTORY boards toolchains DESTINATION share/irkgen)
install(FILES target/startup.c target/semihost.c target/semihost.h target/counter.c target/counter.h
        DESTINATION share/irkgen/target)

if(IRKGEN_BUILD_TESTS OR IRKGEN_BUILD_BENCH)
  find_package(SUNDIALS 6 REQUIRED COMPONENTS arkode cvodes idas nvecserial sunmatrixdense sunlinsoldense)
  add_subdirectory(tests/support)
endif()
if(IRKGEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The benchmarks build on demand (cmake --build build --target benchmarks, or
# one program by name): their ~90 integrators at -O2 are a third of the test
# build otherwise, and no test runs them.
if(IRKGEN_BUILD_BENCH)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()
