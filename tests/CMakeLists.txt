# Native tests: unit tests of the generator's stages, accuracy of the
# generated integrators against CVODES, and the generated-code contract.
include(GoogleTest)

set(IRKGEN_MODELS "${PROJECT_SOURCE_DIR}/models")
set(IRKGEN_TEST_MODELS "${CMAKE_CURRENT_SOURCE_DIR}/models")
set(IRKGEN_CATALOG "")

# irkgen_test_integrator(<name> MODEL <path> [irkgen_generate options]):
# generates the integrator and adds its catalog entry (tests/support). The
# name encodes the configuration, so a name already generated is reused.
function(irkgen_test_integrator name)
  if(TARGET ${name})
    return()
  endif()
  cmake_parse_arguments(T "" "MODEL;METHOD;STEPS;PRECISION" "OUTPUT" ${ARGN})
  irkgen_generate(${name} ${ARGN})
  # -O0: the numbers do not depend on the optimisation level (the status
  # matrix compares -O2 with -O3 and -Os bit for bit; x86-64 has no fused
  # multiply-add without -mfma), unrolled integrators compile three times
  # faster than at -O1, and the accuracy tests still run in seconds.
  # Optimised code is tested by the status matrix, the compile matrix, the
  # fuzzers' harnesses, QEMU and the benchmarks.
  target_compile_options(${name} PRIVATE -O0)
  set(PREFIX "${name}_")
  string(TOUPPER "${PREFIX}" MACRO)
  # The catalog reaches one output group.
  list(LENGTH T_OUTPUT groups)
  if(groups GREATER 1)
    message(FATAL_ERROR "irkgen_test_integrator(${name}): at most one OUTPUT group")
  endif()
  set(OUTPUT_GROUP "")
  set(OUTPUT_POINTS 0)
  set(OUTPUT_NY 0)
  set(OUTPUT_ARGUMENTS "")
  set(OUTPUT_FUNCTION "constexpr auto output = nullptr;")
  foreach(spec ${T_OUTPUT})
    string(REGEX REPLACE ":.*" "" group "${spec}")
    set(OUTPUT_ARGUMENTS ", ry.data(), rdy.data()")
    set(OUTPUT_GROUP ${group})
    set(OUTPUT_POINTS ${MACRO}${group}_POINTS)
    set(OUTPUT_NY ${MACRO}${group}_NY)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/support/output_function.cpp.in
                   ${CMAKE_CURRENT_BINARY_DIR}/adapters/${name}_output.inc @ONLY)
    set(OUTPUT_FUNCTION "#include \"${CMAKE_CURRENT_BINARY_DIR}/adapters/${name}_output.inc\"")
  endforeach()
  set(NAME ${name})
  set(METHOD ${T_METHOD})
  set(STEPS ${T_STEPS})
  get_filename_component(MODEL_STEM "${T_MODEL}" NAME_WE)
  if(T_PRECISION STREQUAL "single")
    set(SINGLE 1)
  else()
    set(SINGLE 0)
  endif()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/support/adapter.cpp.in
                 ${CMAKE_CURRENT_BINARY_DIR}/adapters/${name}.cpp @ONLY)
  set_property(GLOBAL APPEND PROPERTY IRKGEN_CATALOG ${name})
endfunction()

# The file of a model: models/<model>.irk, else tests/models/<model>.irk.
function(irkgen_model_file model out)
  set(file ${IRKGEN_MODELS}/${model}.irk)
  if(NOT EXISTS ${file})
    set(file ${IRKGEN_TEST_MODELS}/${model}.irk)
  endif()
  set(${out} ${file} PARENT_SCOPE)
endfunction()

# The fields of a "a:b:c" spec into the variables named after it.
function(irkgen_spec_fields spec)
  string(REPLACE ":" ";" fields "${spec}")
  set(i 0)
  foreach(var ${ARGN})
    list(GET fields ${i} value)
    set(${var} ${value} PARENT_SCOPE)
    math(EXPR i "${i} + 1")
  endforeach()
endfunction()

# Convergence orders: every method on the smooth problem over T = 1, at three
# step counts chosen so the errors stay well above the reference's accuracy.
# Newton iterations are raised so the orders are those of the methods.
foreach(spec erk1:40:80:160 erk2:20:40:80 erk3:10:20:40 erk4:8:16:32
             gl2:16:32:64 gl4:4:8:16 gl6:2:4:8 gl8:2:4:8
             radau1:40:80:160 radau3:8:16:32 radau5:3:6:12
             sdirk2:16:32:64 esdirk3:8:16:32 esdirk4:4:8:16)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 method)
  list(SUBLIST spec 1 -1 counts)
  foreach(n ${counts})
    irkgen_test_integrator(smooth_${method}_n${n} MODEL ${IRKGEN_TEST_MODELS}/smooth.irk
                           METHOD ${method} STEPS ${n} HORIZON 1 NEWTON 8 NEWTON_INIT 4)
  endforeach()
endforeach()

