# The generator: one static library per stage (generator/README.md), each
# linking only the stages below it, so that a call against that order fails
# to link; irkgen_core is all of them, and the irkgen CLI sits on top. The
# global property IRKGEN_GENERATOR_SOURCES lists every source (relative to
# this folder) for the fuzz harnesses' instrumented build.
function(irkgen_stage name)
  cmake_parse_arguments(S "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(${name} STATIC ${S_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${S_DEPENDS})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wshadow)
  set_property(GLOBAL APPEND PROPERTY IRKGEN_GENERATOR_SOURCES ${S_SOURCES})
endfunction()

# The front end: the model language, the expression graph, the methods.
irkgen_stage(irkgen_graph SOURCES graph/graph.cpp graph/derivative.cpp)
irkgen_stage(irkgen_methods SOURCES methods/tableau.cpp DEPENDS Eigen3::Eigen)
irkgen_stage(irkgen_model
  SOURCES model/lexer.cpp model/parser.cpp model/check.cpp model/structure.cpp
  DEPENDS irkgen_graph)

# Code generation, bottom up (codegen/<folder>).
irkgen_stage(irkgen_print
  SOURCES codegen/print/code_writer.cpp codegen/print/c_printer.cpp codegen/print/straight_line.cpp
          codegen/print/function_split.cpp
  DEPENDS irkgen_graph)
irkgen_stage(irkgen_model_code
  SOURCES codegen/model_code/model_functions.cpp codegen/model_code/second_derivatives.cpp
  DEPENDS irkgen_print irkgen_model)
irkgen_stage(irkgen_context
  SOURCES codegen/context/options.cpp codegen/context/emit_context.cpp
  DEPENDS irkgen_model_code irkgen_methods)
irkgen_stage(irkgen_linalg
  SOURCES codegen/linalg/reciprocal_check.cpp codegen/linalg/lu.cpp codegen/linalg/qr.cpp
          codegen/linalg/newton_blocks.cpp
  DEPENDS irkgen_context)
irkgen_stage(irkgen_step
  SOURCES codegen/step/step_code.cpp codegen/step/algebraic.cpp codegen/step/second_order.cpp
  DEPENDS irkgen_linalg)
irkgen_stage(irkgen_collocation
  SOURCES codegen/collocation/newton_system.cpp codegen/collocation/newton_stages.cpp
          codegen/collocation/newton_convergence.cpp
          codegen/collocation/irk_sensitivities.cpp codegen/collocation/irk_step.cpp
  DEPENDS irkgen_step)
irkgen_stage(irkgen_explicit SOURCES codegen/explicit/erk_step.cpp DEPENDS irkgen_step)
irkgen_stage(irkgen_outputs
  SOURCES codegen/outputs/continuous_output.cpp codegen/outputs/error_estimate.cpp
  DEPENDS irkgen_step)
irkgen_stage(irkgen_adjoint
  SOURCES codegen/adjoint/adjoint_sweep.cpp codegen/adjoint/transposed_solve.cpp codegen/adjoint/hessian.cpp
  DEPENDS irkgen_outputs)
irkgen_stage(irkgen_budget
  SOURCES codegen/budget/budget.cpp codegen/budget/executed.cpp
          codegen/budget/size_estimate.cpp
  DEPENDS irkgen_collocation irkgen_outputs irkgen_adjoint)
irkgen_stage(irkgen_integrator
  SOURCES codegen/integrator/constant_check.cpp codegen/integrator/driver.cpp
          codegen/integrator/integrator_files.cpp codegen/integrator/integrator.cpp
  DEPENDS irkgen_budget irkgen_explicit)

add_library(irkgen_core INTERFACE)
target_link_libraries(irkgen_core INTERFACE irkgen_integrator)

add_executable(irkgen cli/main.cpp)
target_link_libraries(irkgen PRIVATE irkgen_core)
target_compile_options(irkgen PRIVATE -Wall -Wextra -Wshadow)
