# handsim::blocks: the generic block library (sources, math, continuous, discrete, control, sinks).
add_library(handsim_blocks
  continuous/integrator.cc
  discrete/zero_order_hold.cc
  math/gain.cc
  sources/constant.cc
)
add_library(handsim::blocks ALIAS handsim_blocks)
set_target_properties(handsim_blocks PROPERTIES EXPORT_NAME blocks POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_blocks PUBLIC handsim_framework PRIVATE handsim_warnings)