# Thesis Tables 6.3 (Van der Pol) and 6.4 (crane): the step counts of every
# accuracy row, with the thesis's standard parameters (the generator's
# defaults: 2 Newton iterations, 1 extra in the first step, extrapolation).
set(table_vanderpol erk4:11:12:13:14:19 gl2:4:6:7:8:11:35 gl4:3:4:5:6:8 gl6:2:4:5:8)
set(table_crane erk4:4:6:8:11:20:35 gl2:4:10:30:90:280:900 gl4:2:3:4:7:12:22 gl6:2:3:4:5:7)
foreach(model vanderpol crane)
  foreach(spec ${table_${model}})
    string(REPLACE ":" ";" spec "${spec}")
    list(GET spec 0 method)
    list(SUBLIST spec 1 -1 counts)
    foreach(n ${counts})
      irkgen_test_integrator(${model}_${method}_n${n} MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method} STEPS ${n})
    endforeach()
  endforeach()
endforeach()

# Two deviations from the thesis's step counts (see test_thesis_tables.cpp).
irkgen_test_integrator(crane_erk4_n12 MODEL ${IRKGEN_MODELS}/crane.irk METHOD erk4 STEPS 12)

# Sensitivities against finite differences: IFT-R differentiates the
# converged collocation equations (thesis 3.1), so these integrators iterate
# Newton to convergence (the explicit ones ignore the option).
foreach(spec crane:erk4:5:0.1 crane:gl4:5:0.1 crane:radau5:5:0.1 vanderpol:radau3:10:0.1
             smooth:gl4:6:1 smooth:erk3:20:1 powerkite:gl4:2:1
             crane:esdirk4:5:0.1 vanderpol:esdirk3:10:0.1 smooth:sdirk2:6:1)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 n)
  list(GET spec 3 horizon)
  set(file ${IRKGEN_MODELS}/${model}.irk)
  if(model STREQUAL "smooth")
    set(file ${IRKGEN_TEST_MODELS}/smooth.irk)
  endif()
  irkgen_test_integrator(${model}_${method}_n${n}_newton6 MODEL ${file} METHOD ${method} STEPS ${n}
                         HORIZON ${horizon} NEWTON 6)
endforeach()
irkgen_test_integrator(smooth_gl6_n6_warm_newton6 MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD gl6 STEPS 6
                       HORIZON 1 INIT warm NEWTON 6)
# The first step from the explicit rows' right-hand side (--first-guess rhs),
# with the configurations of crane_gl4_n5_newton6 and kite_dae_gl4_n20_newton6,
# and the kite's one-step call at the default iterations, from each first guess.
irkgen_test_integrator(crane_gl4_n5_rhs_newton6 MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5 HORIZON 0.1
                       NEWTON 6 FIRST_GUESS rhs)
irkgen_test_integrator(kite_dae_gl4_n20_rhs_newton6 MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl4 STEPS 20 HORIZON 1
                       NEWTON 6 NEWTON_INIT 3 FIRST_GUESS rhs)
irkgen_test_integrator(kite_dae_gl4_n1 MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl4 STEPS 1 HORIZON 0.1)
irkgen_test_integrator(kite_dae_gl4_n1_rhs MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl4 STEPS 1 HORIZON 0.1
                       FIRST_GUESS rhs)
# The other sensitivity schemes (thesis chapter 3) on an ODE and a DAE, with
# the configurations above; and IFT and IND-AD with the default iterations,
# where IND-AD has not converged to IFT yet.
foreach(scheme ift ind-ad fd)
  string(REPLACE "-" "_" suffix ${scheme})
  irkgen_test_integrator(crane_gl4_n5_newton6_${suffix} MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5
                         HORIZON 0.1 NEWTON 6 SENS ${scheme})
  irkgen_test_integrator(pendulum_radau5_n5_newton6_${suffix} MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5
                         STEPS 5 HORIZON 1 NEWTON 6 NEWTON_INIT 3 SENS ${scheme})
endforeach()
# A DIRK's Newton matrix with one Jacobian and one factorisation per step
# (--sens ind-ad, fd and none): the schemes against central differences, and
# none against IFT-R's states.
foreach(scheme ind-ad fd none)
  string(REPLACE "-" "_" suffix ${scheme})
  irkgen_test_integrator(crane_esdirk4_n5_newton6_${suffix} MODEL ${IRKGEN_MODELS}/crane.irk METHOD esdirk4 STEPS 5
                         HORIZON 0.1 NEWTON 6 SENS ${scheme})
  irkgen_test_integrator(pendulum_esdirk4_n5_newton6_${suffix} MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD esdirk4
                         STEPS 5 HORIZON 1 NEWTON 6 NEWTON_INIT 3 SENS ${scheme})
