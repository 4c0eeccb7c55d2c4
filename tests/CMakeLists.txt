# Catch2 tests, one executable per library folder; catch_discover_tests makes every TEST_CASE its
# own CTest entry.
include(Catch)

add_library(handsim_catch_main OBJECT catch_main.cc)
target_link_libraries(handsim_catch_main PUBLIC Catch2::Catch2)

function(handsim_add_tests target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE handsim_catch_main handsim_blocks handsim_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # --warn NoTests: a CTest entry whose filter matches no test case fails instead of passing
  # silently (a ";" in a test name once split names and skipped tests). Names must not hold ";".
  catch_discover_tests(${target} TEST_PREFIX "${target}: " EXTRA_ARGS --warn NoTests
                       PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(framework)
add_subdirectory(solvers)
add_subdirectory(blocks)
add_subdirectory(plants)
add_subdirectory(learning)
add_subdirectory(testing)
add_subdirectory(diagrams)
add_subdirectory(analysis)
if(HANDSIM_BUILD_APPS)
  add_subdirectory(apps)
endif()
