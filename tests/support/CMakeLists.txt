# CVODES and IDAS references and the ARKODE peer, shared by the tests and the benchmarks.
add_library(irkgen_reference STATIC reference.cpp adjoint_reference.cpp dae_reference.cpp arkode_solver.cpp)
target_include_directories(irkgen_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irkgen_reference PUBLIC SUNDIALS::arkode SUNDIALS::cvodes SUNDIALS::idas SUNDIALS::nvecserial
                                              SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
