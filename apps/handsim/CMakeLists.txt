# The handsim command: lists, describes, draws and runs the registered diagrams. The logic is the
# library handsim_cli (so tests can call it directly); the executable is a thin main.
add_library(handsim_cli STATIC
  artifacts.cc
  cli.cc
  external_tools.cc
  reproduce.cc
  run_config.cc
)
target_include_directories(handsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# nlohmann_json is public only so that the tests can read run.json; it is header-only.
target_link_libraries(handsim_cli
  PUBLIC handsim_diagrams nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 yaml-cpp handsim_warnings)
target_compile_definitions(handsim_cli PRIVATE HANDSIM_VERSION="${PROJECT_VERSION}")

target_link_libraries(handsim_cli PRIVATE handsim_analysis)

add_executable(handsim main.cc)
target_link_libraries(handsim PRIVATE handsim_cli handsim_warnings)
