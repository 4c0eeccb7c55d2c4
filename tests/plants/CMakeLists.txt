# One executable for the plants; every *_test.cc here is part of it.
file(GLOB plant_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# The URDF robots (robots_*_test.cc) have their own executable: some of their tests compare with
# KDL's own solvers, so they see KDL's headers, which the other plant tests need not.
list(FILTER plant_tests EXCLUDE REGEX "/robots_[^/]*_test\\.cc$")
handsim_add_tests(plants_tests ${plant_tests})
target_link_libraries(plants_tests PRIVATE handsim_plants)
file(GLOB robots_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robots_*_test.cc)
handsim_add_tests(plants_robots_tests ${robots_tests})
target_link_libraries(plants_robots_tests PRIVATE handsim_plants ${HANDSIM_OROCOS_KDL_LIBRARY})
target_include_directories(plants_robots_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
# Counts heap allocations with a replaced global operator new: its own executable, and not under
# the sanitizers, whose allocator the replacement would fight.
if(NOT HANDSIM_SANITIZE)
  handsim_add_tests(plants_allocation_tests allocation/berul_allocation_test.cc)
  target_link_libraries(plants_allocation_tests PRIVATE handsim_plants)
  handsim_add_tests(plants_robots_allocation_tests allocation/robots_allocation_test.cc)
  target_link_libraries(plants_robots_allocation_tests PRIVATE handsim_diagrams)
endif()
