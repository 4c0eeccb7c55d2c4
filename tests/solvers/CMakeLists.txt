# One executable for the general solvers.
handsim_add_tests(solvers_tests solvers_test.cc global_box_search_test.cc)
target_link_libraries(solvers_tests PRIVATE handsim_solvers)
