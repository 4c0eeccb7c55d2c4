# The BERUL hand of paper 003: fingers, thumb, grasped objects, the fingertip pressure sensor.
target_sources(handsim_plants PRIVATE finger_model.cc berul_finger.cc berul_thumb.cc
                                      grasped_object.cc pressure_sensor.cc)
target_sources(handsim_plants PRIVATE task_space_models.cc)
