# Tests of the batch library (handsim::analysis); a few also run the handsim command.
handsim_add_tests(batch_tests batch_test.cc run_id_set_test.cc run_cursor_test.cc
                  yaml_brackets_test.cc)
target_link_libraries(batch_tests PRIVATE handsim_analysis)
if(TARGET handsim)
  target_compile_definitions(batch_tests PRIVATE HANDSIM_EXECUTABLE="$<TARGET_FILE:handsim>")
  add_dependencies(batch_tests handsim)
endif()