endforeach()
# The discrete adjoint (--sens adjoint) against the forward sensitivities of
# the same forward pass (test_adjoint.cpp): IFT-R's, whose Newton iterations
# and factorisations at the converged stages the adjoint's forward pass
# repeats, and the explicit methods' exact variational equations. Every
# method on the crane; gl4 on the other ODEs, esdirk4 on the chain (its
# eliminated rows in one-stage blocks) and erk4 on the constant-Jacobian
# model, where no stage Jacobian is evaluated.
set(IRKGEN_EVERY_METHOD erk1 erk2 erk3 erk4 gl2 gl4 gl6 gl8 radau1 radau3 radau5 sdirk2 esdirk3 esdirk4)
foreach(model crane vanderpol powerkite chain quadrotor constant_linear)
  irkgen_model_file(${model} file)
  set(methods gl4)
  if(model STREQUAL "crane")
    set(methods ${IRKGEN_EVERY_METHOD})
  elseif(model STREQUAL "chain")
    set(methods gl4 esdirk4)
  elseif(model STREQUAL "constant_linear")
    set(methods gl4 erk4)
  endif()
  foreach(method ${methods})
    set(base ${model}_${method}_n5_newton6)
    irkgen_test_integrator(${base}_adjoint MODEL ${file} METHOD ${method} STEPS 5 HORIZON 0.1 NEWTON 6 SENS adjoint)
    irkgen_test_integrator(${base} MODEL ${file} METHOD ${method} STEPS 5 HORIZON 0.1 NEWTON 6)
  endforeach()
endforeach()
# DAEs: stiffly accurate methods (z(T) the last stage's) and Gauss methods
# (z(T) from the end-point correction), and models in DAE form without
# algebraic states, with the DAE tests' iterations.
foreach(spec pendulum:radau5 pendulum:esdirk4 pendulum:gl4 mass_matrix:radau3 mass_matrix:gl2 fully_implicit:gl4
             fully_implicit:radau5)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  irkgen_model_file(${model} file)
  foreach(sens ift-r adjoint)
    set(name ${model}_${method}_n5_newton6)
    if(sens STREQUAL "adjoint")
      set(name ${name}_adjoint)
    endif()
    irkgen_test_integrator(${name} MODEL ${file} METHOD ${method} STEPS 5 HORIZON 1 NEWTON 6 NEWTON_INIT 3
                           SENS ${sens})
  endforeach()
endforeach()
# Householder QR: the sweep's solves with R^T and Q (blocks of one unknown,
# eliminated rows, a DAE).
foreach(spec crane:gl4:0.1:1 chain:radau5:0.1:1 pendulum:radau5:1:3)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 horizon)
  list(GET spec 3 init)
  foreach(sens ift-r adjoint)
    set(name ${model}_${method}_n5_qr_newton6)
    if(sens STREQUAL "adjoint")
      set(name ${name}_adjoint)
    endif()
    irkgen_test_integrator(${name} MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method} STEPS 5 HORIZON ${horizon}
                           NEWTON 6 NEWTON_INIT ${init} SENS ${sens} LINEAR_SOLVER qr)
  endforeach()
endforeach()
# With --error-estimate (esdirk4's embedded pair) the adjoint is as without
# (the estimate differentiates nothing).
foreach(method esdirk4)
  foreach(sens ift-r adjoint)
    set(name crane_${method}_n5_estimate_newton6)
    if(sens STREQUAL "adjoint")
      set(name ${name}_adjoint)
    endif()
    irkgen_test_integrator(${name} MODEL ${IRKGEN_MODELS}/crane.irk METHOD ${method} STEPS 5 HORIZON 0.1 NEWTON 6
                           SENS ${sens} ERROR_ESTIMATE)
  endforeach()
endforeach()
# Output groups' seeds: the crane's load inside steps, the pendulum's
# position inside steps and at their ends.
foreach(spec crane:gl4:load:7:0.1:1 pendulum:radau5:position:8:1:3 pendulum:gl4:position:8:1:3)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 group)
  list(GET spec 3 points)
  list(GET spec 4 horizon)
  list(GET spec 5 init)
  foreach(sens ift-r adjoint)
    set(name ${model}_${method}_n5_${group}_newton6)
    if(sens STREQUAL "adjoint")
      set(name ${name}_adjoint)
    endif()
    irkgen_test_integrator(${name} MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method} STEPS 5 HORIZON ${horizon}
                           NEWTON 6 NEWTON_INIT ${init} SENS ${sens} OUTPUT ${group}:${points})
  endforeach()
endforeach()
# --hessian next to the same forward partners (test_hessian.cpp): against
# central differences of their sensitivities. The crane with a method of
# each family (erk4 differentiated stage by stage), the ODEs whose second derivatives read u (quadrotor,
# powerkite) or couple many states (chain), a model without any (the
# constant Jacobian's), DAEs (z(T) = Z_s, and Gauss methods' end-point
# correction), implicit equations (second derivatives in der(x)) and QR.
foreach(spec crane:erk4:0.1:1 crane:gl2:0.1:1 crane:gl4:0.1:1 crane:radau5:0.1:1 crane:sdirk2:0.1:1
             crane:esdirk4:0.1:1 chain:gl4:0.1:1 quadrotor:gl4:0.1:1 powerkite:gl4:0.1:1 constant_linear:gl4:0.1:1
             pendulum:radau5:1:3 pendulum:esdirk4:1:3 pendulum:gl4:1:3 mass_matrix:radau3:1:3
             mass_matrix:gl2:1:3 fully_implicit:radau5:1:3)
  irkgen_spec_fields(${spec} model method horizon init)
  irkgen_model_file(${model} file)
  irkgen_test_integrator(${model}_${method}_n5_newton6_hessian MODEL ${file} METHOD ${method} STEPS 5
                         HORIZON ${horizon} NEWTON 6 NEWTON_INIT ${init} SENS adjoint HESSIAN)
