# Benchmarks: programs that print figures (not tests).
# Generated code is compiled at -O2, the level the published comparisons use.
set(IRKGEN_BENCH_CFLAGS "-O2" CACHE STRING "Compiler flags for generated integrators in the benchmarks")
separate_arguments(bench_cflags UNIX_COMMAND "${IRKGEN_BENCH_CFLAGS}")

# bench_at_fewest_steps(<name> MODEL <file.irk> METHOD <m> ACCURACY <a> INPUT <stdin>
#                       [HORIZON T] [OUTPUT NAME:GRID] [MAX_STEPS N])
# The integrator at the fewest steps whose maximum relative state error at T
# reaches the accuracy (bench/find_step_counts.py against gl8 in 400 steps),
# found while it builds, so every method is timed at its own count (the
# count is <PREFIX>STEPS in its header; MAX_STEPS, default 4096, when none
# reaches it); a static library <name>, compiled at the benchmarks' flags.
function(bench_at_fewest_steps name)
  cmake_parse_arguments(B "" "MODEL;METHOD;ACCURACY;INPUT;HORIZON;OUTPUT;MAX_STEPS" "" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  if(NOT B_MAX_STEPS)
    set(B_MAX_STEPS 4096)
  endif()
  set(options --horizon ${B_HORIZON})
  if(B_OUTPUT)
    list(APPEND options --output ${B_OUTPUT})
  endif()
  add_custom_command(
    OUTPUT ${out}/${name}_integrator.h ${out}/${name}_integrator.c
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generate_at_fewest_steps.py --irkgen $<TARGET_FILE:irkgen>
            --model ${B_MODEL} --input ${B_INPUT} --method ${B_METHOD} --accuracy ${B_ACCURACY} --out ${out}
            --prefix ${name}_ --max-steps ${B_MAX_STEPS} --work ${CMAKE_CURRENT_BINARY_DIR} -- ${options}
    DEPENDS irkgen ${B_MODEL} ${CMAKE_CURRENT_SOURCE_DIR}/generate_at_fewest_steps.py
            ${CMAKE_CURRENT_SOURCE_DIR}/find_step_counts.py
    COMMENT "irkgen ${name} at the fewest steps reaching ${B_ACCURACY}"
    VERBATIM)
  add_library(${name} STATIC ${out}/${name}_integrator.c ${out}/${name}_integrator.h)
  target_include_directories(${name} PUBLIC ${out})
  target_link_libraries(${name} PUBLIC m)
  set_target_properties(${name} PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE ${bench_cflags})
endfunction()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(crane_input "0 0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3 0 0")  # t0 x0 u: model_scenarios.h's crane
set(pendulum_input "0 1 -5 1 0.1 -0.5 0.1 -1.5 -0.3 -0.3 -3 19 0")  # t0 x0 z0 u
set(kite_dae_input "0 43.30127018922193 0 25 0 10 0 50 0 0 0.8 0 0.4 0 0 0.8")

irkgen_generate(crane_main MODEL ${PROJECT_SOURCE_DIR}/models/crane.irk PREFIX crane_)
target_compile_options(crane_main PRIVATE ${bench_cflags})
add_executable(main_job main_job.cpp)
target_link_libraries(main_job PRIVATE crane_main irkgen_reference)

# Crane with gl2/gl4/gl6 at the fewest steps that reach 1e-3 and 1e-6
# (thesis Table 6.4).
set(bench_integrators "")
foreach(method gl2 gl4 gl6)
  foreach(accuracy 1e-3 1e-6)
    string(REPLACE "1e-" "e" tag ${accuracy})
    bench_at_fewest_steps(bench_crane_${method}_${tag} MODEL ${PROJECT_SOURCE_DIR}/models/crane.irk METHOD ${method}
                          ACCURACY ${accuracy} INPUT ${crane_input} HORIZON 0.1)
    list(APPEND bench_integrators bench_crane_${method}_${tag})
  endforeach()
endforeach()
add_executable(bench_crane bench_crane.cpp)
target_link_libraries(bench_crane PRIVATE ${bench_integrators} irkgen_reference)

# Tight CVODES references for the precision study (qemu/study.py).
foreach(model crane vanderpol)
  irkgen_generate(reference_model_${model} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk PREFIX ref_${model}_)
  add_executable(reference_${model} reference_cli.cpp)
  string(TOUPPER "ref_${model}_" macro)
  target_compile_definitions(reference_${model} PRIVATE REFERENCE_PREFIX=ref_${model}_ REFERENCE_MACRO=${macro}
                                                        REFERENCE_HEADER="ref_${model}_integrator.h")
  target_link_libraries(reference_${model} PRIVATE reference_model_${model} irkgen_reference)
endforeach()

# The SUNDIALS side of the benchmark report (bench/report.py), one program per
# model: CVODES for the ODEs, IDAS for the DAEs, over the thesis's horizons.
foreach(spec vanderpol:0.1:0 crane:0.1:0 powerkite:0.1:0 pendulum:1:1 kite_dae:1:1)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 horizon)
  list(GET spec 2 dae)
  irkgen_generate(sweep_model_${model} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk PREFIX sweep_${model}_
                  HORIZON ${horizon} SENS none)
  target_compile_options(sweep_model_${model} PRIVATE ${bench_cflags})
  add_executable(sundials_sweep_${model} sundials_sweep.cpp)
  string(TOUPPER "sweep_${model}_" macro)
  target_compile_definitions(sundials_sweep_${model} PRIVATE SWEEP_PREFIX=sweep_${model}_ SWEEP_MACRO=${macro}
                                                          SWEEP_HEADER="sweep_${model}_integrator.h" SWEEP_DAE=${dae})
  target_link_libraries(sundials_sweep_${model} PRIVATE sweep_model_${model} irkgen_reference)
