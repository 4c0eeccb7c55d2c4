# handsim::blocks: the generic block library. Each domain folder adds its sources with
# target_sources in its own CMakeLists.txt.
add_library(handsim_blocks)
add_library(handsim::blocks ALIAS handsim_blocks)
set_target_properties(handsim_blocks PROPERTIES EXPORT_NAME blocks POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_blocks PUBLIC handsim_framework handsim_solvers PRIVATE handsim_warnings)
foreach(domain sources math continuous discrete control sinks compliance stiffness assembly learning
               sensors)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${domain}/CMakeLists.txt)
    add_subdirectory(${domain})
  endif()
endforeach()