endforeach()
# ... and output groups' seeds: the crane's load inside steps, the pendulum's
# position inside steps and at their ends.
foreach(spec crane:gl4:load:7:0.1:1 pendulum:radau5:position:8:1:3)
  irkgen_spec_fields(${spec} model method group points horizon init)
  irkgen_test_integrator(${model}_${method}_n5_${group}_newton6_hessian MODEL ${IRKGEN_MODELS}/${model}.irk
                         METHOD ${method} STEPS 5 HORIZON ${horizon} NEWTON 6 NEWTON_INIT ${init} SENS adjoint HESSIAN
                         OUTPUT ${group}:${points})
endforeach()
irkgen_test_integrator(crane_gl4_n5_qr_newton6_hessian MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5
                       HORIZON 0.1 NEWTON 6 LINEAR_SOLVER qr SENS ift-r HESSIAN)
irkgen_test_integrator(crane_gl4_n5_newton6_hessian_single MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5
                       HORIZON 0.1 NEWTON 6 SENS adjoint HESSIAN PRECISION single)
# Single precision next to the double adjoints above.
foreach(spec crane:gl4 crane:erk4 pendulum:radau5)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  set(horizon 0.1)
  set(init 1)
  if(model STREQUAL "pendulum")
    set(horizon 1)
    set(init 3)
  endif()
  irkgen_test_integrator(${model}_${method}_n5_newton6_adjoint_single MODEL ${IRKGEN_MODELS}/${model}.irk
                         METHOD ${method} STEPS 5 HORIZON ${horizon} NEWTON 6 NEWTON_INIT ${init} SENS adjoint
                         PRECISION single)
endforeach()
# ... and against CVODES' adjoint module over 1 s at three step counts, Newton
# iterated to convergence: the discrete adjoint converges at the method's order
# (esdirk4 from 16 steps on: below, the crane's fast actuator modes cut its
# sensitivities' order to about its stage order 2, forward as well).
foreach(spec crane:gl4:4 crane:esdirk4:16 chain:gl4:4 chain:radau3:4)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 first)
  math(EXPR second "2 * ${first}")
  math(EXPR third "4 * ${first}")
  foreach(n ${first} ${second} ${third})
    irkgen_test_integrator(${model}_${method}_n${n}_h1_adjoint MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method}
                           STEPS ${n} HORIZON 1 NEWTON 6 NEWTON_INIT 3 SENS adjoint)
  endforeach()
endforeach()
# Householder QR (--linear-solver qr) next to the LU integrators above.
irkgen_test_integrator(crane_gl4_n5_newton6_qr MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5 HORIZON 0.1
                       NEWTON 6 LINEAR_SOLVER qr)
irkgen_test_integrator(pendulum_radau5_n5_newton6_qr MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5 STEPS 5
                       HORIZON 1 NEWTON 6 NEWTON_INIT 3 LINEAR_SOLVER qr)
foreach(scheme ift ind-ad)
  string(REPLACE "-" "_" suffix ${scheme})
  irkgen_test_integrator(crane_gl4_n5_${suffix} MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 5 HORIZON 0.1
                         SENS ${scheme})
endforeach()
# Against CVODES forward sensitivities, with the default Newton iterations.
irkgen_test_integrator(crane_gl4_n100 MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 100)
# Single precision and --sens none next to the same double integrator.
irkgen_test_integrator(crane_gl4_n4_single MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4 PRECISION single)
foreach(precision single double)
  irkgen_test_integrator(crane_esdirk4_n4_${precision} MODEL ${IRKGEN_MODELS}/crane.irk METHOD esdirk4 STEPS 4
                         PRECISION ${precision})
endforeach()
irkgen_test_integrator(crane_gl4_n4_nosens MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4 SENS none)
irkgen_test_integrator(crane_gl4_n4 MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4)
irkgen_test_integrator(crane_erk4_n5 MODEL ${IRKGEN_MODELS}/crane.irk METHOD erk4 STEPS 5)
irkgen_test_integrator(linear_gl2_n1 MODEL ${IRKGEN_TEST_MODELS}/linear.irk METHOD gl2 STEPS 1)
irkgen_test_integrator(coupled_linear_gl2_n1 MODEL ${IRKGEN_TEST_MODELS}/coupled_linear.irk METHOD gl2 STEPS 1)
irkgen_test_integrator(coupled_linear_gl2_n1_qr MODEL ${IRKGEN_TEST_MODELS}/coupled_linear.irk METHOD gl2 STEPS 1
                       LINEAR_SOLVER qr)
