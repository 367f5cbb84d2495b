# irkgen_generate(<name> MODEL <file.irk> [METHOD m] [STEPS n] [HORIZON T]
#                 [PRECISION double|single] [PREFIX p]
#                 [SENS ift-r|ift|ind-ad|fd|none|adjoint] [HESSIAN]
#                 [LINEAR_SOLVER lu|qr] [STRUCTURE eliminate|none]
#                 [NEWTON L] [NEWTON_INIT L0] [NEWTON_RECOVER R] [NEWTON_TOL TOL]
#                 [ALG_NEWTON L] [ALG_INIT L0] [INIT extrapolate|warm] [FIRST_GUESS zero|rhs]
#                 [ERROR_ESTIMATE] [ATOL a] [RTOL r] [WORST_PATH]
#                 [OUTPUT NAME:GRID ...] [CONST NAME=VALUE ...] [DRIVER])
#
# Runs the generator at build time into ${CMAKE_CURRENT_BINARY_DIR}/<name>/ and
# creates a static library <name> with the integrator (plus <name>_driver, an
# executable, with DRIVER). Regenerates when the model, the options or the
# generator change.
function(irkgen_generate name)
  set(options METHOD STEPS HORIZON PRECISION SENS LINEAR_SOLVER STRUCTURE NEWTON NEWTON_INIT NEWTON_RECOVER NEWTON_TOL
      ALG_NEWTON ALG_INIT INIT FIRST_GUESS ATOL RTOL)
  cmake_parse_arguments(G "DRIVER;ERROR_ESTIMATE;WORST_PATH;HESSIAN" "MODEL;PREFIX;${options}" "OUTPUT;CONST" ${ARGN})
  if(NOT G_MODEL)
    message(FATAL_ERROR "irkgen_generate(${name}): MODEL is required")
  endif()
  if(NOT G_PREFIX)
    set(G_PREFIX "${name}_")
  endif()
  get_filename_component(model "${G_MODEL}" ABSOLUTE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${name}")
  set(args "${model}" -o "${out}" --prefix "${G_PREFIX}")
  foreach(opt ${options})
    if(DEFINED G_${opt})
      string(TOLOWER "${opt}" flag)
      string(REPLACE "_" "-" flag "${flag}")
      list(APPEND args "--${flag}" "${G_${opt}}")
    endif()
  endforeach()
  if(G_ERROR_ESTIMATE)
    list(APPEND args --error-estimate)
  endif()
  if(G_WORST_PATH)
    list(APPEND args --worst-path)
  endif()
  if(G_HESSIAN)
    list(APPEND args --hessian)
  endif()
  foreach(spec ${G_OUTPUT})
    list(APPEND args --output "${spec}")
  endforeach()
  foreach(spec ${G_CONST})
    list(APPEND args --const "${spec}")
  endforeach()
  set(outputs "${out}/${G_PREFIX}integrator.h" "${out}/${G_PREFIX}integrator.c")
  if(G_DRIVER)
    list(APPEND args --emit-driver)
    list(APPEND outputs "${out}/${G_PREFIX}driver.c")
  endif()
  if(TARGET irkgen)
    set(generator $<TARGET_FILE:irkgen>)
    set(generator_dep irkgen)
  elseif(IRKGEN_EXECUTABLE)
    set(generator ${IRKGEN_EXECUTABLE})
    set(generator_dep ${IRKGEN_EXECUTABLE})
  else()
    message(FATAL_ERROR "irkgen_generate: no irkgen target and IRKGEN_EXECUTABLE is not set")
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${out}"
    COMMAND ${generator} ${args}
    DEPENDS ${generator_dep} "${model}"
    COMMENT "irkgen ${name}"
    VERBATIM)
  add_library(${name} STATIC "${out}/${G_PREFIX}integrator.c" "${out}/${G_PREFIX}integrator.h")
  target_include_directories(${name} PUBLIC "${out}")
  target_link_libraries(${name} PUBLIC m)
  set_target_properties(${name} PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  if(G_DRIVER)
    add_executable(${name}_driver "${out}/${G_PREFIX}driver.c")
    target_link_libraries(${name}_driver PRIVATE ${name})
    set_target_properties(${name}_driver PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  endif()
endfunction()

# irkgen_add_integrator(<target> MODEL <file.irk> [the options of irkgen_generate]
#                       [LIBRARY <name>])
#
# For firmware: generates the integrator at build time and links it into
# <target>, compiled with <target>'s compile options (CPU and FPU flags). The
# integrator is a static library named <name> (default: <prefix>integrator).
function(irkgen_add_integrator target)
  cmake_parse_arguments(A "" "PREFIX;LIBRARY" "" ${ARGN})
  if(NOT A_PREFIX)
    message(FATAL_ERROR "irkgen_add_integrator(${target}): PREFIX is required")
  endif()
  set(name ${A_LIBRARY})
  if(NOT name)
    set(name ${A_PREFIX}integrator)
  endif()
  list(FILTER ARGN EXCLUDE REGEX "^LIBRARY$")
  if(A_LIBRARY)
    list(REMOVE_ITEM ARGN ${A_LIBRARY})
  endif()
  irkgen_generate(${name} ${ARGN})
  target_compile_options(${name} PRIVATE $<TARGET_PROPERTY:${target},COMPILE_OPTIONS>)
  target_link_libraries(${target} PRIVATE ${name})
endfunction()
