# One executable for the block library; every *_test.cc here is part of it.
file(GLOB block_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(block_tests)
  handsim_add_tests(blocks_tests ${block_tests})
endif()