foreach(n 2 4 8)
  irkgen_test_integrator(powerkite_gl4_n${n} MODEL ${IRKGEN_MODELS}/powerkite.irk METHOD gl4 STEPS ${n} HORIZON 1)
endforeach()

# The chain of masses from models/chain.irk (arrays and loops) and written
# out as scalars: bit-identical results; the order against CVODES, Newton
# iterated to convergence.
irkgen_test_integrator(chain_gl4_n4 MODEL ${IRKGEN_MODELS}/chain.irk METHOD gl4 STEPS 4)
irkgen_test_integrator(chain4_scalar_gl4_n4 MODEL ${IRKGEN_TEST_MODELS}/chain4_scalar.irk METHOD gl4 STEPS 4)
foreach(n 4 8 16)
  irkgen_test_integrator(chain_gl4_n${n}_newton6 MODEL ${IRKGEN_MODELS}/chain.irk METHOD gl4 STEPS ${n} NEWTON 6
                         NEWTON_INIT 3)
endforeach()

# --structure eliminate (the default) against none: the same linear systems
# solved, eliminated rows or not, for every shipped model and implicit method
# with the default Newton iterations, so the states depend on every solve.
foreach(model crane vanderpol powerkite chain quadrotor pendulum kite_dae)
  foreach(method gl2 gl4 gl6 radau5)
    foreach(structure eliminate none)
      irkgen_test_integrator(${model}_${method}_n4_${structure} MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method}
                             STEPS 4 HORIZON 0.1 STRUCTURE ${structure})
    endforeach()
  endforeach()
endforeach()

# An odd number of directions in the sensitivities' loop, whose LU solves go
# in pairs: the last one is solved alone (tests/models/odd_chain.irk).
foreach(structure eliminate none)
  irkgen_test_integrator(odd_chain_gl4_n4_${structure} MODEL ${IRKGEN_TEST_MODELS}/odd_chain.irk METHOD gl4 STEPS 4
                         HORIZON 0.1 STRUCTURE ${structure})
endforeach()
irkgen_test_integrator(odd_chain_gl4_n4_newton6 MODEL ${IRKGEN_TEST_MODELS}/odd_chain.irk METHOD gl4 STEPS 4
                       HORIZON 0.1 NEWTON 6)

# DAEs (thesis chapter 4). Orders on the pendulum, Newton iterated to
# convergence, at step counts in each method's asymptotic range.
foreach(spec gl2:8:16:32 gl4:2:4:8 gl6:2:4:8 gl8:2:4:8 radau1:16:32:64 radau3:4:8:16 radau5:2:4:8
             sdirk2:16:32:64 esdirk3:8:16:32 esdirk4:4:8:16)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 method)
  list(SUBLIST spec 1 -1 counts)
  foreach(n ${counts})
    irkgen_test_integrator(pendulum_${method}_n${n}_converged MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD ${method}
                           STEPS ${n} HORIZON 1 NEWTON 8 NEWTON_INIT 4)
  endforeach()
endforeach()
# Against IDAS and central differences, Newton iterated to convergence (six
# per step; the first step's three extra ones, each with a fresh Newton
# matrix, start the fully implicit model's der(x) from 0). The kite turns
# fast: its finite-difference runs take 20 steps.
foreach(spec pendulum:gl4:50:5 pendulum:gl6:10:5 pendulum:radau5:50:5 mass_matrix:gl4:20:5 mass_matrix:radau3:40:5
             fully_implicit:gl4:20:5 fully_implicit:radau5:20:5 kite_dae:gl4:100:20 kite_dae:radau5:100:20
             pendulum:esdirk4:50:5 kite_dae:esdirk4:100:20)
  irkgen_spec_fields(${spec} model method n n_fd)
  irkgen_model_file(${model} file)
  foreach(steps ${n} ${n_fd})
    irkgen_test_integrator(${model}_${method}_n${steps}_newton6 MODEL ${file} METHOD ${method} STEPS ${steps}
                           HORIZON 1 NEWTON 6 NEWTON_INIT 3)
  endforeach()
endforeach()
irkgen_test_integrator(kite_dae_gl4_n100 MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl4 STEPS 100 HORIZON 1)
# Newton robustness (docs/ROBUSTNESS.md, test_models.cpp). Robertson's
# kinetics: the first step crosses the fast initial layer from K = 0 and
# converges only in its recovery. The crane over 1 s in 4 gl4 steps: steps
# recovered, sensitivities still those of the converged stages. The crane
# with the Richardson error estimate at 4, 16 and 32 steps.
set(IRKGEN_STIFF_MODELS "${PROJECT_SOURCE_DIR}/bench/stiff")
irkgen_test_integrator(rober_radau5_n512 MODEL ${IRKGEN_STIFF_MODELS}/rober.irk METHOD radau5 STEPS 512 HORIZON 40
                       SENS none)
