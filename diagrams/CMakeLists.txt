# handsim::diagrams: the registry of runnable diagrams (examples now, the papers' diagrams later)
# and the code that runs a registered diagram with parameters by name.
add_library(handsim_diagrams
  berul_finger_loop.cc
  examples.cc
  lwr_impedance.cc
  paper000_bolt_insertion.cc
  paper000_stiffness_control.cc
  paper003.cc
  registry.cc
  run.cc
)
add_library(handsim::diagrams ALIAS handsim_diagrams)
set_target_properties(handsim_diagrams PROPERTIES EXPORT_NAME diagrams POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_diagrams PUBLIC handsim_plants PRIVATE handsim_warnings)
