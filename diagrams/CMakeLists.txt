# handsim::diagrams: the registry of runnable diagrams, the code that runs a registered diagram
# with parameters by name, and the diagrams themselves, one folder per paper (paperNNN/) plus
# examples/. Every .cc under those folders is part of the library; a file registers its diagrams
# with a HANDSIM_REGISTER_DIAGRAMS line, collected at build time into registered_diagrams.cc.
file(GLOB_RECURSE diagram_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cc)
set(registered ${CMAKE_CURRENT_BINARY_DIR}/registered_diagrams.cc)
add_custom_command(
  OUTPUT ${registered}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${registered} "-DSOURCES=${diagram_sources}"
          -P ${PROJECT_SOURCE_DIR}/cmake/HandsimCollectDiagrams.cmake
  DEPENDS ${diagram_sources} ${PROJECT_SOURCE_DIR}/cmake/HandsimCollectDiagrams.cmake
  COMMENT "Collecting the registered diagrams"
  VERBATIM)
add_library(handsim_diagrams registry.cc run.cc ${diagram_sources} ${registered})
add_library(handsim::diagrams ALIAS handsim_diagrams)
set_target_properties(handsim_diagrams PROPERTIES EXPORT_NAME diagrams POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_diagrams PUBLIC handsim_plants PRIVATE handsim_warnings)