irkgen_test_integrator(rober_radau5_n512_norecover MODEL ${IRKGEN_STIFF_MODELS}/rober.irk METHOD radau5 STEPS 512
                       HORIZON 40 SENS none NEWTON_RECOVER 0)
irkgen_test_integrator(rober_radau5_n512_single MODEL ${IRKGEN_STIFF_MODELS}/rober.irk METHOD radau5 STEPS 512
                       HORIZON 40 SENS none PRECISION single)
# esdirk4's stiff accuracy against the published Robertson and HIRES solutions.
# Robertson's first step from K = 0 does not cross the initial layer in the
# default recoveries; one more first-step iteration does, as for radau5
# (docs/ROBUSTNESS.md).
irkgen_test_integrator(rober_esdirk4_n2048 MODEL ${IRKGEN_STIFF_MODELS}/rober.irk METHOD esdirk4 STEPS 2048
                       HORIZON 40 SENS none NEWTON_INIT 2)
irkgen_test_integrator(hires_esdirk4_n1024 MODEL ${IRKGEN_STIFF_MODELS}/hires.irk METHOD esdirk4 STEPS 1024
                       HORIZON 321.8122 SENS none)
# The stage guesses of a DIRK step: at the default Newton tolerance the
# pendulum at 13 steps (where esdirk4 reaches 1e-6) against tight iterations.
irkgen_test_integrator(pendulum_esdirk4_n13_h1 MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD esdirk4 STEPS 13 HORIZON 1)
irkgen_test_integrator(pendulum_esdirk4_n13_h1_tight MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD esdirk4 STEPS 13
                       HORIZON 1 NEWTON 6 NEWTON_TOL 1e-12)
irkgen_test_integrator(crane_gl4_n4_h1 MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4 HORIZON 1)
irkgen_test_integrator(crane_gl4_n4_h1_tight MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4 HORIZON 1
                       NEWTON 8 NEWTON_TOL 1e-13)
irkgen_test_integrator(kite_dae_gl6_n4_h1 MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl6 STEPS 4 HORIZON 1)
# --worst-path: every step takes all its recoveries, a DAE all its consistency
# iterations; the results are those of converged iterations.
irkgen_test_integrator(crane_gl4_n4_h1_worst MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS 4 HORIZON 1 WORST_PATH)
irkgen_test_integrator(pendulum_radau5_n10_worst MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5 STEPS 10 HORIZON 1
                       WORST_PATH)
foreach(n 4 16 32)
  irkgen_test_integrator(crane_gl4_n${n}_h1_estimate MODEL ${IRKGEN_MODELS}/crane.irk METHOD gl4 STEPS ${n} HORIZON 1
                         ERROR_ESTIMATE)
endforeach()
irkgen_test_integrator(pendulum_radau5_n4_estimate MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5 STEPS 4
                       HORIZON 1 ERROR_ESTIMATE)
irkgen_test_integrator(pendulum_radau5_n64 MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5 STEPS 64 HORIZON 1
                       NEWTON 8)
irkgen_test_integrator(crane_erk4_n64_h1_estimate MODEL ${IRKGEN_MODELS}/crane.irk METHOD erk4 STEPS 64 HORIZON 1
                       ERROR_ESTIMATE)
# esdirk4's embedded pair instead of the companion, and the same integrator without it.
foreach(n 16 32 64)
  irkgen_test_integrator(crane_esdirk4_n${n}_h1_estimate MODEL ${IRKGEN_MODELS}/crane.irk METHOD esdirk4 STEPS ${n}
                         HORIZON 1 ERROR_ESTIMATE)
endforeach()
irkgen_test_integrator(crane_esdirk4_n16_h1 MODEL ${IRKGEN_MODELS}/crane.irk METHOD esdirk4 STEPS 16 HORIZON 1)
# Steps too large for two Newton iterations: STATUS_NEWTON (test_models.cpp).
irkgen_test_integrator(kite_dae_gl4_n2 MODEL ${IRKGEN_MODELS}/kite_dae.irk METHOD gl4 STEPS 2 HORIZON 1)
irkgen_test_integrator(vanderpol_gl4_n50_h5 MODEL ${IRKGEN_MODELS}/vanderpol.irk METHOD gl4 STEPS 50 HORIZON 5)
irkgen_test_integrator(vanderpol_gl4_n1000_h5 MODEL ${IRKGEN_MODELS}/vanderpol.irk METHOD gl4 STEPS 1000 HORIZON 5)
irkgen_test_integrator(pendulum_gl4_n50 MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD gl4 STEPS 50 HORIZON 1)
irkgen_test_integrator(pendulum_radau5_n10_newton8 MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD radau5 STEPS 10
                       HORIZON 1 NEWTON 8)
irkgen_test_integrator(pendulum_gl4_n10 MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD gl4 STEPS 10 HORIZON 1)
irkgen_test_integrator(pendulum_gl4_n10_single MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD gl4 STEPS 10 HORIZON 1
                       PRECISION single)
irkgen_test_integrator(pendulum_gl4_n10_nosens MODEL ${IRKGEN_MODELS}/pendulum.irk METHOD gl4 STEPS 10 HORIZON 1
                       SENS none)
