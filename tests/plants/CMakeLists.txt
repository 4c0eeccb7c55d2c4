# One executable for the plants; every *_test.cc here is part of it.
file(GLOB plant_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
handsim_add_tests(plants_tests ${plant_tests})
target_link_libraries(plants_tests PRIVATE handsim_plants)
# Counts heap allocations with a replaced global operator new: its own executable, and not under
# the sanitizers, whose allocator the replacement would fight.
if(NOT HANDSIM_SANITIZE)
  handsim_add_tests(plants_allocation_tests allocation/berul_allocation_test.cc)
  target_link_libraries(plants_allocation_tests PRIVATE handsim_plants)
endif()
