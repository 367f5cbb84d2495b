# libFuzzer harnesses (clang with compiler-rt's libFuzzer, ASan + UBSan). The
# tree builds with the default compiler, so the generator's sources compile
# once more with clang++ and the sanitizers, one object per source (in
# parallel, shared by the two harnesses), and each harness links them.
find_program(IRKGEN_CLANGXX NAMES clang++-14 clang++)
if(NOT IRKGEN_CLANGXX)
  message(WARNING "clang++ not found: the fuzz harnesses and their tests are not built")
  return()
endif()

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
# Line tables, not full debug info: the sanitizers' reports keep file:line,
# and the objects compile a quarter faster.
set(fuzz_flags -std=c++17 -O1 -gline-tables-only ${sanitizers} -I${PROJECT_SOURCE_DIR}/generator -I${eigen_include})
file(GLOB_RECURSE generator_headers ${PROJECT_SOURCE_DIR}/generator/*.h)
get_property(core_sources GLOBAL PROPERTY IRKGEN_GENERATOR_SOURCES)
set(frontend_objects "")
set(core_objects "")
# Except methods/tableau.cpp: the Butcher tableaux depend on the method's name
# and stage count only (their unit tests cover every method), and its Eigen
# eigenvalue code takes a minute to compile instrumented, a quarter of that
# without; it links uninstrumented.
foreach(source ${core_sources})
  string(REPLACE "/" "_" stem "${source}")
  set(object ${CMAKE_CURRENT_BINARY_DIR}/objects/${stem}.o)
  set(flags ${fuzz_flags} -fsanitize=fuzzer-no-link)
  if(source STREQUAL "methods/tableau.cpp")
    set(flags -std=c++17 -O1 -I${PROJECT_SOURCE_DIR}/generator -I${eigen_include})
  endif()
  add_custom_command(
    OUTPUT ${object}
    COMMAND ${IRKGEN_CLANGXX} ${flags} -c ${PROJECT_SOURCE_DIR}/generator/${source} -o ${object}
    DEPENDS ${PROJECT_SOURCE_DIR}/generator/${source} ${generator_headers}
    COMMENT "clang++ ${source} for the fuzz harnesses"
    VERBATIM)
  list(APPEND core_objects ${object})
  if(source MATCHES "^(model|graph)/")
    list(APPEND frontend_objects ${object})
  endif()
endforeach()
foreach(harness frontend generator)
  if(harness STREQUAL "frontend")
    set(objects ${frontend_objects})
  else()
    set(objects ${core_objects})
  endif()
  add_custom_command(
    OUTPUT fuzz_${harness}
    COMMAND ${IRKGEN_CLANGXX} ${fuzz_flags} -fsanitize=fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${harness}.cpp ${objects}
            -o fuzz_${harness}
    DEPENDS ${objects} ${generator_headers} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${harness}.cpp
    COMMENT "clang++ -fsanitize=fuzzer,address,undefined fuzz_${harness}"
    VERBATIM)
endforeach()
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
#   irkgen_fuzz_tests(<name> TIMEOUT <s> MAX_LEN <bytes> [DICT <file>] CORPUS <dir>...)
function(irkgen_fuzz_tests name)
  cmake_parse_arguments(T "" "TIMEOUT;MAX_LEN;DICT" "CORPUS" ${ARGN})
  set(harness ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  file(MAKE_DIRECTORY ${corpus})
  set(dict "")
  if(T_DICT)
    set(dict -dict=${T_DICT})
  endif()
  add_test(NAME fuzz.${name}.regressions COMMAND ${harness} -runs=0 ${T_CORPUS})
  add_test(NAME fuzz.${name}
           COMMAND ${harness} -max_total_time=15 -timeout=${T_TIMEOUT} -rss_limit_mb=2048 -max_len=${T_MAX_LEN} ${dict}
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${corpus} ${T_CORPUS})
  set_tests_properties(fuzz.${name}.regressions fuzz.${name} PROPERTIES LABELS "fuzz;native" TIMEOUT 300)
endfunction()

# The model harnesses mutate with the model language's dictionary.
irkgen_fuzz_tests(frontend TIMEOUT 10 MAX_LEN 8192 DICT ${CMAKE_CURRENT_SOURCE_DIR}/irk.dict
                  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/frontend ${PROJECT_SOURCE_DIR}/models
                  ${PROJECT_SOURCE_DIR}/tests/models)
irkgen_fuzz_tests(generator TIMEOUT 20 MAX_LEN 4096 DICT ${CMAKE_CURRENT_SOURCE_DIR}/irk.dict
                  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/generator ${generator_seeds})

# Generated-code harnesses: one integrator generated in double and single
# precision, compiled with the sanitizers and fuzzed through
# fuzz_integrator.cpp (inputs from the fuzz bytes; see its comment).
#   irkgen_fuzz_integrator(<name> MODEL <model> <irkgen_generate options> [GROUP <group>] [ADJOINT] [HESSIAN])
# The generated C compiles at -O0: the sanitizers instrument the same code,
# and unrolled integrators compile five times faster than at -O1.
set(integrator_flags -gline-tables-only -fsanitize=address,undefined -fno-sanitize-recover=all)
function(irkgen_fuzz_integrator name)
  cmake_parse_arguments(F "ADJOINT;HESSIAN" "MODEL;GROUP;METHOD" "" ${ARGN})
  set(objects "")
  set(defines "")
  if(F_ADJOINT OR F_HESSIAN)
    list(APPEND defines -DIRKGEN_ADJOINT)
    list(APPEND F_UNPARSED_ARGUMENTS SENS adjoint)
  endif()
  if(F_HESSIAN)
    list(APPEND defines -DIRKGEN_HESSIAN)
    list(APPEND F_UNPARSED_ARGUMENTS HESSIAN)
  endif()
  if(NOT F_METHOD MATCHES "^erk")
    list(APPEND defines -DIRKGEN_NEWTON_CHECK)
  endif()
  foreach(precision double single)
    set(lib fuzz_${name}_${precision})
    string(SUBSTRING ${precision} 0 1 p)
    set(prefix ${name}_${p}_)
    irkgen_generate(${lib} MODEL ${PROJECT_SOURCE_DIR}/models/${F_MODEL}.irk PREFIX ${prefix} PRECISION ${precision}
                    METHOD ${F_METHOD} ${F_UNPARSED_ARGUMENTS})
    set_target_properties(${lib} PROPERTIES EXCLUDE_FROM_ALL ON)  # only its generated files are used
    set(source ${CMAKE_CURRENT_BINARY_DIR}/${lib}/${prefix}integrator.c)
    add_custom_command(OUTPUT ${lib}.o
                       COMMAND ${IRKGEN_CLANG} -std=c89 -O0 ${integrator_flags} -fsanitize=fuzzer-no-link -c ${source}
                               -o ${lib}.o
                       DEPENDS ${source} COMMENT "clang -fsanitize=address,undefined ${prefix}integrator.c" VERBATIM)
    list(APPEND objects ${CMAKE_CURRENT_BINARY_DIR}/${lib}.o)
    string(TOUPPER ${precision} which)
    string(TOUPPER ${prefix} macro)
    list(APPEND defines -DIRKGEN_${which}=${prefix} -DIRKGEN_${which}_MACRO=${macro}
                "-DIRKGEN_${which}_HEADER=\"${CMAKE_CURRENT_BINARY_DIR}/${lib}/${prefix}integrator.h\"")
  endforeach()
  if(F_GROUP)
    list(APPEND defines -DIRKGEN_GROUP=${F_GROUP} -DIRKGEN_GROUP_MACRO=${F_GROUP}_)
  endif()
  add_custom_command(OUTPUT fuzz_${name}
                     COMMAND ${IRKGEN_CLANGXX} -std=c++17 -O1 ${integrator_flags} -fsanitize=fuzzer ${defines}
                             "-DIRKGEN_SCENARIO=\"${F_MODEL}\"" -I${PROJECT_SOURCE_DIR}/tests
                             ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_integrator.cpp ${objects} -lm -o fuzz_${name}
                     DEPENDS ${objects} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_integrator.cpp
                             ${PROJECT_SOURCE_DIR}/tests/support/model_scenarios.h
                     COMMENT "clang++ -fsanitize=fuzzer,address,undefined fuzz_${name}" VERBATIM)
  add_custom_target(fuzz_${name}_harness ALL DEPENDS fuzz_${name})
  irkgen_fuzz_tests(${name} TIMEOUT 10 MAX_LEN 96 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/integrator)
endfunction()

find_program(IRKGEN_CLANG NAMES clang-14 clang)
irkgen_fuzz_integrator(crane_gl4 MODEL crane METHOD gl4 STEPS 4)
irkgen_fuzz_integrator(crane_erk4 MODEL crane METHOD erk4 STEPS 5)
irkgen_fuzz_integrator(crane_gl4_adjoint MODEL crane METHOD gl4 STEPS 4 ADJOINT)
irkgen_fuzz_integrator(pendulum_radau5_hessian MODEL pendulum METHOD radau5 STEPS 4 HORIZON 1 HESSIAN)
irkgen_fuzz_integrator(pendulum_radau5 MODEL pendulum METHOD radau5 STEPS 4 HORIZON 1 OUTPUT forces:8 GROUP forces)
irkgen_fuzz_integrator(pendulum_esdirk4 MODEL pendulum METHOD esdirk4 STEPS 4 HORIZON 1 OUTPUT forces:8 GROUP forces)
