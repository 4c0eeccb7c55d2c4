handsim_add_tests(framework_tests
  context_test.cc
  csv_test.cc
  diagram_test.cc
  flat_index_test.cc
  events_test.cc
  integrators_test.cc
  parameter_paths_test.cc
  sampled_check_test.cc
  serial_vector_kernels_test.cc
  simulator_config_test.cc
)
target_link_libraries(framework_tests PRIVATE SUNDIALS::nvecserial_shared)
# Counts heap allocations with a replaced global operator new: its own executable, and not under
# the sanitizers, whose allocator the replacement would fight.
if(NOT HANDSIM_SANITIZE)
  handsim_add_tests(framework_allocation_tests allocation_test.cc)
endif()

# The README's "Writing a block" example, compiled as written: its first ```cpp block is copied
# at configure time (again whenever README.md changes) into a header the test includes.
set(readme ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})
file(READ ${readme} readme_text)
string(FIND "${readme_text}" "## Writing a block" section)
if(section LESS 0)
  message(FATAL_ERROR "README.md has no '## Writing a block' section: "
                      "tests/framework/readme_block_test.cc compiles its example")
endif()
string(SUBSTRING "${readme_text}" ${section} -1 readme_text)
string(REGEX MATCH "```cpp\n([^`]*)```" block "${readme_text}")
if(NOT block)
  message(FATAL_ERROR "README.md's '## Writing a block' section has no ```cpp block")
endif()
# Written beside, then copied only when it differs: a configure run alone rebuilds nothing.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_block.h.new
     "// Generated from README.md's \"Writing a block\" example by tests/framework/CMakeLists.txt.\n"
     "${CMAKE_MATCH_1}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/readme_block.h.new
               ${CMAKE_CURRENT_BINARY_DIR}/readme/readme_block.h COPYONLY)
handsim_add_tests(readme_tests readme_block_test.cc)
target_include_directories(readme_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/readme)
