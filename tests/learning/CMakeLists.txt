# The learning library (learning/): every *_test.cc here is part of learning_tests.
file(GLOB learning_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
handsim_add_tests(learning_tests ${learning_test_sources})
target_link_libraries(learning_tests PRIVATE handsim_learning)
# The run-time queries allocate nothing: counted with a replaced operator new, so in an executable
# of its own and not under the sanitizers.
if(NOT HANDSIM_SANITIZE)
  handsim_add_tests(learning_allocation_tests allocation/learning_allocation_test.cc)
  target_link_libraries(learning_allocation_tests PRIVATE handsim_learning)
endif()
