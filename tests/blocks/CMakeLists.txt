# One executable for the block library; every *_test.cc here is part of it.
file(GLOB block_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(block_tests)
  handsim_add_tests(blocks_tests ${block_tests})
endif()
# The stiffness tests hold paper 000's bolt grasp (plants/assembly) as their hand: the blocks
# themselves know no hand geometry.
if(TARGET blocks_tests)
  target_link_libraries(blocks_tests PRIVATE handsim_plants)
endif()
