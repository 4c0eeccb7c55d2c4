handsim_add_tests(framework_tests
  context_test.cc
  csv_test.cc
  diagram_test.cc
  events_test.cc
  integrators_test.cc
  parameter_paths_test.cc
  sampled_check_test.cc
  serial_vector_kernels_test.cc
  simulator_config_test.cc
)
target_link_libraries(framework_tests PRIVATE SUNDIALS::nvecserial_shared)
# Counts heap allocations with a replaced global operator new: its own executable, and not under
# the sanitizers, whose allocator the replacement would fight.
if(NOT HANDSIM_SANITIZE)
  handsim_add_tests(framework_allocation_tests allocation_test.cc)
endif()
