handsim_add_tests(framework_tests
  context_test.cc
  diagram_test.cc
  events_test.cc
  integrators_test.cc
  parameter_paths_test.cc
)
# Counts heap allocations with a replaced global operator new: its own executable.
handsim_add_tests(framework_allocation_tests allocation_test.cc)
