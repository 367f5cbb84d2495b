# The generated-code contract (tests/contract/contract.sh), one ctest test per check.
set(contract_env "IRKGEN=$<TARGET_FILE:irkgen>" "MODELS=${PROJECT_SOURCE_DIR}/models"
                 "TEST_MODELS=${PROJECT_SOURCE_DIR}/tests/models"
                 "WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
function(irkgen_contract_test name)
  add_test(NAME contract.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/contract.sh ${ARGN})
  set_tests_properties(contract.${name} PROPERTIES ENVIRONMENT "${contract_env}" LABELS "native;contract" TIMEOUT 600)
endfunction()

find_program(IRKGEN_CLANG clang)
foreach(precision double single)
  irkgen_contract_test(compile.gcc.${precision} compile gcc ${precision})
  irkgen_contract_test(compile.g++.${precision} compile g++ ${precision})
  if(IRKGEN_CLANG)
    irkgen_contract_test(compile.clang.${precision} compile clang ${precision})
  endif()
endforeach()
foreach(check symbols structure determinism cli driver)
  irkgen_contract_test(${check} ${check})
endforeach()
find_program(IRKGEN_VALGRIND valgrind)
if(IRKGEN_VALGRIND)
  irkgen_contract_test(valgrind valgrind)
endif()
