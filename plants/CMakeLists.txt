# handsim::plants: physical models (the robot hands' fingers, objects and contacts in later work).
add_library(handsim_plants
  mass_spring_damper.cc
  berul/finger_model.cc
  berul/berul_finger.cc
  berul/berul_thumb.cc
  berul/grasped_object.cc
  berul/pressure_sensor.cc
)
add_library(handsim::plants ALIAS handsim_plants)
set_target_properties(handsim_plants PROPERTIES EXPORT_NAME plants POSITION_INDEPENDENT_CODE ON)
target_link_libraries(handsim_plants PUBLIC handsim_blocks PRIVATE handsim_warnings)