endforeach()

# DAEs (thesis Tables 6.6-6.7 at 1e-3 and 1e-6): pendulum and kite DAE with
# gl2/gl4/gl6 at the fewest steps that reach each accuracy with the default
# iterations (bench_dae prints its own error column against IDAS).
set(bench_dae_integrators "")
foreach(model pendulum kite_dae)
  foreach(method gl2 gl4 gl6)
    foreach(accuracy 1e-3 1e-6)
      string(REPLACE "1e-" "e" tag ${accuracy})
      set(name bench_${model}_${method}_${tag})
      bench_at_fewest_steps(${name} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD ${method}
                            ACCURACY ${accuracy} INPUT ${${model}_input} HORIZON 1)
      list(APPEND bench_dae_integrators ${name})
    endforeach()
  endforeach()
endforeach()
add_executable(bench_dae bench_dae.cpp)
target_link_libraries(bench_dae PRIVATE ${bench_dae_integrators} irkgen_reference)

# Multi-rate measurements (thesis Table 6.9): the kite DAE's position at
# 1 kHz over 1 s by continuous output. Per method and state accuracy, the
# fewest steps (default iterations, IFT-R) whose max relative state error at T
# reaches it, found while it builds, at most 1000 (radau1 reaches 1e-3
# nowhere below, gl2 not 1e-6): the bench prints the error it reaches. Per
# method 1000 steps without output give the reference cost.
set(output_rows radau1:1e-2 radau1:1e-3 gl2:1e-2 gl2:1e-3 gl2:1e-4 gl2:1e-5 gl2:1e-6
                radau3:1e-2 radau3:1e-3 radau3:1e-4 radau3:1e-5 radau3:1e-6 gl4:1e-2 gl4:1e-3 gl4:1e-4 gl4:1e-5 gl4:1e-6
                radau5:1e-2 radau5:1e-3 radau5:1e-4 radau5:1e-5 radau5:1e-6 gl6:1e-2 gl6:1e-3 gl6:1e-4 gl6:1e-5 gl6:1e-6)
set(output_headers "")
set(output_entries "")
set(output_integrators "")
foreach(row ${output_rows})
  string(REPLACE ":" ";" row "${row}")
  list(GET row 0 method)
  list(GET row 1 accuracy)
  string(REPLACE "1e-" "e" tag ${accuracy})
  set(name bench_out_${method}_${tag})
  string(TOUPPER "${name}_" macro)
  bench_at_fewest_steps(${name} MODEL ${PROJECT_SOURCE_DIR}/models/kite_dae.irk METHOD ${method} ACCURACY ${accuracy}
                        INPUT ${kite_dae_input} HORIZON 1 OUTPUT position:1000 MAX_STEPS 1000)
  list(APPEND output_integrators ${name})
  string(APPEND output_headers "#include \"${name}_integrator.h\"\n")
  string(APPEND output_entries "IRKGEN_OUTPUT_ENTRY(${name}_, ${macro}, \"${method}\", ${accuracy}),\n")
endforeach()
foreach(method radau1 gl2 radau3 gl4 radau5 gl6)
  set(name bench_ref_${method}_n1000)
  string(TOUPPER "${name}_" macro)
  irkgen_generate(${name} MODEL ${PROJECT_SOURCE_DIR}/models/kite_dae.irk METHOD ${method} STEPS 1000 HORIZON 1)
  target_compile_options(${name} PRIVATE ${bench_cflags})
  list(APPEND output_integrators ${name})
  string(APPEND output_headers "#include \"${name}_integrator.h\"\n")
  string(APPEND output_entries "IRKGEN_REFERENCE_ENTRY(${name}_, ${macro}, \"${method}\", 1000),\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/output_list/bench_output_headers.inc CONTENT "${output_headers}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/output_list/bench_output_entries.inc CONTENT "${output_entries}")
