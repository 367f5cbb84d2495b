# libFuzzer harnesses (clang with compiler-rt's libFuzzer, ASan + UBSan). The
# tree builds with the default compiler, so each harness is one clang++
# command over the generator sources it needs.
find_program(IRKGEN_CLANGXX NAMES clang++-14 clang++)
if(NOT IRKGEN_CLANGXX)
  message(WARNING "clang++ not found: the fuzz harnesses and their tests are not built")
  return()
endif()

set(fuzz_flags -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
               -I${PROJECT_SOURCE_DIR}/generator)
set(frontend_sources model/lexer.cpp model/parser.cpp model/check.cpp model/structure.cpp graph/graph.cpp
                     graph/derivative.cpp)
list(TRANSFORM frontend_sources PREPEND ${PROJECT_SOURCE_DIR}/generator/)
file(GLOB_RECURSE generator_headers ${PROJECT_SOURCE_DIR}/generator/*.h)

add_custom_command(
  OUTPUT fuzz_frontend
  COMMAND ${IRKGEN_CLANGXX} ${fuzz_flags} ${frontend_sources} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_frontend.cpp
          -o fuzz_frontend
  DEPENDS ${frontend_sources} ${generator_headers} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_frontend.cpp
  COMMENT "clang++ -fsanitize=fuzzer,address,undefined fuzz_frontend"
  VERBATIM)
get_target_property(core_sources irkgen_core SOURCES)
list(TRANSFORM core_sources PREPEND ${PROJECT_SOURCE_DIR}/generator/)
get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_custom_command(
  OUTPUT fuzz_generator
  COMMAND ${IRKGEN_CLANGXX} ${fuzz_flags} -I${eigen_include} ${core_sources}
          ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_generator.cpp -o fuzz_generator
  DEPENDS ${core_sources} ${generator_headers} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_generator.cpp
  COMMENT "clang++ -fsanitize=fuzzer,address,undefined fuzz_generator"
  VERBATIM)
add_custom_target(fuzz_harnesses ALL DEPENDS fuzz_frontend fuzz_generator)

# The generator harness's seeds: every model behind four option bytes (gl4
# with an output group, radau5, erk4, gl2 without sensitivities).
file(GLOB seed_models ${PROJECT_SOURCE_DIR}/models/*.irk ${PROJECT_SOURCE_DIR}/tests/models/*.irk)
set(generator_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds-generator)
file(MAKE_DIRECTORY ${generator_seeds})
foreach(model ${seed_models})
  get_filename_component(stem ${model} NAME_WE)
  file(READ ${model} text)
  foreach(prefix "R0P0" "W1 1" "E0 0" "F21a")
    string(MAKE_C_IDENTIFIER "${prefix}" tag)
    file(WRITE ${generator_seeds}/${stem}_${tag} "${prefix}${text}")
  endforeach()
endforeach()

# Per harness: the regression inputs (found by fuzzing, kept once fixed) and
# the seeds run once each; then a bounded fuzzing run from them, its new
# inputs kept in the build tree.
function(irkgen_fuzz_tests name timeout max_len)
  set(harness ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  file(MAKE_DIRECTORY ${corpus})
  add_test(NAME fuzz.${name}.regressions COMMAND ${harness} -runs=0 ${ARGN})
  add_test(NAME fuzz.${name}
           COMMAND ${harness} -max_total_time=60 -timeout=${timeout} -rss_limit_mb=2048 -max_len=${max_len}
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/irk.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${corpus}
                   ${ARGN})
  set_tests_properties(fuzz.${name}.regressions fuzz.${name} PROPERTIES LABELS "fuzz;native" TIMEOUT 300)
endfunction()

irkgen_fuzz_tests(frontend 10 8192 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/frontend ${PROJECT_SOURCE_DIR}/models
                  ${PROJECT_SOURCE_DIR}/tests/models)
irkgen_fuzz_tests(generator 20 4096 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/generator ${generator_seeds})