irkgen_test_integrator(no_consistent_z_gl2_n1 MODEL ${IRKGEN_TEST_MODELS}/no_consistent_z.irk METHOD gl2 STEPS 1)

# Continuous output (thesis chapter 5). Local order: one step of h = 0.1,
# 0.05, 0.025 from the exact initial value, points at h/3 and 2h/3 (no
# method's node). Global order: N steps over T = 1 with 3N points, so two of
# every three points lie inside a step (not at its midpoint, where Gauss
# methods with an even number of stages superconverge). Newton iterated to
# convergence.
set(methods gl2 gl4 gl6 gl8 radau1 radau3 radau5 sdirk2 esdirk3 esdirk4)
foreach(method ${methods})
  foreach(h 0.1 0.05 0.025)
    string(REPLACE "." "" tag "${h}")
    irkgen_test_integrator(smooth_${method}_h${tag}_dense MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD ${method}
                           STEPS 1 HORIZON ${h} NEWTON 8 NEWTON_INIT 4 OUTPUT solution:3)
  endforeach()
endforeach()
foreach(spec gl2:16:32:64 gl4:4:8:16 gl6:2:4:8 gl8:2:4:8 radau1:40:80:160 radau3:8:16:32 radau5:3:6:12
             sdirk2:16:32:64 esdirk3:8:16:32 esdirk4:4:8:16)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 method)
  list(SUBLIST spec 1 -1 counts)
  foreach(n ${counts})
    math(EXPR points "3 * ${n}")
    irkgen_test_integrator(smooth_${method}_n${n}_dense MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD ${method}
                           STEPS ${n} HORIZON 1 NEWTON 8 NEWTON_INIT 4 OUTPUT solution:${points})
  endforeach()
endforeach()
# Grid edge cases: one point; given times inside, at step boundaries and at
# T; a group that is NaN.
irkgen_test_integrator(smooth_gl4_n4_one_point MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD gl4 STEPS 4 HORIZON 1
                       OUTPUT solution:1)
irkgen_test_integrator(smooth_gl4_n4_times MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD gl4 STEPS 4 HORIZON 1
                       OUTPUT solution:0.1,0.25,0.5,0.8,1)
irkgen_test_integrator(smooth_gl4_n4_nan MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD gl4 STEPS 4 HORIZON 1
                       OUTPUT bad:4)
# 100-point grids against CVODES and IDAS: the crane over the thesis's 0.1 s
# in 10 steps, the DAEs over 1 s in 20, Newton iterated to convergence. The
# derivatives are checked on the smooth model in 40 steps (der(x) is one order
# lower): the crane's der(omega) follows the 12.8 ms trolley transient, which
# a degree-1 polynomial (gl4's der(x)) over 10 ms steps misses by 5%.
irkgen_test_integrator(smooth_gl4_n40_rate100 MODEL ${IRKGEN_TEST_MODELS}/smooth.irk METHOD gl4 STEPS 40 HORIZON 1
                       NEWTON 6 NEWTON_INIT 3 OUTPUT rate:100)
foreach(spec crane:gl4:load:10:0.1 crane:radau5:load:10:0.1 pendulum:gl4:forces:20:1
             pendulum:radau5:forces:20:1 pendulum:gl4:position:20:1 kite_dae:gl4:position:20:1
             crane:esdirk4:load:10:0.1 pendulum:esdirk4:forces:20:1)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 group)
  list(GET spec 3 n)
  list(GET spec 4 horizon)
  irkgen_test_integrator(${model}_${method}_n${n}_${group}100 MODEL ${IRKGEN_MODELS}/${model}.irk METHOD ${method}
                         STEPS ${n} HORIZON ${horizon} NEWTON 6 NEWTON_INIT 3 OUTPUT ${group}:100)
endforeach()
# Output sensitivities against central differences: more points than steps
# (7 in 5) and fewer (3 in 5; 7 in the kite's 20), Newton iterated to convergence.
foreach(spec crane:gl4:load:5:7 crane:radau5:rates:5:3 pendulum:gl4:forces:5:7 pendulum:radau5:forces:5:3
             pendulum:gl6:position:5:7 kite_dae:gl4:position:20:7 crane:esdirk4:load:5:7 pendulum:esdirk4:forces:5:3)
  string(REPLACE ":" ";" spec "${spec}")
  list(GET spec 0 model)
  list(GET spec 1 method)
  list(GET spec 2 group)
  list(GET spec 3 n)
  list(GET spec 4 points)
  irkgen_test_integrator(${model}_${method}_n${n}_${group}${points}_newton6 MODEL ${IRKGEN_MODELS}/${model}.irk
                         METHOD ${method} STEPS ${n} HORIZON 1 NEWTON 6 NEWTON_INIT 3 OUTPUT ${group}:${points})
endforeach()

