# Benchmarks: each prints its figure as its last line, name=value. Not part of the tests.
add_executable(engine_overhead engine_overhead.cc)
target_link_libraries(engine_overhead PRIVATE handsim_blocks handsim_warnings
                      SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
