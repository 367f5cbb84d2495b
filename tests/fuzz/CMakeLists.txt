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
add_custom_target(fuzz_harnesses ALL DEPENDS fuzz_frontend)

# The regression inputs (found by fuzzing, kept once fixed) and the seeds run
# once each; then a bounded fuzzing run from the seeds, the shipped models and
# the test models, its new inputs kept in the build tree.
set(harness ${CMAKE_CURRENT_BINARY_DIR}/fuzz_frontend)
set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/regressions/frontend ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/models)
add_test(NAME fuzz.frontend.regressions COMMAND ${harness} -runs=0 ${seeds})
add_test(NAME fuzz.frontend
         COMMAND ${harness} -max_total_time=60 -timeout=10 -rss_limit_mb=2048 -max_len=8192
                 -dict=${CMAKE_CURRENT_SOURCE_DIR}/irk.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus-frontend ${seeds})
set_tests_properties(fuzz.frontend.regressions fuzz.frontend PROPERTIES LABELS "fuzz;native" TIMEOUT 300)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-frontend)
