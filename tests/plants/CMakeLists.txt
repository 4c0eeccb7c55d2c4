# One executable for the plants; every *_test.cc here is part of it.
file(GLOB plant_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
handsim_add_tests(plants_tests ${plant_tests})
target_link_libraries(plants_tests PRIVATE handsim_plants)
