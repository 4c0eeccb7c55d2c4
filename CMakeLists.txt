cmake_minimum_required(VERSION 3.25)
project(handsim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Block-diagram simulation of stiffness and compliance control of robot hands")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HANDSIM_WERROR "Treat warnings as errors" OFF)
option(HANDSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDSIM_BUILD_TESTS "Build the Catch2 tests" ON)
# On by default where speed does not matter: every simulation then checks its sampled outputs
# (SimulatorConfig::check_sampled_outputs); HANDSIM_CHECK_SAMPLED=1/0 overrides it at run time.
if(HANDSIM_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(handsim_check_sampled_default ON)
else()
  set(handsim_check_sampled_default OFF)
endif()
option(HANDSIM_CHECK_SAMPLED_OUTPUTS "Check sampled outputs in every simulation by default"
       ${handsim_check_sampled_default})
option(HANDSIM_BUILD_BENCH "Build the benchmarks" ON)
option(HANDSIM_BUILD_EXAMPLES "Build the examples" ON)
option(HANDSIM_BUILD_APPS "Build the handsim command (apps/handsim)" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HandsimDependencies)  # every find_package of the project

# Warnings and sanitizers for the project's own targets only.
add_library(handsim_warnings INTERFACE)
target_compile_options(handsim_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${HANDSIM_WERROR}>:-Werror>)
# GCC 12 warns falsely on std::string concatenation at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(handsim_warnings INTERFACE -Wno-restrict)
endif()
if(HANDSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(framework)
add_subdirectory(solvers)
add_subdirectory(blocks)
add_subdirectory(plants)
add_subdirectory(learning)  # learning from demonstration: a math library the blocks use
add_subdirectory(testing)   # handsim::testing: for unit tests of users' blocks (installed)
add_subdirectory(diagrams)
add_subdirectory(analysis)

if(HANDSIM_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(HANDSIM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HANDSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HANDSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HandsimInstall)
