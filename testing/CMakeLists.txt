# handsim::testing: for unit tests of a user's own blocks (and handsim's): a leaf simulated alone
# with scripted inputs (LeafHarness), its declared Jacobian against finite differences and its
# declared output dependencies against perturbations (declaration_checks). Installed.
add_library(handsim_testing
  declaration_checks.cc
  leaf_harness.cc
)
add_library(handsim::testing ALIAS handsim_testing)
set_target_properties(handsim_testing PROPERTIES EXPORT_NAME testing POSITION_INDEPENDENT_CODE ON)
target_include_directories(handsim_testing PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handsim>)
target_link_libraries(handsim_testing PUBLIC handsim_blocks PRIVATE handsim_warnings)
