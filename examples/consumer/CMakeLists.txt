# A project of its own that uses an installed handsim, as a user's project would:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<handsim install prefix>
cmake_minimum_required(VERSION 3.25)
project(handsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(handsim 0.1 REQUIRED)
# The installed package is the public API only: the engine's internal headers
# (framework/internal/) are not installed. Fail if this project could include one.
get_target_property(handsim_include_dirs handsim::framework INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir IN LISTS handsim_include_dirs)
  if(EXISTS "${dir}/framework/internal")
    message(FATAL_ERROR "handsim's internal headers are visible in ${dir}/framework/internal")
  endif()
endforeach()
add_executable(handsim_consumer main.cc)
target_link_libraries(handsim_consumer PRIVATE handsim::framework handsim::blocks)

# A unit test of a user-written block with handsim::testing and Catch2, run by CTest.
find_package(Catch2 2 REQUIRED)
enable_testing()
add_executable(handsim_consumer_block_test block_test.cc)
target_link_libraries(handsim_consumer_block_test PRIVATE handsim::testing Catch2::Catch2)
add_test(NAME consumer_block_test COMMAND handsim_consumer_block_test)
