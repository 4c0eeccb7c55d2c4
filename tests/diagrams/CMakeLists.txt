# One executable for the diagrams; every *_test.cc here and in the paper folders is part of it.
file(GLOB_RECURSE diagram_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
handsim_add_tests(diagrams_tests ${diagram_tests})
target_link_libraries(diagrams_tests PRIVATE handsim_diagrams)
