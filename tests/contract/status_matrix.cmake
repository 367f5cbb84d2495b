# The status matrix (tests/contract/flag_matrix.py, target/status_matrix.c):
# its integrators and the optimisation flag sets it is built with. Included by
# the native tests and by the cross build, so both build the same matrix.

# prefix | model (models/ or tests/models/) | irkgen_generate options, comma-separated
set(IRKGEN_STATUS_INTEGRATORS
    "st_crane_gl4|crane|METHOD,gl4,STEPS,4"
    "st_crane_erk4|crane|METHOD,erk4,STEPS,5"
    "st_coupled_lu|coupled_linear|METHOD,gl2,STEPS,1,HORIZON,0.125"
    "st_coupled_qr|coupled_linear|METHOD,gl2,STEPS,1,HORIZON,0.125,LINEAR_SOLVER,qr"
    "st_vanderpol|vanderpol|METHOD,gl4,STEPS,50,HORIZON,5"
    "st_pendulum|pendulum|METHOD,gl2,STEPS,10,HORIZON,1"
    "st_no_z|no_consistent_z|METHOD,gl2,STEPS,1"
    "st_smooth_out|smooth|METHOD,gl4,STEPS,4,HORIZON,1,OUTPUT,bad:4"
    "st_crane_hess|crane|METHOD,gl4,STEPS,2,SENS,adjoint,HESSIAN")

# tag | flags, comma-separated (the first is the reference the others are compared with)
set(IRKGEN_FLAG_SETS
    "O2|-O2"
    "O3|-O3"
    "Os|-Os"
    "Ofast|-Ofast"
    "fast-math|-O2,-ffast-math"
    "finite-math-only|-O2,-ffinite-math-only"
    "contract|-O2,-fno-math-errno,-ffp-contract=fast")
# ... as flag_matrix.py's arguments
set(IRKGEN_FLAG_SET_ARGS "")
foreach(spec ${IRKGEN_FLAG_SETS})
  list(APPEND IRKGEN_FLAG_SET_ARGS --flag-set "${spec}")
endforeach()

# irkgen_status_precision(<board FPU> <out-var>): the precision of a board's
# matrix, the one its FPU computes in.
function(irkgen_status_precision fpu out)
  if(fpu STREQUAL "double")
    set(${out} double PARENT_SCOPE)
  else()
    set(${out} single PARENT_SCOPE)
  endif()
endfunction()

# irkgen_status_model(<model> <out-var>): the model file's path.
function(irkgen_status_model model out)
  if(EXISTS ${PROJECT_SOURCE_DIR}/models/${model}.irk)
    set(${out} ${PROJECT_SOURCE_DIR}/models/${model}.irk PARENT_SCOPE)
  else()
    set(${out} ${PROJECT_SOURCE_DIR}/tests/models/${model}.irk PARENT_SCOPE)
  endif()
endfunction()

# irkgen_status_sources(<precision> <dir-suffix> <out-var>): generates the
# matrix's integrators in <precision> (irkgen_generate targets named
# <prefix>_<dir-suffix>, left out of "all": the matrix compiles the sources
# itself, once per flag set) and returns their source files.
function(irkgen_status_sources precision suffix out)
  set(sources "")
  foreach(spec ${IRKGEN_STATUS_INTEGRATORS})
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 prefix)
    list(GET parts 1 model)
    list(GET parts 2 options)
    string(REPLACE "," ";" options "${options}")
    irkgen_status_model(${model} file)
    irkgen_generate(${prefix}_${suffix} MODEL ${file} ${options} PRECISION ${precision} PREFIX ${prefix}_)
    set_target_properties(${prefix}_${suffix} PROPERTIES EXCLUDE_FROM_ALL ON)
    list(APPEND sources ${CMAKE_CURRENT_BINARY_DIR}/${prefix}_${suffix}/${prefix}_integrator.c)
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()
