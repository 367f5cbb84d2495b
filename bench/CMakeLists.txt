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