# The catalog of everything generated above.
get_property(catalog GLOBAL PROPERTY IRKGEN_CATALOG)
set(catalog_text "")
set(adapters "")
set(libraries "")
# The adapters compile in translation units of 40 each: parsing
# the C++ headers once per unit instead of once per adapter saves about five
# CPU-minutes of the test build.
foreach(name ${catalog})
  string(APPEND catalog_text "IRKGEN_INTEGRATOR(${name})\n")
  list(APPEND libraries ${name})
endforeach()
list(LENGTH catalog count)
foreach(first RANGE 0 ${count} 40)
  if(first EQUAL count)
    break()
  endif()
  list(SUBLIST catalog ${first} 40 names)
  set(batch_text "")
  foreach(name ${names})
    string(APPEND batch_text "#include \"${CMAKE_CURRENT_BINARY_DIR}/adapters/${name}.cpp\"\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/catalog/adapters_${first}.cpp CONTENT "${batch_text}")
  list(APPEND adapters ${CMAKE_CURRENT_BINARY_DIR}/catalog/adapters_${first}.cpp)
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/catalog/catalog_list.inc CONTENT "${catalog_text}")
add_library(irkgen_test_catalog STATIC support/integrator_catalog.cpp ${adapters})
target_include_directories(irkgen_test_catalog PUBLIC support ${CMAKE_CURRENT_BINARY_DIR}/catalog)
target_link_libraries(irkgen_test_catalog PUBLIC irkgen_reference ${libraries})

function(irkgen_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS native)
endfunction()

irkgen_gtest(test_frontend unit/test_frontend.cpp unit/test_graph.cpp)
target_link_libraries(test_frontend PRIVATE irkgen_core)
target_compile_definitions(test_frontend PRIVATE IRKGEN_MODELS="${IRKGEN_MODELS}")

irkgen_gtest(test_methods unit/test_tableau.cpp unit/test_lu_plan.cpp unit/test_output_grid.cpp
             unit/test_size_limits.cpp unit/test_constant_check.cpp)
target_link_libraries(test_methods PRIVATE irkgen_core SUNDIALS::arkode)
target_include_directories(test_methods PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_methods PRIVATE IRKGEN_MODELS="${IRKGEN_MODELS}"
                                               IRKGEN_TEST_MODELS="${IRKGEN_TEST_MODELS}")

# The generated LU's pivoting against dense partial pivoting: factorisations
# of Newton-matrix patterns written by tests/support/emit_lu_cases.cpp.
add_executable(emit_lu_cases support/emit_lu_cases.cpp)
target_link_libraries(emit_lu_cases PRIVATE irkgen_core)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/lu_cases/lu_cases.c ${CMAKE_CURRENT_BINARY_DIR}/lu_cases/lu_cases.h
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/lu_cases
                   COMMAND emit_lu_cases ${CMAKE_CURRENT_BINARY_DIR}/lu_cases
                   DEPENDS emit_lu_cases VERBATIM)
add_library(irkgen_lu_cases STATIC ${CMAKE_CURRENT_BINARY_DIR}/lu_cases/lu_cases.c)
target_include_directories(irkgen_lu_cases PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/lu_cases)
target_compile_options(irkgen_lu_cases PRIVATE -std=c89 -pedantic -Wall -Wextra -Werror -O1)
irkgen_gtest(test_lu_growth unit/test_lu_growth.cpp)
target_link_libraries(test_lu_growth PRIVATE irkgen_lu_cases irkgen_core)

irkgen_gtest(test_accuracy accuracy/test_orders.cpp accuracy/test_thesis_tables.cpp
             accuracy/test_sensitivities.cpp accuracy/test_models.cpp accuracy/test_newton.cpp accuracy/test_dae.cpp
             accuracy/test_continuous_output.cpp accuracy/test_linear_solvers.cpp accuracy/test_structure.cpp
             accuracy/test_adjoint.cpp accuracy/test_hessian.cpp)
target_link_libraries(test_accuracy PRIVATE irkgen_test_catalog)

# The crane NMPC example (examples/nmpc_crane) built against the installed
# package: its QP solver's tests and the closed loop, natively in double and
# single precision; the native double trajectory is the reference of the
# firmware runs in qemu/.
add_test(NAME example.nmpc_crane.native
         COMMAND bash ${PROJECT_SOURCE_DIR}/examples/nmpc_crane/test.sh native ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/nmpc_crane)
set_tests_properties(example.nmpc_crane.native PROPERTIES LABELS "native;example" TIMEOUT 300
                     FIXTURES_SETUP nmpc_crane_native)
# The crane MHE example (examples/mhe_crane) likewise: its three estimators
# and the NMPC fed by it, natively in double and single precision; the
# native double outputs are the firmware runs' reference.
add_test(NAME example.mhe_crane.native
         COMMAND bash ${PROJECT_SOURCE_DIR}/examples/mhe_crane/test.sh native ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mhe_crane)
set_tests_properties(example.mhe_crane.native PROPERTIES LABELS "native;example" TIMEOUT 300
                     FIXTURES_SETUP mhe_crane_native)

add_subdirectory(contract)
add_subdirectory(fuzz)
add_subdirectory(qemu)
