# Tests of the handsim command: they run the real executable.
handsim_add_tests(cli_tests cli_test.cc)
target_link_libraries(cli_tests PRIVATE handsim_cli)
target_compile_definitions(cli_tests PRIVATE HANDSIM_EXECUTABLE="$<TARGET_FILE:handsim>"
                           HANDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests handsim)
# Not under the sanitizers: OpenMPI's own allocations at MPI_Init are reported as leaks there.
if(HANDSIM_WITH_MPI AND NOT HANDSIM_SANITIZE)
  add_test(NAME "mpi: batch under mpirun -np 1 and 2 equals the threaded batch"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_batch_test.sh $<TARGET_FILE:handsim>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/batch/mass_spring_monte_carlo.yaml)
  set_tests_properties("mpi: batch under mpirun -np 1 and 2 equals the threaded batch" PROPERTIES
                       TIMEOUT 120)
endif()
