# Benchmarks: programs that print figures (not tests).
# Generated code is compiled at -O2, the level the published comparisons use.
set(IRKGEN_BENCH_CFLAGS "-O2" CACHE STRING "Compiler flags for generated integrators in the benchmarks")
separate_arguments(bench_cflags UNIX_COMMAND "${IRKGEN_BENCH_CFLAGS}")

irkgen_generate(crane_main MODEL ${PROJECT_SOURCE_DIR}/models/crane.irk PREFIX crane_)
target_compile_options(crane_main PRIVATE ${bench_cflags})
add_executable(main_job main_job.cpp)
target_link_libraries(main_job PRIVATE crane_main irkgen_reference)

# Crane with gl2/gl4/gl6 at the step counts that reach 1e-3 and 1e-6
# (thesis Table 6.4; checked by tests/accuracy/test_thesis_tables.cpp).
set(bench_integrators "")
foreach(spec gl2:30 gl4:4 gl6:3 gl2:900 gl4:22 gl6:7)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 method)
  list(GET spec 1 n)
  irkgen_generate(bench_crane_${method}_n${n} MODEL ${PROJECT_SOURCE_DIR}/models/crane.irk METHOD ${method} STEPS ${n})
  target_compile_options(bench_crane_${method}_n${n} PRIVATE ${bench_cflags})
  list(APPEND bench_integrators bench_crane_${method}_n${n})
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
# gl2/gl4/gl6 at the step counts that reach each accuracy with the default
# iterations (found by bench_dae's own error column against IDAS).
set(bench_dae_integrators "")
foreach(spec pendulum:gl2:20 pendulum:gl4:3 pendulum:gl6:2 pendulum:gl2:640 pendulum:gl4:14 pendulum:gl6:8
             kite_dae:gl2:55 kite_dae:gl4:17 kite_dae:gl6:8 kite_dae:gl2:1700 kite_dae:gl4:75 kite_dae:gl6:27)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 n)
  set(name bench_${model}_${method}_n${n})
  irkgen_generate(${name} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.irk METHOD ${method} STEPS ${n} HORIZON 1)
  target_compile_options(${name} PRIVATE ${bench_cflags})
  list(APPEND bench_dae_integrators ${name})
endforeach()
add_executable(bench_dae bench_dae.cpp)
target_link_libraries(bench_dae PRIVATE ${bench_dae_integrators} irkgen_reference)

# Multi-rate measurements (thesis Table 6.9): the kite DAE's position at
# 1 kHz over 1 s by continuous output. Per method and state accuracy, the
# fewest steps (default iterations, IFT-R) whose max relative state error at T
# reaches it, at most 1000 (radau1 reaches 1e-3 nowhere below, gl2 not 1e-6):
# the bench prints the error it reaches. Found by bench/find_step_counts.py
# (--model models/kite_dae.irk ... -- --horizon 1). Per method 1000 steps
# without output give the reference cost.
set(output_rows radau1:1e-2:758 radau1:1e-3:1000
                gl2:1e-2:19 gl2:1e-3:53 gl2:1e-4:165 gl2:1e-5:522 gl2:1e-6:1000
                radau3:1e-2:10 radau3:1e-3:17 radau3:1e-4:32 radau3:1e-5:64 radau3:1e-6:135
                gl4:1e-2:11 gl4:1e-3:17 gl4:1e-4:26 gl4:1e-5:42 gl4:1e-6:66
                radau5:1e-2:7 radau5:1e-3:7 radau5:1e-4:11 radau5:1e-5:17 radau5:1e-6:26
                gl6:1e-2:7 gl6:1e-3:8 gl6:1e-4:12 gl6:1e-5:18 gl6:1e-6:28)
set(output_headers "")
set(output_entries "")
set(output_integrators "")
foreach(row ${output_rows})
  string(REPLACE ":" ";" row "${row}")
  list(GET row 0 method)
  list(GET row 1 accuracy)
  list(GET row 2 n)
  set(name bench_out_${method}_n${n})
  string(TOUPPER "${name}_" macro)
  if(NOT TARGET ${name})
    irkgen_generate(${name} MODEL ${PROJECT_SOURCE_DIR}/models/kite_dae.irk METHOD ${method} STEPS ${n} HORIZON 1
                    OUTPUT position:1000)
    target_compile_options(${name} PRIVATE ${bench_cflags})
    list(APPEND output_integrators ${name})
    string(APPEND output_headers "#include \"${name}_integrator.h\"\n")
  endif()
  string(APPEND output_entries "IRKGEN_OUTPUT_ENTRY(${name}_, ${macro}, \"${method}\", ${n}, ${accuracy}),\n")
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
endforeach()
add_executable(bench_arkode bench_arkode.cpp)
target_link_libraries(bench_arkode PRIVATE ${arkode_integrators} irkgen_reference)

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
set(bench_programs main_job bench_crane reference_crane reference_vanderpol bench_dae bench_continuous_output bench_arkode)
foreach(model vanderpol crane powerkite pendulum kite_dae)
  list(APPEND bench_programs sundials_sweep_${model})
endforeach()
if(TARGET bench_code_size)
  list(APPEND bench_programs bench_code_size)
endif()
add_custom_target(benchmarks DEPENDS ${bench_programs})
