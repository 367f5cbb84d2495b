# The generated-code contract (tests/contract/contract.sh), one ctest test per check.
set(contract_env "IRKGEN=$<TARGET_FILE:irkgen>" "MODELS=${PROJECT_SOURCE_DIR}/models"
                 "TEST_MODELS=${PROJECT_SOURCE_DIR}/tests/models"
                 "WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
function(irkgen_contract_test name)
  add_test(NAME contract.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/contract.sh ${ARGN})
  set_tests_properties(contract.${name} PROPERTIES ENVIRONMENT "${contract_env}" LABELS "native;contract" TIMEOUT 600)
endfunction()

# The compile matrix: gcc at -O1 in double precision, for the warnings that
# need its optimiser, linking every integrator into one program; the rest
# -fsyntax-only (clang's diagnostics and g++'s C++ checks need no optimiser).
find_program(IRKGEN_CLANG clang)
irkgen_contract_test(compile.gcc.double compile gcc double)
set_tests_properties(contract.compile.gcc.double PROPERTIES COST 75)
irkgen_contract_test(compile.gcc.single compile gcc single syntax)
foreach(precision double single)
  irkgen_contract_test(compile.g++.${precision} compile g++ ${precision} syntax)
  if(IRKGEN_CLANG)
    irkgen_contract_test(compile.clang.${precision} compile clang ${precision} syntax)
  endif()
endforeach()
foreach(check symbols structure determinism cli driver split)
  irkgen_contract_test(${check} ${check})
endforeach()
find_program(IRKGEN_VALGRIND valgrind)
if(IRKGEN_VALGRIND)
  irkgen_contract_test(valgrind valgrind)
  set_tests_properties(contract.valgrind PROPERTIES COST 60)
endif()

# irkgen --report against the real figures (budget.py): the source, the RAM
# of the memory struct, the Cortex-M text per core class and precision
# (arm-none-eabi-gcc -O2) and the floating-point operations of a call, each
# within a factor of 1.5.
find_program(IRKGEN_ARM_GCC_FOR_BUDGET arm-none-eabi-gcc)
find_package(Python3 COMPONENTS Interpreter)
if(IRKGEN_ARM_GCC_FOR_BUDGET)
  add_test(NAME contract.budget
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/budget.py --irkgen $<TARGET_FILE:irkgen> --check
                   --jobs 2)
  # COST: ctest starts the longest tests first, so that none of them is left running alone at the end.
  set_tests_properties(contract.budget PROPERTIES LABELS "native;contract" TIMEOUT 600 PROCESSORS 2 COST 100)
endif()

# The generator's layout (layers.py, generator/README.md): no include cycle
# among its units or its folders, at most 10 source files a folder, and no
# include chain longer than 10 units.
add_test(NAME contract.layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers.py
                                      ${PROJECT_SOURCE_DIR}/generator)
set_tests_properties(contract.layers PROPERTIES LABELS "native;contract")

# The status matrix (flag_matrix.py): target/status_matrix.c and its
# integrators built with each flag set of status_matrix.cmake by gcc and
# clang, in both precisions; statuses and results against the -O2 build.
# The Cortex-M builds of the same matrix are tests/qemu's.
include(status_matrix.cmake)
foreach(precision double single)
  irkgen_status_sources(${precision} ${precision} status_sources_${precision})
endforeach()
add_custom_target(status_matrix_sources ALL DEPENDS ${status_sources_double} ${status_sources_single})
foreach(cc gcc clang)
  if(cc STREQUAL "clang" AND NOT IRKGEN_CLANG)
    continue()
  endif()
  foreach(precision double single)
    add_test(NAME contract.flags.${cc}.${precision}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flag_matrix.py native --cc ${cc}
                     --precision ${precision} --target ${PROJECT_SOURCE_DIR}/target
                     --work ${CMAKE_CURRENT_BINARY_DIR}/work/flags --sources ${status_sources_${precision}}
                     ${IRKGEN_FLAG_SET_ARGS})
    set_tests_properties(contract.flags.${cc}.${precision} PROPERTIES LABELS "native;contract" TIMEOUT 600)
  endforeach()
endforeach()
