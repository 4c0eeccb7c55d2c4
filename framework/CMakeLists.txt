add_library(handsim_framework
  arkode_solver.cc
  check.cc
  context.cc
  csv.cc
  cvode_solver.cc
  diagram.cc
  diagram_builder.cc
  graphviz.cc
  leaf_system.cc
  ode_solver.cc
  parameter_paths.cc
  plan.cc
  serial_vector_kernels.cc
  simulator.cc
  simulator_config.cc
  solver_hooks.cc
  system.cc
)
add_library(handsim::framework ALIAS handsim_framework)
set_target_properties(handsim_framework PROPERTIES EXPORT_NAME framework
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(handsim_framework PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handsim>)
if(HANDSIM_CHECK_SAMPLED_OUTPUTS)
  # Only simulator_config.cc reads it: the installed headers do not depend on it.
  set_source_files_properties(simulator_config.cc PROPERTIES
                              COMPILE_DEFINITIONS HANDSIM_CHECK_SAMPLED_OUTPUTS)
endif()
target_link_libraries(handsim_framework
  PUBLIC Eigen3::Eigen
  PRIVATE handsim_warnings Boost::graph
          SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared)