add_executable(bench_continuous_output bench_continuous_output.cpp)
target_include_directories(bench_continuous_output PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/output_list)
target_link_libraries(bench_continuous_output PRIVATE ${output_integrators} irkgen_reference)

# esdirk4 against ARKODE's ARKStep with the same table (bench_arkode.cpp):
# the crane and the chain of 4 masses over 0.1 s in 10 steps.
set(arkode_integrators "")
foreach(model crane chain)
  foreach(sens none ift-r)
    string(REPLACE "-" "" tag ${sens})
    set(name arkode_${model}_esdirk4_${tag})
    irkgen_generate(${name} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD esdirk4 STEPS 10 SENS ${sens})
    target_compile_options(${name} PRIVATE ${bench_cflags})
    list(APPEND arkode_integrators ${name})
  endforeach()
  # ... and IFT-R with the embedded pair's error estimate.
  irkgen_generate(arkode_${model}_esdirk4_estimate MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD esdirk4
                  STEPS 10 ERROR_ESTIMATE)
  target_compile_options(arkode_${model}_esdirk4_estimate PRIVATE ${bench_cflags})
  list(APPEND arkode_integrators arkode_${model}_esdirk4_estimate)
endforeach()
add_executable(bench_arkode bench_arkode.cpp)
target_link_libraries(bench_arkode PRIVATE ${arkode_integrators} irkgen_reference)

# The discrete adjoint against IFT-R (bench_adjoint.cpp): gl4 over 0.1 s in
# 10 steps on the crane and the chains of 4 and 6 masses, and on the crane
# with its load group at 10 and 100 points.
set(adjoint_integrators "")
foreach(name crane chain chain6 crane10 crane100)
  set(model ${name})
  set(consts "")
  if(name STREQUAL "chain6")
    set(model chain)
    set(consts CONST N=6)
  elseif(name MATCHES "^crane([0-9]+)$")  # with the load group at that many points
    set(model crane)
    set(consts OUTPUT load:${CMAKE_MATCH_1})
  endif()
  foreach(sens ift-r adjoint)
    string(REPLACE "-" "" tag ${sens})
    set(target adjoint_${name}_gl4_${tag})
    irkgen_generate(${target} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD gl4 STEPS 10 SENS ${sens}
                    ${consts})
    target_compile_options(${target} PRIVATE ${bench_cflags})
    list(APPEND adjoint_integrators ${target})
  endforeach()
endforeach()
add_executable(bench_adjoint bench_adjoint.cpp)
target_link_libraries(bench_adjoint PRIVATE ${adjoint_integrators} irkgen_reference)
# --hessian next to them (bench_hessian.cpp): the crane and the chain of 4.
set(hessian_integrators adjoint_crane_gl4_iftr adjoint_crane_gl4_adjoint adjoint_chain_gl4_iftr
    adjoint_chain_gl4_adjoint)
foreach(model crane chain)
  irkgen_generate(hessian_${model}_gl4 MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD gl4 STEPS 10
                  SENS adjoint HESSIAN)
  target_compile_options(hessian_${model}_gl4 PRIVATE ${bench_cflags})
  list(APPEND hessian_integrators hessian_${model}_gl4)
endforeach()
add_executable(bench_hessian bench_hessian.cpp)
target_link_libraries(bench_hessian PRIVATE ${hessian_integrators} irkgen_reference)

# Code size and Cortex-M compile time against the unknowns per step
# (docs/GENERATED_CODE.md, "Size limits").
find_program(IRKGEN_ARM_GCC_PATH arm-none-eabi-gcc)
find_program(IRKGEN_ARM_SIZE_PATH arm-none-eabi-size)
if(IRKGEN_ARM_GCC_PATH AND IRKGEN_ARM_SIZE_PATH)
  include(${PROJECT_SOURCE_DIR}/boards/mps2-an386/board.cmake)
  string(REPLACE ";" " " arm_flags "${IRKGEN_BOARD_CPU_FLAGS}")
  add_executable(bench_code_size bench_code_size.cpp)
  target_link_libraries(bench_code_size PRIVATE irkgen_core)
  target_include_directories(bench_code_size PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_code_size PRIVATE IRKGEN_ARM_GCC="${IRKGEN_ARM_GCC_PATH}"
                             IRKGEN_ARM_SIZE="${IRKGEN_ARM_SIZE_PATH}" IRKGEN_ARM_FLAGS="${arm_flags}")
endif()

# Every program above: cmake --build build --target benchmarks.
set(bench_programs main_job bench_crane reference_crane reference_vanderpol bench_dae bench_continuous_output bench_arkode
    bench_adjoint bench_hessian)
foreach(model vanderpol crane powerkite pendulum kite_dae)
  list(APPEND bench_programs sundials_sweep_${model})
endforeach()
if(TARGET bench_code_size)
  list(APPEND bench_programs bench_code_size)
endif()
add_custom_target(benchmarks DEPENDS ${bench_programs})
