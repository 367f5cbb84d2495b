# The generator: a library of compiler stages and the irkgen CLI on top.
add_library(irkgen_core STATIC
  model/lexer.cpp
  model/parser.cpp
  model/check.cpp
  model/structure.cpp
  graph/graph.cpp
  graph/derivative.cpp
  methods/tableau.cpp
  codegen/c_printer.cpp
  codegen/code_writer.cpp
  codegen/function_split.cpp
  codegen/straight_line.cpp
  codegen/model_functions.cpp
  codegen/lu.cpp
  codegen/qr.cpp
  codegen/newton_blocks.cpp
  codegen/options.cpp
  codegen/emit_context.cpp
  codegen/erk_step.cpp
  codegen/irk_step.cpp
  codegen/irk_sensitivities.cpp
  codegen/newton_system.cpp
  codegen/newton_convergence.cpp
  codegen/error_estimate.cpp
  codegen/size_estimate.cpp
  codegen/budget.cpp
  codegen/algebraic.cpp
  codegen/constant_check.cpp
  codegen/continuous_output.cpp
  codegen/driver.cpp
  codegen/integrator.cpp
)
target_include_directories(irkgen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irkgen_core PUBLIC Eigen3::Eigen)
target_compile_options(irkgen_core PRIVATE -Wall -Wextra -Wshadow)

add_executable(irkgen cli/main.cpp)
target_link_libraries(irkgen PRIVATE irkgen_core)
target_compile_options(irkgen PRIVATE -Wall -Wextra -Wshadow)
