# handsim::plants: physical models (robot fingers and hands, grasped objects, contact). Each
# domain folder adds its sources with target_sources in its own CMakeLists.txt.
add_library(handsim_plants mass_spring_damper.cc)
add_library(handsim::plants ALIAS handsim_plants)
set_target_properties(handsim_plants PROPERTIES EXPORT_NAME plants POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_plants PUBLIC handsim_blocks PRIVATE handsim_warnings)
foreach(domain berul assembly bullet robots door)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${domain}/CMakeLists.txt)
    add_subdirectory(${domain})
  endif()
endforeach()
